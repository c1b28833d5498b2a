"""rockdem: rock as rigid disks bonded by elasto-plastic contact elements (Nardin, Schrefler et al.).

Presets are loaded and changed (`load`), run (`Scenario.run`, `sweep`, `micromodel`), stepped by
hand (`Simulation`), and the command line's studies, calibrations and the paper's reproduction
are run into folders and read back (`study`, `calibrate`, `reproduce`). Results give
pandas-friendly records (`Result.to_dict`, `records`) and show themselves in a notebook.
docs/python.md is the guide.
"""
import base64
import csv
import html
import json
import os
import subprocess
import sys
import tempfile

# An installed package carries the bundled presets (and the docs the reproduction cites) in
# data/; the compiled half reads ROCKDEM_PRESET_DIR at each use. From a build tree the build's
# own folder (the source tree's presets/) is used.
_data = os.path.join(os.path.dirname(__file__), "data", "presets")
if os.path.isdir(_data):
    os.environ.setdefault("ROCKDEM_PRESET_DIR", _data)

from ._rockdem import PresetError, Result, Scenario, Simulation, load, micromodel, sweep  # noqa: E402
from . import _rockdem  # noqa: E402

__all__ = ["PresetError", "Result", "Scenario", "Simulation", "load", "micromodel", "sweep", "records", "preset_dir",
           "bundled", "study", "calibrate", "reproduce", "Outputs"]


def preset_dir():
    """The folder of the bundled presets."""
    return _rockdem.bundled_preset_dir()


def bundled(name):
    """The path of a bundled preset by name: bundled("kimachi-sandstone-micro-traction")."""
    path = os.path.join(preset_dir(), name if name.endswith(".json") else name + ".json")
    if not os.path.isfile(path):
        names = sorted(f[:-5] for f in os.listdir(preset_dir()) if f.endswith(".json"))
        raise PresetError(f"{path}: no bundled preset {name!r}; the bundled ones: {', '.join(names)}")
    return path


def _flat(value, prefix, into):
    # result.json's scalars as dotted keys; lists (per-band counts and the like) left out.
    if isinstance(value, dict):
        for key, item in value.items():
            _flat(item, prefix + key + ".", into)
    elif not isinstance(value, list):
        into[prefix[:-1]] = value
    return into


def _result_to_dict(result):
    """result.json's scalars as one flat record (dotted keys), a sweep member's values of its
    paths first; the preset's own fields are left out (result.scenario.document has them)."""
    metrics = result.metrics
    metrics.pop("preset", None)
    warnings = metrics.pop("warnings", [])
    record = {"name": metrics.get("name", result.scenario.name)}
    record.update(result.varied)
    _flat(metrics, "", record)
    record["warnings"] = "; ".join(warnings)
    return record


def records(results):
    """A list of results (sweep's) as a list of flat dicts: pandas.DataFrame(records(results))."""
    return [r.to_dict() for r in results]


def _png_tag(path, width):
    with open(path, "rb") as f:
        data = base64.b64encode(f.read()).decode("ascii")
    return f'<img src="data:image/png;base64,{data}" style="width:{width}px;margin:2px">'


def _table_html(rows):
    cells = "".join(f"<tr><th style='text-align:left'>{html.escape(str(k))}</th><td>{html.escape(_shown(v))}</td></tr>"
                    for k, v in rows)
    return f"<table>{cells}</table>"


def _shown(value):
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _result_html(result):
    """The final key frame (the packing beside its curve) or the curve, and the main measures,
    inline in a notebook."""
    m = result.metrics
    pictures = [name for name in ("key_final.png", "curve.png") if os.path.isfile(os.path.join(result.folder, name))][:1]
    shown = [(k, m[k]) for k in ("name", "specimen", "test", "solver", "peak_stress_pa", "young_modulus_pa", "strain_at_peak",
                                 "post_peak_drop_fraction", "broken_tension", "broken_shear", "steps", "stopped_because") if k in m]
    shown += [("warning", w) for w in m.get("warnings", [])]
    return "<div>" + "".join(_png_tag(os.path.join(result.folder, p), 640) for p in pictures) + _table_html(shown) + "</div>"


Result.to_dict = _result_to_dict
Result._repr_html_ = _result_html


def _number(text):
    try:
        return int(text)
    except ValueError:
        try:
            return float(text)
        except ValueError:
            return text


def _read_csv(path):
    with open(path, newline="") as f:
        return [{k: _number(v) for k, v in row.items()} for row in csv.DictReader(f)]


