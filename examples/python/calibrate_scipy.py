"""Calibration with scipy: E_n, σ_T and b2 of Kimachi's micromodel fitted to a laboratory curve
(tests/data/kimachi-micro-synthetic-curve.csv) by scipy.optimize.minimize (Nelder–Mead: the
sudden drop makes the misfit non-smooth in σ_T/E, so no gradients), each evaluation one
rockdem.micromodel call.

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/calibrate_scipy.py
"""
from pathlib import Path

import numpy
from scipy.optimize import minimize

import rockdem

root = Path(__file__).resolve().parents[2]
target = numpy.loadtxt(root / "tests" / "data" / "kimachi-micro-synthetic-curve.csv", delimiter=",", skiprows=1)
# Start away from the answer: E_n 5.9 GPa, σ_T 3 MPa, b2 −2e8 Pa.
base = rockdem.load(str(root / "presets" / "kimachi-sandstone-micro-traction.json"),
                    set={"material.normal_modulus": 5.9e9, "material.tension.strength": 3e6, "material.tension.b2": -2e8})
scale = numpy.array([1e9, 1e6, 1e8])


def residuals(x):
    E, strength, b2 = x * scale
    curve = rockdem.micromodel(base.set({"material.normal_modulus": E, "material.tension.strength": strength, "material.tension.b2": b2}))
    return (numpy.interp(target[:, 0], curve["strain"], curve["stress_pa"]) - target[:, 1]) / target[:, 1].max()


def rms(x):
    return float(numpy.sqrt(numpy.mean(residuals(x) ** 2)))


fit = minimize(rms, numpy.array([5.9, 3.0, -2.0]), method="Nelder-Mead", options={"xatol": 1e-6, "fatol": 1e-9, "maxiter": 4000})
E, strength, b2 = fit.x * scale
print(f"E_n {E / 1e9:.4f} GPa, sigma_T {strength / 1e6:.4f} MPa, b2 {b2 / 1e6:.2f} MPa: RMS {100 * fit.fun:.3f} % of peak "
      f"after {fit.nfev} micromodel runs")
