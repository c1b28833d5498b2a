"""Runs a notebook top to bottom in a fresh kernel (nbclient, Debian's python3-nbclient), as ctest
does for the gallery: run_notebook.py NOTEBOOK BOUND_S [--save EXECUTED.ipynb].

Its working folder is the notebook's. A cell that raises fails the run with the cell's number,
its first lines and the error; a run past BOUND_S seconds fails with its time. It prints the
cells run and the time taken.
"""
import argparse
import os
import re
import sys
import time

# The kernel inherits this: no debugger warnings about frozen modules in every run's output.
os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")

import nbformat
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError, CellTimeoutError, DeadKernelError


def failed_cell(notebook):
    """The first code cell with an error output: (its number among the code cells, source, the
    line that raised as IPython marks it, the error)."""
    code_cells = [c for c in notebook.cells if c.cell_type == "code"]
    for number, cell in enumerate(code_cells, start=1):
        for output in cell.get("outputs", []):
            if output.get("output_type") == "error":
                plain = [re.sub(r"\x1b\[[0-9;]*m", "", frame) for frame in output.get("traceback", [])]
                marked = [line.strip() for frame in plain for line in frame.splitlines() if line.lstrip().startswith("---->")]
                return number, cell.source, marked[-1] if marked else "", f"{output['ename']}: {output['evalue']}"
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("notebook")
    parser.add_argument("bound_s", type=float)
    parser.add_argument("--save", help="write the executed notebook (outputs included) here")
    args = parser.parse_args()

    notebook = nbformat.read(args.notebook, as_version=4)
    folder = os.path.dirname(os.path.abspath(args.notebook))
    client = NotebookClient(notebook, timeout=int(args.bound_s), kernel_name="python3", resources={"metadata": {"path": folder}})
    start = time.monotonic()
    try:
        client.execute()
    except CellExecutionError:
        number, source, line, error = failed_cell(notebook) or (0, "", "", "unknown")
        head = "\n".join("    " + line for line in source.splitlines()[:8])
        sys.exit(f"{args.notebook}: code cell {number} failed:\n{head}\n  at {line}\n  {error}")
    except (CellTimeoutError, DeadKernelError) as e:
        sys.exit(f"{args.notebook}: stopped after {time.monotonic() - start:.0f} s: {type(e).__name__}: {str(e).splitlines()[0]}")
    finally:
        if args.save:  # what ran, outputs and errors included
            nbformat.write(notebook, args.save)
    elapsed = time.monotonic() - start
    cells = sum(1 for c in notebook.cells if c.cell_type == "code")
    if elapsed > args.bound_s:
        sys.exit(f"{args.notebook}: {cells} code cells ran in {elapsed:.1f} s, over its bound of {args.bound_s:.0f} s")
    print(f"{args.notebook}: {cells} code cells ran in {elapsed:.1f} s (bound {args.bound_s:.0f} s)")


if __name__ == "__main__":
    main()
