"""pytest: the Python module against the command line (ctest python_module).

ROCKDEM (the program) and ROCKDEM_PRESETS (the bundled presets) come from ctest's environment;
PYTHONPATH holds build/python.
"""
import json
import os
import subprocess
import threading
import _thread
from pathlib import Path

import numpy
import pytest

import rockdem

ROCKDEM = os.environ["ROCKDEM"]
PRESETS = Path(os.environ["ROCKDEM_PRESETS"])
KIMACHI = str(PRESETS / "kimachi-sandstone-micro-traction.json")
LATTICE = str(PRESETS / "kimachi-sandstone-regular-traction.json")
SMALL = {"specimen.columns": 6, "specimen.rows": 12, "output.frames": 0, "output.post_peak_branches": False}
MEASURES = ["peak_stress_pa", "young_modulus_pa", "strain_at_peak", "post_peak_drop_fraction", "final_stress_fraction", "steps"]


def cli_run(preset, out, changes):
    command = [ROCKDEM, "run", preset, "--out", str(out), "--force", "--quiet"]
    for path, value in changes.items():
        command += ["--set", f"{path}={json.dumps(value)}"]
    subprocess.run(command, check=True, capture_output=True)
    return json.loads((out / "result.json").read_text())


def test_load_a_file_a_dict_and_changes():
    scenario = rockdem.load(KIMACHI, set={"material.tension.b2": -3e8})
    assert scenario.name == "kimachi-sandstone-micro-traction"
    assert scenario.document["material"]["tension"]["b2"] == -3e8
    from_dict = rockdem.load(json.loads(Path(KIMACHI).read_text()))
    assert from_dict.document["material"]["tension"]["b2"] == json.loads(Path(KIMACHI).read_text())["material"]["tension"]["b2"]
    assert from_dict.set({"material.tension.b2": -2e8}).document["material"]["tension"]["b2"] == -2e8


@pytest.mark.parametrize("preset,changes", [(KIMACHI, {"material.tension.b2": -3e8}), (LATTICE, SMALL)])
def test_run_gives_the_command_lines_measures_to_the_last_digit(tmp_path, preset, changes):
    expected = cli_run(preset, tmp_path / "cli", changes)
    result = rockdem.load(preset, set=changes).run()
    for key in MEASURES:
        assert result.metrics.get(key) == expected.get(key), key
    with open(tmp_path / "cli" / "curve.csv") as f:
        header = f.readline().strip().split(",")
        rows = [line.strip().split(",") for line in f]
    assert list(result.curve.keys()) == header
    stress = result.curve["stress_pa"]
    assert isinstance(stress, numpy.ndarray) and len(stress) == len(rows)
    assert all(float(r[header.index("stress_pa")]) == s for r, s in zip(rows, stress))


def test_write_gives_the_files_of_rockdem_run(tmp_path):
    cli_run(KIMACHI, tmp_path / "cli", {})
    rockdem.load(KIMACHI).run().write(str(tmp_path / "python"))
    cli_files = sorted(p.name for p in (tmp_path / "cli").iterdir())
    assert sorted(p.name for p in (tmp_path / "python").iterdir()) == cli_files
    assert (tmp_path / "cli" / "curve.csv").read_bytes() == (tmp_path / "python" / "curve.csv").read_bytes()


def test_micromodel_curve_is_the_runs_at_every_step():
    scenario = rockdem.load(KIMACHI)
    curve = rockdem.micromodel(scenario)
    result = scenario.run()
    assert curve["stress_pa"].max() == result.metrics["peak_stress_pa"]
    assert len(curve["strain"]) >= len(result.curve["strain"])
    # curve.csv keeps every record_every-th step, written with 12 significant digits.
    at = numpy.searchsorted(curve["strain"], result.curve["strain"] * (1 - 1e-11))
    assert numpy.allclose(curve["stress_pa"][at], result.curve["stress_pa"], rtol=1e-11, atol=1e-11 * curve["stress_pa"].max())
    with pytest.raises(rockdem.PresetError, match="expected a micromodel preset"):
        rockdem.micromodel(rockdem.load(LATTICE))


def test_sweep_runs_the_grid_last_path_fastest():
    results = rockdem.sweep(rockdem.load(KIMACHI), vary={"material.tension.strength": [3e6, 3.5e6], "material.tension.b2": [-4e8, 0]})
    assert [r.metrics["peak_stress_pa"] for r in results] == [3e6, 3e6, 3.5e6, 3.5e6]
    b2 = [r.metrics["preset"]["material"]["tension"]["b2"] for r in results]
    assert b2 == [-4e8, 0, -4e8, 0]


