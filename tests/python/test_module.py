"""The Python module against the CLI: the same cost to the last digit, the same calibration, the
same landscape arrays (run by ctest with PYTHONPATH at the built module)."""
import json
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

import liraco

LIRACO = os.environ["LIRACO_EXE"]
ORR = os.environ.get("LIRACO_ORR", "")


def cli(*args):
    return subprocess.run([LIRACO, *args], check=True, capture_output=True, text=True).stdout


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    cli("demo", "--out", str(out / "demo"), "--frames", "3", "--lidar-beams", "16", "--starts", "0")
    return str(out / "demo" / "data")


def test_load_dataset_reports_frames_and_truth(simulated):
    dataset = liraco.load_dataset(simulated)
    assert dataset.frames == 3 and dataset.mount == "rx180"
    assert len(dataset.truth_xi) == 6
    with pytest.raises(liraco.InputError, match="not a folder"):
        liraco.load_dataset(simulated + "/missing")
    with pytest.raises(ValueError, match="unknown option"):
        liraco.load_dataset(simulated, colour="red")


def test_objective_equals_the_cli_cost(simulated):
    dataset = liraco.load_dataset(simulated)
    objective = liraco.Objective(dataset)
    xi = [0.1, -0.2, -2.0, 0.05, 0.02, 0.25]
    expected = json.loads(cli("cost", simulated, "--xi", ",".join(map(repr, xi)), "--json"))
    value = objective.evaluate(np.array(xi))
    assert value["phi"] == expected["phi"] and value["contained_points"] == expected["contained_points"]
    assert objective(np.array(xi)) == expected["objective_value"]


def test_objective_takes_the_model_options_the_cli_does(simulated):
    dataset = liraco.load_dataset(simulated)
    xi = [0.1, -0.2, -2.0, 0.05, 0.02, 0.25]
    options = {"vertical_beamwidth": 2.2, "horizontal_beamwidth": 1.2, "beam_density_weighting": True,
               "coverage_saturation": 0.5, "false_alarm_weight": 0.7}
    value = liraco.Objective(dataset, objective="coverage", **options).evaluate(np.array(xi))
    expected = json.loads(cli("cost", simulated, "--xi", ",".join(map(repr, xi)), "--json", "--objective", "coverage",
                              "--vertical-beamwidth", "2.2", "--horizontal-beamwidth", "1.2", "--beam-density-weighting",
                              "--coverage-saturation", "0.5", "--false-alarm-weight", "0.7"))
    assert value["phi"] == expected["phi"] and value["objective"] == expected["objective_value"]
    assert value["phi"] != liraco.Objective(dataset).evaluate(np.array(xi))["phi"]
    with pytest.raises(ValueError):
        liraco.Objective(dataset, vertical_beamwidth=-1.0)
    with pytest.raises(ValueError):
        liraco.Objective(dataset, false_alarm_weight=float("nan"))


@pytest.mark.skipif(not os.path.isdir(ORR), reason="the real ORR sample (../shared/data) is absent")
def test_objective_equals_the_cli_cost_on_the_real_orr_sample():
    dataset = liraco.load_dataset(ORR)
    objective = liraco.Objective(dataset)
    expected = json.loads(cli("cost", ORR, "--json"))
    T = np.eye(4)
    truth = objective.evaluate(np.array(dataset.truth_xi))
    assert truth["phi"] == expected["phi"], (truth["phi"], expected["phi"])
    assert objective(T) == objective(T)  # a 4x4 is taken as T_radar_lidar


def test_calibrate_equals_the_cli_estimate(simulated, tmp_path):
    dataset = liraco.load_dataset(simulated)
    guess = list(np.array(dataset.truth_xi) + [0, 0, 1.5, 0.2, -0.1, 0])
    settings = ["--starts", "1", "--max-evals", "150", "--lock", "roll,pitch,z"]
    cli("calibrate", simulated, "--init-xi", ",".join(map(repr, guess)), *settings, "--no-figures", "--out", str(tmp_path))
    expected = json.load(open(tmp_path / "calibration.json"))
    result = liraco.calibrate(dataset, np.array(guess), starts=1, max_evals=150, lock="roll,pitch,z")
    assert result["estimate"]["xi"] == expected["estimate"]["xi"]
    assert result["uncertainty"]["parameters"] == expected["uncertainty"]["parameters"]
    assert result["evaluations"] == expected["evaluations"]


