"""Custom loading through rockdem.Simulation: a 6 × 12 Kimachi lattice loaded in traction in
cycles of growing amplitude, unloaded to zero stress after each, until it breaks.

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/cyclic_loading.py [OUT_FOLDER]
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import rockdem

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/python-cyclic")
out.mkdir(parents=True, exist_ok=True)
presets = Path(__file__).resolve().parents[2] / "presets"
scenario = rockdem.load(str(presets / "kimachi-sandstone-regular-traction.json"),
                        set={"specimen.columns": 6, "specimen.rows": 12, "test.stop_fraction": 0,  # unloading is no end of the test
                             "output.post_peak_branches": False, "output.frames": 0})
sim = rockdem.Simulation(scenario)
for amplitude in (3e-4, 5e-4, 7e-4, 9e-4):
    sim.set_grip_speed(1.0)
    if not sim.run_to_strain(amplitude):
        break
    peak = sim.now["stress_pa"]
    sim.set_grip_speed(-1.0)
    while sim.now["stress_pa"] > 0.0 and sim.step(10):
        pass
    print(f"cycle to {amplitude * 1e3:.1f} ‰: {peak / 1e6:.3f} MPa, unloaded at {sim.now['strain'] * 1e3:.4f} ‰, "
          f"broken {sim.now['broken_tension']}")
sim.set_grip_speed(1.0)
sim.run_to_strain(1.5e-3)
rows = sim.rows
figure, axes = plt.subplots(figsize=(8, 5))
axes.plot(rows["strain"] * 1e3, rows["stress_pa"] / 1e6)
axes.set_xlabel("strain (‰)")
axes.set_ylabel("tensile stress (MPa)")
axes.set_title("Kimachi sandstone, 6 × 12 lattice, cyclic traction")
figure.savefig(out / "cyclic.png", dpi=100)
sim.frame(str(out / "final.png"))
print(f"{sim.now['broken_tension']} contacts broken; plot: {out / 'cyclic.png'}, frame: {out / 'final.png'}")
