#!/usr/bin/env python3
"""Every `liraco trials` trial is exactly what `liraco calibrate` returns from that trial's guess
with that trial's seed (one pipeline: the multi-start, the profile intervals, a better profile
point adopted): on a small simulated rig always, and on the real ORR sample when it is there."""
import json
import os
import subprocess
import sys
import tempfile

import h5py

liraco, orr = sys.argv[1], sys.argv[2]
tmp = tempfile.mkdtemp(prefix="liraco-trials-")
budget = ["--starts", "1", "--max-evals", "120", "--lock", "roll,pitch,z"]
failures = 0


def run(*args):
    subprocess.run([liraco, *args], check=True, stdout=subprocess.DEVNULL)


def compare(label, dataset, extra):
    global failures
    trials = os.path.join(tmp, label + ".h5")
    run("trials", dataset, "--trials", "3", "--seed", "7", *budget, *extra, "--out", trials)
    with h5py.File(trials, "r") as f:
        starts, ends, seeds = f["start_xi"][...], f["end_xi"][...], f["trial_seed"][...]
    names = ["roll_deg", "pitch_deg", "yaw_deg", "tx_m", "ty_m", "tz_m"]
    for k in range(len(starts)):
        out = os.path.join(tmp, f"{label}-{k}")
        run("calibrate", dataset, "--init-xi", ",".join(repr(float(v)) for v in starts[k]), "--seed", str(int(seeds[k])),
            *budget, *extra, "--no-figures", "--no-curves", "--out", out)
        with open(os.path.join(out, "calibration.json")) as handle:
            estimate = json.load(handle)["estimate"]["xi"]
        # calibration.json states xi through the 4x4 and back: equal to rounding (1e-9), while a
        # different procedure differs by far more.
        worst = max(abs(estimate[n] - ends[k][i]) for i, n in enumerate(names))
        ok = worst < 1e-9
        failures += 0 if ok else 1
        print(f"{'ok' if ok else 'FAIL'}: {label} trial {k}: calibrate from its guess differs by {worst:.3g}")


run("demo", "--out", os.path.join(tmp, "demo"), "--frames", "3", "--lidar-beams", "16", "--starts", "0")
compare("simulated", os.path.join(tmp, "demo", "data"), [])
if os.path.isdir(orr):
    compare("orr", orr, ["--frames", "2"])
else:
    print(f"skipped the real ORR sample: {orr} is absent")
print(f"{failures} failures")
sys.exit(1 if failures else 0)