def test_bad_input_raises_with_the_command_lines_message(tmp_path):
    with pytest.raises(rockdem.PresetError) as error:
        rockdem.load(KIMACHI, set={"specimen.radius": 1e200})
    cli = subprocess.run([ROCKDEM, "run", KIMACHI, "--out", str(tmp_path / "x"), "--set", "specimen.radius=1e200"], capture_output=True, text=True)
    assert cli.returncode != 0
    message = str(error.value)
    assert message.split(": ", 1)[1] in cli.stderr  # the same words after where the value came from
    with pytest.raises(rockdem.PresetError, match="cannot open the preset file"):
        rockdem.load(str(tmp_path / "missing.json"))
    with pytest.raises(rockdem.PresetError, match="material.nope"):
        rockdem.load(KIMACHI, set={"material.nope": 1})


def test_non_finite_numbers_are_refused_with_their_place():
    # They reached the JSON parser and came back as a RuntimeError naming no field (issue 42).
    for bad in (float("nan"), float("inf"), -float("inf")):
        with pytest.raises(rockdem.PresetError, match="set: material.tension.b2: expected finite numbers"):
            rockdem.load(KIMACHI, set={"material.tension.b2": bad})
        with pytest.raises(rockdem.PresetError, match="set: material.tension.b2: expected finite numbers"):
            rockdem.load(KIMACHI).set({"material.tension.b2": bad})
        with pytest.raises(rockdem.PresetError, match="vary: material.tension.b2: expected finite numbers"):
            rockdem.sweep(rockdem.load(KIMACHI), vary={"material.tension.b2": [0.0, bad]})
    preset = json.loads(open(KIMACHI).read())
    preset["material"]["tension"]["b2"] = float("nan")
    with pytest.raises(rockdem.PresetError, match="<dict>: expected finite numbers"):
        rockdem.load(preset)


def test_simulation_refuses_steps_and_strains_it_cannot_take():
    simulation = rockdem.Simulation(rockdem.load(LATTICE, set=SMALL))
    for strain in (float("nan"), -1.0, float("inf")):
        with pytest.raises(ValueError, match="expected a finite strain magnitude"):
            simulation.run_to_strain(strain)
    with pytest.raises(ValueError, match="expected n ≥ 0 steps, found -5"):
        simulation.step(-5)
    for held in (0.0, -1.0):  # |strain| would never grow to it: it stepped to test.max_steps
        simulation.set_grip_speed(held)
        with pytest.raises(ValueError, match="so .strain. does not grow to it"):
            simulation.run_to_strain(1e-4)
    assert simulation.now["step"] == 0


def test_ctrl_c_stops_a_long_step():
    # 0.5 of strain takes about 1.3 million steps: Ctrl-C must not wait for them.
    simulation = rockdem.Simulation(rockdem.load(LATTICE, set=dict(SMALL, **{"test.stop_fraction": 0, "test.max_strain": 0.5})))
    threading.Timer(0.5, _thread.interrupt_main).start()
    with pytest.raises(KeyboardInterrupt):
        simulation.step(10**9)
    assert 0 < simulation.now["step"] < 10**6


def test_two_threads_give_the_results_of_one_after_the_other():
    scenarios = [rockdem.load(LATTICE, set=dict(SMALL, **{"material.tension.strength": s})) for s in (6e6, 7e6)]
    alone = [s.run().metrics for s in scenarios]
    together = [None, None]

    def run(k):
        together[k] = scenarios[k].run().metrics

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(alone, together):
        assert all(a[key] == b[key] for key in MEASURES)


def test_simulation_steps_unloads_and_shows_its_state(tmp_path):
    changes = dict(SMALL, **{"test.stop_fraction": 0})
    sim = rockdem.Simulation(rockdem.load(LATTICE, set=changes))
    assert sim.run_to_strain(3e-4)
    loaded = sim.now
    assert loaded["strain"] >= 3e-4 and loaded["stress_pa"] > 0
    sim.set_grip_speed(-1.0)
    while sim.now["stress_pa"] > 0 and sim.step(10):
        pass
    assert abs(sim.now["strain"]) < 1e-2 * loaded["strain"]  # elastic: back to where it started
    state = sim.state
    assert len(state["x_m"]) == 72 and len(state["contact_state"]) > 0 and set(state["contact_state"]) == {0.0}
    top_y = float(state["y_m"][-1])
    sim.set_grip_speed(1.0)
    sim.step(200)
    assert state["y_m"][-1] > top_y  # a view of the live array: the top grip has moved up since
    assert len(sim.rows["strain"]) > 10
    sim.frame(str(tmp_path / "frame.png"))
    assert (tmp_path / "frame.png").read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(rockdem.PresetError, match="expected a packing"):
        rockdem.Simulation(rockdem.load(KIMACHI))
    implicit = rockdem.Simulation(rockdem.load(LATTICE, set=dict(SMALL, **{"solver.kind": "implicit"})))
    with pytest.raises(ValueError, match="explicit solver"):
        implicit.set_grip_speed(-1.0)


