#!/usr/bin/env python3
"""The rooms' one-way rule (docs/architecture.md, "Rooms"): every #include "…" of sim/, render/,
workbench/ and python/ points to the file's own room or one below it, and no two concepts (a
file pair x.h + x.cpp) include each other, directly or round a longer loop.
usage: check_layers.py SOURCE_DIR   (exit 1 with every violation listed)"""
import pathlib
import re
import sys

# Each room, lowest first: a room may include its own files and those of the rooms before it in
# its tree, and any room of the trees below its tree.
ROOMS = ["sim/support", "sim/law", "sim/model", "sim/packing", "sim/solvers/explicit", "sim/solvers/implicit", "sim/lab",
         "render",
         "workbench/system", "workbench/preset", "workbench/run", "workbench/output", "workbench/studies", "workbench/live",
         "workbench/cli",
         "python"]
TREE_BELOW = {"render": ["sim"], "workbench": ["sim", "render"], "python": ["sim", "render", "workbench"]}
ROOT = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
NOT_FOR = {"python": ["workbench/cli"]}  # the module is the library, not the program


def room_of(path):
    best = None
    for name in ROOMS:
        if path == name or path.startswith(name + "/"):
            if best is None or len(name) > len(best):
                best = name
    return best


def concept_of(path):
    """x.h and x.cpp are one concept; so is x_part.h without an x_part.cpp, a private part of x's
    implementation shared by its source files (implicit_solver_linear.h)."""
    stem = path.rsplit(".", 1)[0]
    folder, _, name = stem.rpartition("/")
    if path.endswith(".h") and not (ROOT / (stem + ".cpp")).exists():
        for k in range(len(name) - 1, 0, -1):
            if name[k] == "_" and (ROOT / folder / (name[:k] + ".h")).exists():
                return folder + "/" + name[:k]
    return stem


def allowed(src_room, dst_room):
    if dst_room in NOT_FOR.get(src_room, []):
        return False
    src_tree, dst_tree = src_room.split("/")[0], dst_room.split("/")[0]
    if src_tree == dst_tree:
        return ROOMS.index(dst_room) <= ROOMS.index(src_room)
    return dst_tree in TREE_BELOW.get(src_tree, [])


def main():
    root = ROOT
    problems, edges = [], {}
    for tree in ("sim", "render", "workbench", "python"):
        for f in sorted((root / tree).rglob("*")):
            if f.suffix not in (".h", ".cpp"):
                continue
            rel = f.relative_to(root).as_posix()
            src_room = room_of(rel)
            concept = concept_of(rel)
            for n, line in enumerate(f.read_text().splitlines(), 1):
                m = re.match(r'\s*#\s*include\s+"([^"]+)"', line)
                if not m:
                    continue
                target = m.group(1)
                if not (root / target).exists():
                    target = (f.parent / target).relative_to(root).as_posix() if (f.parent / target).exists() else None
                if target is None or not target.split("/")[0] in ("sim", "render", "workbench", "python"):
                    continue  # a generated file, a system header or a local one (render/gl.h)
                dst_room = room_of(target)
                if dst_room and src_room and not allowed(src_room, dst_room):
                    problems.append(f"{rel}:{n}: {src_room} may not include {target} ({dst_room} is not below it)")
                dst_concept = concept_of(target)
                if dst_concept != concept:
                    edges.setdefault(concept, set()).add(dst_concept)
    # Loops between concepts: a depth-first search that reports each loop once.
    state, stack, loops = {}, [], []

    def visit(c):
        state[c] = 1
        stack.append(c)
        for d in sorted(edges.get(c, ())):
            if state.get(d) == 1:
                loops.append(stack[stack.index(d):] + [d])
            elif d not in state:
                visit(d)
        stack.pop()
        state[c] = 2

    for c in sorted(edges):
        if c not in state:
            visit(c)
    problems += ["include loop: " + " -> ".join(loop) for loop in loops]
    for p in problems:
        print(p)
    concepts = len(set(edges) | {d for ds in edges.values() for d in ds})
    print(f"{len(problems)} problem(s) in {sum(len(v) for v in edges.values())} includes between {concepts} concepts")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
