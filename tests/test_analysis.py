#!/usr/bin/env python3
"""Every analysis/ script on outputs these tests make (small simulated data): each image is
written, non-blank and of the expected size; the report opens in headless Chromium and its
screenshot is not blank."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np
from matplotlib import image as mpimg

liraco = sys.argv[1]
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
analysis = os.path.join(root, "analysis")
python = sys.executable
tmp = tempfile.mkdtemp(prefix="liraco-analysis-")
failures = 0
XI_NAMES = ["roll_deg", "pitch_deg", "yaw_deg", "tx_m", "ty_m", "tz_m"]


def run(*args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)


def check_image(path, height, width):
    global failures
    if not os.path.exists(path):
        print(f"FAIL: {path} was not written")
        failures += 1
        return
    pixels = mpimg.imread(path)
    spread = float(np.std(pixels[..., :3]))
    ok = pixels.shape[0] == height and pixels.shape[1] == width and spread > 0.02
    failures += 0 if ok else 1
    print(f"{'ok' if ok else 'FAIL'}: {os.path.basename(path)} {pixels.shape[1]}x{pixels.shape[0]} "
          f"(expected {width}x{height}), pixel std {spread:.3f}")


try:
    for script in ["overlay.py", "curves.py", "slices.py", "trials.py", "thresholds.py", "report.py", "realism.py",
                   "study.py", "compare.py", "grid.py"]:
        run(python, os.path.join(analysis, script), "--help")
    result = os.path.join(tmp, "result")
    run(liraco, "demo", "--out", result, "--frames", "3", "--lidar-beams", "16", "--starts", "0")
    data = os.path.join(result, "data")
    check_image(os.path.join(result, "overlay.png"), 540, 2080)  # written by calibrate by default
    with h5py.File(os.path.join(result, "landscape.h5"), "r") as curves:  # so is landscape.h5
        estimate = json.load(open(os.path.join(result, "calibration.json")))["estimate"]["xi"]
        centre = [float(v) for v in curves.attrs["centre_xi"]]
        source = curves.attrs["centre_source"]
        source = source.decode() if isinstance(source, bytes) else str(source)
        ok = (source == "estimate" and len(curves["curves"]) == 6
              and np.allclose(centre, [estimate[n] for n in XI_NAMES], atol=1e-9))
        failures += 0 if ok else 1
        print(f"{'ok' if ok else 'FAIL'}: calibrate's landscape.h5 holds the six curves around the estimate")
    run(liraco, "landscape", data, "--centre", os.path.join(result, "calibration.json"), "--out",
        os.path.join(result, "landscape-result.h5"), "--curve-range-deg", "2", "--curve-range-m", "0.5",
        "--slices", "yaw:x,roll:pitch", "--slice-steps", "9", "--grid", "yaw,x,y", "--grid-steps", "5")
    run(liraco, "landscape", data, "--centre", os.path.join(result, "calibration.json") + ":initial", "--out",
        os.path.join(result, "landscape-guess.h5"), "--curve-range-deg", "2", "--curve-range-m", "0.5")
    run(liraco, "trials", data, "--trials", "3", "--starts", "0", "--max-evals", "100", "--lock", "roll,pitch,z",
        "--out", os.path.join(result, "trials-guesses.h5"))
    run(liraco, "trials", data, "--experiment", "thresholds", "--thresholds", "40:70,60:90", "--trials", "1",
        "--starts", "0", "--max-evals", "60", "--lock", "roll,pitch,z", "--out", os.path.join(result, "trials-thresholds.h5"))
    figures = os.path.join(tmp, "figures")
    os.makedirs(figures)
    run(python, os.path.join(analysis, "curves.py"), os.path.join(result, "landscape-guess.h5"),
        os.path.join(result, "landscape-result.h5"), "--labels", "guess", "result", "--result",
        os.path.join(result, "calibration.json"), "--out", os.path.join(figures, "curves.png"))
    check_image(os.path.join(figures, "curves.png"), 800, 1500)
    run(python, os.path.join(analysis, "slices.py"), os.path.join(result, "landscape-result.h5"), "--out",
        os.path.join(figures, "slices.png"))
    check_image(os.path.join(figures, "slices.png"), 430, 1000)
    run(python, os.path.join(analysis, "grid.py"), os.path.join(result, "landscape-result.h5"), "--out",
        os.path.join(figures, "grid.png"))
    check_image(os.path.join(figures, "grid.png"), 480, 780)
    run(python, os.path.join(analysis, "trials.py"), os.path.join(result, "trials-guesses.h5"), "--out",
        os.path.join(figures, "trials.png"))
    check_image(os.path.join(figures, "trials.png"), 800, 1500)
    run(python, os.path.join(analysis, "thresholds.py"), os.path.join(result, "trials-thresholds.h5"), "--out",
        os.path.join(figures, "thresholds.png"))
    check_image(os.path.join(figures, "thresholds.png"), 800, 1500)
    # A scene given as a file (here the urban preset's own) runs under its stem, numbered beside the preset's.
    scene_file = os.path.join(tmp, "urban.json")
    shutil.copy(os.path.join(os.path.dirname(analysis), "data", "scenes", "urban.json"), scene_file)
    run(liraco, "study", "--scenes", "urban," + scene_file, "--variants", "2", "--frames", "2", "--lidar-beams", "16",
        "--trials", "1", "--starts", "0", "--max-evals", "60", "--no-profile", "--out", os.path.join(result, "study.h5"))
    run(python, os.path.join(analysis, "study.py"), os.path.join(result, "study.h5"), "--out",
        os.path.join(figures, "study.png"), "--table", os.path.join(figures, "study.md"))
    check_image(os.path.join(figures, "study.png"), 800, 1500)
    with open(os.path.join(figures, "study.md")) as handle:
        rows = handle.read().splitlines()
    all_row = next((i for i, r in enumerate(rows) if r.startswith("| all |")), -1)
    totals_within = next((r for r in rows if r.startswith("| truth within 2 sigma |")), "")
    verdicts = next((r for r in rows if r.startswith("Runs meeting the bars:")), "")
    counted = [int(w) for w in verdicts.replace(";", " ").replace(".", " ").split() if w.isdigit()]
    ok = all_row == 6 and all(any(r.startswith(f"| {run} |") for r in rows) for run in ["urban_v1", "urban-2_v2"]) \
        and [c.split("/")[0].strip() for c in rows[all_row].split("|")[3:9]] == [c.split(" of ")[0].strip() for c in totals_within.split("|")[2:8]] \
        and len(counted) == 4 and counted[1] == 4 and counted[0] + counted[2] + counted[3] == 4 \
        and all(r.rstrip().endswith(("| bars |", "| flags |", "| no |")) for r in rows[2:6])
    failures += 0 if ok else 1
    print(f"{'ok' if ok else 'FAIL'}: study.md has a row per world x variant with its verdict, the family's total "
          f"and the totals table agreeing with it")
    run(liraco, "compare", data, "--trials", "2", "--starts", "0", "--max-evals", "60", "--lock", "roll,pitch,z",
        "--out", os.path.join(result, "compare"))
    run(python, os.path.join(analysis, "compare.py"), os.path.join(result, "compare", "compare.h5"), "--out",
        os.path.join(figures, "compare.png"))
    check_image(os.path.join(figures, "compare.png"), 800, 1500)
    with open(os.path.join(result, "compare", "compare.md")) as handle:
        table = [row for row in handle.read().splitlines() if row.startswith("| ")]
    # The header, the reference, then liraco (roll, pitch and z locked: '-'), icp (all six), tm ('-' but
    # x and y), fmt ('-' but yaw, x, y); every estimated column has one bold mean.
    cells = [row.split("|")[2:8] for row in table[1:]]
    ok = (len(table) == 6 and [c.strip() == "-" for c in cells[1]] == [True, True, False, False, False, True]
          and [c.strip() == "-" for c in cells[3]] == [True, True, True, False, False, True]
          and [c.strip() == "-" for c in cells[4]] == [True, True, False, False, False, True]
          and all(sum("**" in row[k] for row in cells[1:]) == 1 for k in range(6)))
    failures += 0 if ok else 1
    print(f"{'ok' if ok else 'FAIL'}: compare.md has the paper's table, '-' where a method cannot estimate")
    for seed in ("1", "2"):
        run(liraco, "simulate", "--rig", "orr", "--frames", "2", "--lidar-beams", "8", "--seed", seed,
            "--out", os.path.join(tmp, "orr-" + seed))
    run(python, os.path.join(analysis, "realism.py"), os.path.join(tmp, "orr-1"), os.path.join(tmp, "orr-2"),
        "--out", os.path.join(figures, "realism.png"))
    check_image(os.path.join(figures, "realism.png"), 950, 1600)
    run(liraco, "report", result)
    report = os.path.join(result, "report.html")
    text = open(report).read()
    for needle in ["Estimate", "data:image/png;base64", "Local optima", "Intensity thresholds", "1-D cost curves",
                   "the data pin that parameter down"]:
        if needle not in text:
            print(f"FAIL: report.html lacks '{needle}'")
            failures += 1
    # The report flags exactly what calibrate flagged.
    flagged = [name for name, p in json.load(open(os.path.join(result, "calibration.json")))["uncertainty"]["parameters"].items()
               if p["poorly_constrained"]]
    if ("POORLY CONSTRAINED" in text) != bool(flagged):
        print(f"FAIL: report.html's POORLY CONSTRAINED does not match calibrate's flags {flagged}")
        failures += 1
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        print("FAIL: chromium is not installed (.ci/install-deps installs Debian's chromium)")
        failures += 1
    else:
        shot = os.path.join(tmp, "report.png")
        subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                        "--disable-background-networking", "--disable-component-update", "--disable-sync",
                        f"--user-data-dir={os.path.join(tmp, 'chromium-profile')}", f"--screenshot={shot}",
                        "--window-size=1280,1600", "file://" + report],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=120)
        check_image(shot, 1600, 1280)
finally:
    shutil.rmtree(tmp, ignore_errors=True)
print(f"{'ok' if failures == 0 else 'FAIL'}: analysis scripts and report, {failures} failures")
sys.exit(1 if failures else 0)
