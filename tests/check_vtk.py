"""ctest: a run's VTK frames read by VTK's own reader (Debian python3-vtk9).

Runs a small Kimachi lattice in traction to its break with output.vtk=true, then checks that
vtk/run.pvd lists existing frames in time order, that vtkXMLPolyDataReader reads every frame
with the disks as points and the contacts as lines, the documented fields with their sizes,
and that the final state agrees with result.json and curve.csv: disk and contact counts, the
broken contacts by state, the step, strain and stress of the last row.

Usage: /usr/bin/python3 check_vtk.py ROCKDEM PRESET OUT
"""
import csv
import json
import subprocess
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import vtk


def values(array):
    """A one-component VTK array as a list (numpy is not a dependency)."""
    return [array.GetValue(k) for k in range(array.GetNumberOfTuples())]

rockdem, preset, out = sys.argv[1], sys.argv[2], Path(sys.argv[3])
sets = ["specimen.columns=8", "specimen.rows=16", "output.vtk=true", "output.frames=400", "output.post_peak_branches=false"]
command = [rockdem, "run", preset, "--out", str(out), "--force", "--quiet"]
for s in sets:
    command += ["--set", s]
subprocess.run(command, check=True)

result = json.loads((out / "result.json").read_text())
with open(out / "curve.csv") as f:
    rows = list(csv.DictReader(f))
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def read(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    check(reader.GetErrorCode() == 0, f"{path}: VTK reader error {reader.GetErrorCode()}")
    return reader.GetOutput()


point_fields = {"radius_m": 1, "displacement_m": 3, "velocity_m_per_s": 3, "rotation_rad": 1, "angular_velocity_rad_per_s": 1,
                "axial_stress_pa": 1, "damage": 1, "role": 1}
cell_fields = {"state": 1, "normal_force_n": 1, "tangential_force_n": 1, "normal_stress_pa": 1, "tangential_stress_pa": 1,
               "normal_plastic_strain": 1, "tangential_plastic_strain": 1, "broken_by_step": 1}

collection = ElementTree.parse(out / "vtk" / "run.pvd").getroot()
entries = [(float(d.get("timestep")), d.get("file")) for d in collection.iter("DataSet")]
check(len(entries) >= 10, f"run.pvd lists {len(entries)} frames, expected at least 10")
check([t for t, _ in entries] == sorted(t for t, _ in entries), "run.pvd's timesteps are not in order")
for time, name in entries:
    data = read(out / "vtk" / name)
    check(data.GetNumberOfPoints() == result["disks"], f"{name}: {data.GetNumberOfPoints()} points, result.json has {result['disks']} disks")
    check(data.GetNumberOfLines() == data.GetNumberOfCells(), f"{name}: cells other than lines")
    check(data.GetNumberOfLines() <= result["contacts"], f"{name}: more lines than result.json's contacts")
    for fields, attributes, count in ((point_fields, data.GetPointData(), data.GetNumberOfPoints()),
                                      (cell_fields, data.GetCellData(), data.GetNumberOfCells())):
        for field, components in fields.items():
            array = attributes.GetArray(field)
            check(array is not None, f"{name}: no field {field}")
            if array is not None:
                check(array.GetNumberOfComponents() == components and array.GetNumberOfTuples() == count,
                      f"{name}: {field} has {array.GetNumberOfTuples()} × {array.GetNumberOfComponents()}")
    check(abs(values(data.GetFieldData().GetArray("time_s"))[0] - time) <= 1e-12 * max(1.0, time),
          f"{name}: time_s differs from run.pvd's timestep")

final = read(out / "vtk" / "key_final.vtp")
last = rows[-1]
field = final.GetFieldData()
check(int(values(field.GetArray("step"))[0]) == int(last["step"]) == result["steps"], "key_final.vtp's step is not the last row's")
for name, column in (("strain", "strain"), ("stress_pa", "stress_pa")):
    value, expected = values(field.GetArray(name))[0], float(last[column])
    check(abs(value - expected) <= 1e-9 * max(abs(expected), 1.0), f"key_final.vtp's {name} {value} against curve.csv's {expected}")
check(final.GetNumberOfLines() == result["contacts"], f"key_final.vtp has {final.GetNumberOfLines()} lines, result.json {result['contacts']} contacts")
state = values(final.GetCellData().GetArray("state"))
broken = sum(1 for v in state if v in (3, 4, 5))
check(broken == result["broken_tension"] + result["broken_shear"] > 0,
      f"key_final.vtp: {broken} broken contacts by state, result.json {result['broken_tension']} + {result['broken_shear']}")
broken_by_step = values(final.GetCellData().GetArray("broken_by_step"))
check(sum(1 for v in broken_by_step if v >= 0) == broken, "broken_by_step and the states disagree")
check(max(broken_by_step) <= result["steps"], "a contact broken after the last step")
check(all(r == 5e-4 for r in values(final.GetPointData().GetArray("radius_m"))), "the lattice's radii are not the preset's 0.5 mm")
role = values(final.GetPointData().GetArray("role"))
check(role.count(1) == role.count(2) == 8, "the grips are not one row of 8 disks each")
initial = read(out / "vtk" / "key_initial.vtp")
check(all(v == 0 for v in values(initial.GetCellData().GetArray("state"))), "key_initial.vtp: a contact not elastic")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"{len(entries)} frames and the key states read by VTK {vtk.vtkVersion.GetVTKVersion()}: {result['disks']} disks, "
      f"{result['contacts']} contacts, {broken} broken")
