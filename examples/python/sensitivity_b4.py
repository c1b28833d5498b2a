"""The b4 family of paper fig. 8 on Kimachi's micromodel, drawn with matplotlib.

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/sensitivity_b4.py [OUT_FOLDER]
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import rockdem

out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/python-sensitivity")
out.mkdir(parents=True, exist_ok=True)
presets = Path(__file__).resolve().parents[2] / "presets"
base = rockdem.load(str(presets / "kimachi-sandstone-micro-traction.json"))
figure, axes = plt.subplots(figsize=(8, 5))
for b4 in (-500, -2000, -5000, -9000):
    curve = rockdem.micromodel(base.set({"material.tension.b4": b4}))
    axes.plot(curve["strain"] * 1e3, curve["stress_pa"] / 1e6, label=f"b4 = {b4}")
    print(f"b4 = {b4:6d}: peak {curve['stress_pa'].max() / 1e6:.3f} MPa, stress at 1 ‰ {curve['stress_pa'][curve['strain'].searchsorted(1e-3)] / 1e6:.3f} MPa")
axes.set_xlabel("strain (‰)")
axes.set_ylabel("tensile stress (MPa)")
axes.set_title("Kimachi sandstone, micromodel: the b4 family (paper fig. 8)")
axes.legend()
figure.savefig(out / "sensitivity_b4.png", dpi=100)
print(f"plot: {out / 'sensitivity_b4.png'}")