def test_records_are_flat_and_carry_the_sweeps_values():
    results = rockdem.sweep(rockdem.load(KIMACHI), vary={"material.tension.b4": [-5000, -2000], "material.tension.b2": [0, -1e8]})
    records = rockdem.records(results)
    assert [(r["material.tension.b4"], r["material.tension.b2"]) for r in records] == [(-5000, 0), (-5000, -1e8), (-2000, 0), (-2000, -1e8)]
    for result, record in zip(results, records):
        assert record["peak_stress_pa"] == result.metrics["peak_stress_pa"]
        assert all(not isinstance(v, (dict, list)) for v in record.values())
        assert not any(k.startswith("preset.") for k in record) and record["provenance.preset_hash"]
    lattice = rockdem.load(LATTICE, set=SMALL).run().to_dict()
    assert lattice["targets.peak_stress_pa.target"] == 3.5e6 and lattice["warnings"] == ""
    assert rockdem.load(KIMACHI).run().varied == {}


def test_progress_hears_every_recorded_row_and_its_error_is_raised_after_the_run():
    heard = []
    result = rockdem.load(LATTICE, set=SMALL).run(progress=heard.append)
    # Each row as the run records it (every output.record_every steps); curve.csv adds a few
    # rows of events (the last one, a row where a contact first yields) that progress does not hear.
    steps = list(result.curve["step"])
    heard_steps = [row["step"] for row in heard]
    assert heard_steps == sorted(heard_steps) and set(heard_steps) <= set(steps) and len(heard) >= len(steps) - 5
    by_step = dict(zip(steps, result.curve["stress_pa"]))
    assert [row["stress_pa"] for row in heard] == pytest.approx([by_step[row["step"]] for row in heard], rel=1e-9, abs=1e-3)  # curve.csv's digits

    def failing(row):
        failing.calls += 1
        raise RuntimeError("stop here")
    failing.calls = 0
    with pytest.raises(RuntimeError, match="stop here"):
        rockdem.load(LATTICE, set=SMALL).run(progress=failing)
    assert failing.calls == 1


def test_a_result_shows_its_frame_and_measures_inline():
    page = rockdem.load(LATTICE, set=SMALL).run()._repr_html_()
    assert page.count("<img src=\"data:image/png;base64,") == 1 and "peak_stress_pa" in page


def test_study_calibrate_and_reproduce_read_their_folders_back(tmp_path):
    study = rockdem.study(str(PRESETS.parent / "tests" / "data" / "small-packing-study.json"), out=str(tmp_path / "study"))
    csv_rows = (tmp_path / "study" / "study.csv").read_text().splitlines()
    assert study.status == 0 and len(study.records) == len(csv_rows) - 1 == 8
    assert isinstance(study.records[0]["peak_stress_pa"], float) and study.summary
    fit = rockdem.calibrate(KIMACHI, target_curve=str(PRESETS.parent / "tests" / "data" / "kimachi-micro-synthetic-curve.csv"),
                            out=str(tmp_path / "fit"), max_runs=200)
    assert fit.records and {"strain", "target_stress_pa", "fitted_stress_pa"} <= set(fit.records[0]) and "fit.png" in fit.pictures
    assert fit.summary["evaluations"] > 0
    with pytest.raises(FileNotFoundError, match="not written"):
        fit.picture("nothing.png")
    with pytest.raises(rockdem.PresetError, match="cannot open"):
        rockdem.study(str(tmp_path / "missing.json"), out=str(tmp_path / "none"))


def test_bundled_presets_and_the_program_through_python():
    assert rockdem.bundled("kimachi-sandstone-micro-traction") == str(Path(rockdem.preset_dir()) / "kimachi-sandstone-micro-traction.json")
    with pytest.raises(rockdem.PresetError, match="no bundled preset 'granite'; the bundled ones: akiyoshi"):
        rockdem.bundled("granite")
    version = subprocess.run([os.environ.get("PYTHON", "/usr/bin/python3"), "-m", "rockdem", "--version"], check=True,
                             capture_output=True, text=True).stdout
    assert version == subprocess.run([ROCKDEM, "--version"], check=True, capture_output=True, text=True).stdout