def _pictures(folder):
    # The folder's own PNGs and its figures/ (a reproduction's); the runs' below are by path.
    found = [f for f in os.listdir(folder) if f.endswith(".png")]
    if os.path.isdir(os.path.join(folder, "figures")):
        found += [f"figures/{f}" for f in os.listdir(os.path.join(folder, "figures")) if f.endswith(".png")]
    return sorted(found)


class Outputs:
    """A command's output folder read back: `records` (its table's rows, numbers as numbers),
    `summary` (its result.json), `status` (the command's exit status: 0, or what the folder
    explains) and `pictures` (its PNGs, shown inline in a notebook)."""

    def __init__(self, folder, table, status):
        self.folder = folder
        self.status = status
        self.records = _read_csv(os.path.join(folder, table)) if os.path.isfile(os.path.join(folder, table)) else []
        summary = os.path.join(folder, "result.json")
        self.summary = {}
        if os.path.isfile(summary):
            with open(summary) as f:
                self.summary = json.load(f)
        self.pictures = _pictures(folder)

    def picture(self, name):
        """The path of a picture in the folder, `name` relative to it ("figures/fig15.png",
        "runs/s3-sensitivity/family_b4.png"): IPython.display.Image(outputs.picture(name))."""
        path = os.path.join(self.folder, name)
        if not os.path.isfile(path):
            raise FileNotFoundError(f"{path}: not written; the folder's own pictures: {', '.join(self.pictures)}")
        return path

    def _repr_html_(self):
        head = f"<p><code>{html.escape(self.folder)}</code>: {len(self.records)} rows, status {self.status}</p>"
        return "<div>" + head + "".join(_png_tag(os.path.join(self.folder, p), 360) for p in self.pictures) + "</div>"


def _program():
    return os.path.join(os.path.dirname(__file__), "bin", "rockdem")


def _overrides(flag, changes):
    return [a for path, value in (changes or {}).items() for a in (flag, f"{path}={json.dumps(value, allow_nan=False)}")]


def _command(what, arguments, out, force, table, partial_statuses):
    """The program's command `what` into `out` (a new temporary folder if None), read back. An
    exit status outside 0 and `partial_statuses` (what the folder explains) raises PresetError
    with the program's message; the command's progress and warnings go to stderr as it runs."""
    out = out if out is not None else tempfile.mkdtemp(prefix=f"rockdem-{what}-")
    command = [_program(), what] + arguments + ["--out", out, "--quiet"] + (["--force"] if force else [])
    done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.stderr:
        sys.stderr.write(done.stderr)
    if done.returncode != 0 and done.returncode not in partial_statuses:
        lines = [line for line in done.stderr.splitlines() if line.strip()]
        raise PresetError(lines[-1].removeprefix("rockdem: ") if lines else f"rockdem {what} exited {done.returncode}")
    return Outputs(out, table, done.returncode)


def study(file, out=None, set=None, force=False):
    """`rockdem study FILE`: its study.csv as records, its result.json as summary; status 4 where
    some members failed (the folder says which)."""
    return _command("study", [file] + _overrides("--set", set), out, force, "study.csv", (4,))


def calibrate(preset, target_curve=None, target_metrics=None, free=(), optimizer="all", max_runs=0, set=None, packing=None,
              packing_set=None, out=None, force=False):
    """`rockdem calibrate` (docs/calibration.md): fit.csv as records, result.json as summary;
    the calibrated preset is `load(os.path.join(outputs.folder, "calibrated.json"))`."""
    arguments = [preset, "--optimizer", optimizer] + [a for path in free for a in ("--free", path)]
    arguments += ["--target-curve", target_curve] if target_curve else []
    arguments += ["--target-metrics", target_metrics] if target_metrics else []
    arguments += ["--max-runs", str(max_runs)] if max_runs else []
    arguments += ["--packing", packing] if packing else []
    arguments += _overrides("--set", set) + _overrides("--packing-set", packing_set)
    return _command("calibrate", arguments, out, force, "fit.csv", ())


def reproduce(out=None, quick=False, threads=0, force=False):
    """`rockdem reproduce`: the paper's 50 statements judged (reproduction.csv as records; status
    3 where a verdict is not this version's known one), its figures in the folder."""
    arguments = (["--quick"] if quick else []) + (["--threads", str(threads)] if threads else [])
    return _command("reproduce", arguments, out, force, "reproduction.csv", (3,))