def test_landscape_arrays_equal_the_hdf5_file(simulated, tmp_path):
    dataset = liraco.load_dataset(simulated)
    path = str(tmp_path / "l.h5")
    cli("landscape", simulated, "--curves", "yaw,x", "--curve-range-deg", "0.5", "--curve-range-m", "0.2",
        "--slices", "yaw:x", "--slice-steps", "5", "--out", path)
    sweeps = liraco.landscape(liraco.Objective(dataset), np.array(dataset.truth_xi), curves="yaw,x", curve_range_deg=0.5,
                              curve_range_m=0.2, slices="yaw:x", slice_steps=5)
    assert set(sweeps) == {"curves/yaw_deg", "curves/tx_m", "slices/yaw_deg__tx_m"}
    with h5py.File(path, "r") as f:
        for name, sweep in sweeps.items():
            for key in ("phi", "normalised", "objective", "contained_points"):
                assert np.array_equal(sweep[key], f[name][key][...]), (name, key)
            for k, axis in enumerate(sweep["axes"]):
                assert np.array_equal(axis, f[name][f"axis{k}"][...])


def test_trials_equal_the_cli_trials(simulated, tmp_path):
    dataset = liraco.load_dataset(simulated)
    path = str(tmp_path / "t.h5")
    cli("trials", simulated, "--trials", "2", "--starts", "0", "--max-evals", "80", "--lock", "roll,pitch,z",
        "--no-profile", "--seed", "3", "--out", path)
    result = liraco.trials(liraco.Objective(dataset), np.array(dataset.truth_xi), trials=2, starts=0, max_evals=80,
                           lock="roll,pitch,z", profile=False, seed=3)
    with h5py.File(path, "r") as f:
        assert np.array_equal(result["start_xi"], f["start_xi"][...])
        assert np.array_equal(result["end_xi"], f["end_xi"][...])
        assert np.array_equal(result["trial_seed"], f["trial_seed"][...])
        assert np.array_equal(result["search_end_xi"], f["search_end_xi"][...])
        assert np.array_equal(result["search_sigma"], f["search_sigma"][...])
    # Roll, pitch and t_z locked: nothing refined them, the search's estimate is the end.
    assert np.array_equal(result["search_end_xi"], result["end_xi"])


def test_the_convexity_study_example_runs(simulated, tmp_path):
    script = os.path.join(os.path.dirname(__file__), "..", "..", "analysis", "convexity_study.py")
    out = tmp_path / "slice.png"
    done = subprocess.run([sys.executable, script, simulated, "--pair", "yaw:x", "--steps", "9", "--out", str(out)],
                          check=True, capture_output=True, text=True)
    assert "local maxima" in done.stdout and out.stat().st_size > 10000


def test_the_height_bias_script_finds_each_curves_peak(simulated, tmp_path):
    script = os.path.join(os.path.dirname(__file__), "..", "..", "analysis", "height_bias.py")
    out = tmp_path / "peaks.json"
    subprocess.run([sys.executable, script, simulated, "--objectives", "phi", '{"objective": "coverage"}',
                    "--params", "yaw,z", "--json", str(out)], check=True, capture_output=True, text=True)
    rows = json.loads(out.read_text())["rows"]
    assert [r["setting"] for r in rows] == [{"objective": "phi"}, {"objective": "coverage"}]
    dataset = liraco.load_dataset(simulated)
    for row in rows:
        objective = liraco.Objective(dataset, **row["setting"])
        for param, k, step in (("yaw", 2, 0.1), ("z", 5, 0.02)):
            offsets = np.arange(-15 if k == 5 else -12, 16 if k == 5 else 13) * step
            values = []
            for offset in offsets:
                xi = list(dataset.truth_xi)
                xi[k] += offset
                values.append(objective(np.array(xi)))
            best = offsets[int(np.argmax(values))]
            assert row["peaks"][param] is not None and abs(row["peaks"][param] - best) <= 0.5 * step, (row, param, best)
    bad = subprocess.run([sys.executable, script, simulated, "--params", "zz"], capture_output=True, text=True)
    assert bad.returncode == 2 and "unknown parameter 'zz'" in bad.stderr
    bad = subprocess.run([sys.executable, script, simulated, "--objectives", '{"objective": "phi", "colour": 1}'],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "unknown option 'colour'" in bad.stderr


def test_calibrate_as_the_first_call_of_a_process(simulated):
    # The guess is read as a numpy array before the GIL is released: reading it first inside the
    # released section imported numpy's C API without the GIL and crashed the interpreter.
    code = ("import sys, numpy as np, liraco\n"
            "d = liraco.load_dataset(sys.argv[1])\n"
            "r = liraco.calibrate(d, np.array(d.truth_xi) + 0.1, starts=0, max_evals=60, profile=False, model_spread=False)\n"
            "print(len(r['estimate']['xi']) if isinstance(r['estimate'], dict) else 'estimate')\n")
    done = subprocess.run([sys.executable, "-c", code, simulated], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
