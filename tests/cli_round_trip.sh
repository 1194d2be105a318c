#!/usr/bin/env bash
# simulate -> inspect -> calibrate -> cost, for the layouts, through the CLI.
set -eu
liraco="$1"
python="${2:-python3}"  # needs h5py (Debian: /usr/bin/python3)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for layout in boreas orr; do
  "$liraco" demo --layout "$layout" --out "$tmp/$layout" --frames 3 --lidar-beams 16 --starts 0 \
    --truth-xi 0.2,-0.1,0.5,0.05,-0.04,0.2 --perturbation 0.5,0.5,1.5,0.2,-0.2,0.1 >"$tmp/$layout.log"
  "$liraco" inspect "$tmp/$layout/data" --json >"$tmp/$layout.json"
  python3 - "$tmp/$layout.json" "$layout" <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
assert report["layout"] == sys.argv[2], report["layout"]
assert report["frame_count"] == 3 and report["problems"] == [], report["problems"]
assert report["ground_truth"]["xi"]["yaw_deg"] - 0.5 < 1e-6
PY
  python3 - "$tmp/$layout/calibration.json" <<'PY'
import json, sys
result = json.load(open(sys.argv[1]))
assert result["cost"]["estimate"]["phi"] > result["cost"]["initial"]["phi"]
err = result["error_vs_truth"]["estimate"]
assert abs(err["yaw_deg"]) < 0.3, err
assert abs(err["tx_m"]) < 0.1 and abs(err["ty_m"]) < 0.1, err
PY
  "$liraco" calibrate "$tmp/$layout/data" --init "$tmp/$layout/calibration.json" --starts 0 --max-evals 50 --out "$tmp/again" >/dev/null
  "$liraco" cost "$tmp/$layout/data" --json >/dev/null
  echo "ok: $layout round trip"
done
# The layouts without metadata: simulate in each, inspect, print the description and read the
# folder with it, calibrate yaw / x / y from the nominal mount alone.
for rig in radiate polar-images; do
  "$liraco" simulate --rig "$rig" --frames 2 --lidar-beams 16 --seed 4 --out "$tmp/$rig" >/dev/null
  "$liraco" inspect "$tmp/$rig" --json >"$tmp/$rig.json"
  "$liraco" inspect "$tmp/$rig" --print-layout >"$tmp/$rig.yaml"
  "$liraco" inspect "$tmp/$rig" --layout "$tmp/$rig.yaml" --json >"$tmp/$rig-described.json"
  python3 - "$tmp/$rig.json" "$tmp/$rig-described.json" "$rig" <<'PY'
import json, sys
detected, described = (json.load(open(p)) for p in sys.argv[1:3])
assert detected["layout"] == sys.argv[3] and described["layout"] == "described", (detected["layout"], described["layout"])
assert detected["frame_count"] == described["frame_count"] == 2
assert detected["ground_truth"]["T_radar_lidar"] == described["ground_truth"]["T_radar_lidar"]
assert all(not p["fatal"] for p in detected["problems"]), detected["problems"]
PY
  "$liraco" calibrate "$tmp/$rig" --init-xi 0,0,0,0,0,0 --lock roll,pitch,z --starts 0 --no-curves --out "$tmp/$rig-result" >/dev/null
  python3 - "$tmp/$rig-result/calibration.json" <<'PY'
import json, sys
err = json.load(open(sys.argv[1]))["error_vs_truth"]["estimate"]
assert abs(err["yaw_deg"]) < 0.5 and abs(err["tx_m"]) < 0.2 and abs(err["ty_m"]) < 0.2, err
PY
  echo "ok: $rig simulate -> inspect -> describe -> calibrate"
done
# Driving data through liraco simulate: the loaders read the motion back.
"$liraco" simulate --rig boreas --frames 3 --drive 10,5 --lidar-beams 8 --seed 3 --out "$tmp/drive-boreas" >/dev/null
# The calibration below: 16 beams and a turn of 15 deg/s (drive-orr-turn). On a straight drive
# the time offset trades against t_x (each 10 ms is 8 cm along the drive, which t_x absorbs):
# with 3 deg/s the refined optimum sat at +20 ms once the refinement converged. The turn moves
# points by an amount that grows with their range, which no translation absorbs.
"$liraco" simulate --rig orr --frames 3 --drive 8,-3 --lidar-beams 16 --seed 3 --out "$tmp/drive-orr" >/dev/null
"$liraco" simulate --rig orr --frames 3 --drive 8,-15 --lidar-beams 16 --seed 3 --out "$tmp/drive-orr-turn" >/dev/null
# A thinned log: one sweep per 12 m (5 sweep periods at 10 m/s, 6 at 8 m/s), still read at its speed.
"$liraco" simulate --rig boreas --frames 3 --drive 10,5 --sweep-spacing 12 --lidar-beams 8 --seed 3 --out "$tmp/drive-thin-boreas" >/dev/null
"$liraco" simulate --rig orr --frames 3 --drive 8,-3 --sweep-spacing 12 --lidar-beams 8 --seed 3 --out "$tmp/drive-thin-orr" >/dev/null
for layout in boreas orr thin-boreas thin-orr; do
  "$liraco" inspect "$tmp/drive-$layout" --pairing overlap --json >"$tmp/drive-$layout.json"
  python3 - "$tmp/drive-$layout.json" "$layout" <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
boreas = sys.argv[2].endswith("boreas")
expected = 10.0 if boreas else 8.0
speeds = [f["speed_mps"] for f in report["frames"]]
assert all(abs(s - expected) < 0.05 for s in speeds), speeds
scans = [len(f["lidar_scans"]) for f in report["frames"]]
assert min(scans) >= (2 if boreas else 4), scans
if sys.argv[2].startswith("thin"):
    times = [f["middle_time_s"] for f in report["frames"]]
    gaps = {round((b - a) * 1000) for a, b in zip(times, times[1:])}
    assert gaps == {(5 if boreas else 6) * 250}, gaps
assert report["stationary_frames"] == 0 and report["problems"] == [], report["problems"]
PY
  echo "ok: $layout driving data reads back at its speed"
done
if "$liraco" simulate --rig boreas --frames 2 --drive 10 --out "$tmp/bad" 2>"$tmp/err"; then echo "FAIL: bad --drive accepted"; exit 1; fi
grep -q "SPEED,YAWRATE" "$tmp/err"
# Driving calibration: motion compensation on by default, the range offset searched (the
# simulator's truth is the layout's own); the time offset asked for but not searched: every
# sweep turns at the same rate, so yaw and t_x absorb any offset (searched, +20 ms once put yaw
# 0.35 deg and t_x 16 cm off), and the calibration says so and keeps it.
"$liraco" calibrate "$tmp/drive-orr-turn" --pairing overlap --init-xi -0.2865,0.4584,0.4518,0.1034,-0.4608,0.2819 --starts 0 --max-evals 200 --no-figures \
  --estimate-time-offset 20:10 --estimate-range-offset 0.1:0.05 --out "$tmp/drive-cal" >"$tmp/drive-cal.log"
python3 - "$tmp/drive-cal/calibration.json" <<'PY'
import json, sys
result = json.load(open(sys.argv[1]))
assert result["options"]["engine"]["motion_compensation"] is True, result["options"]["engine"]
assert result["index"] == "posed", result["index"]
assert [s["log_index"] for s in result["sweeps_used"]] == [0, 1, 2], result["sweeps_used"]
assert all(s["radar_file"].endswith(".png") and "structure_score" not in s for s in result["sweeps_used"])
secondary = result["secondary_parameters"]
time = secondary["time_offset_ms"]
assert time["observability"]["observable"] is False and time["observability"]["unabsorbed_shift_m"] < 0.01, time
assert "estimate" not in time and "yaw / t_x / t_y" in time["not_searched"], time
assert result["options"]["engine"]["lidar_time_offset_ms"] == 0, result["options"]["engine"]
assert abs(secondary["range_offset_m"]["estimate"] - (-0.31)) <= 0.05, secondary["range_offset_m"]
assert len(secondary["range_offset_m"]["values"]) == 5 and len(secondary["range_offset_m"]["objectives"]) == 5
error = result["error_vs_truth"]["estimate"]
assert abs(error["yaw_deg"]) < 0.1 and abs(error["tx_m"]) < 0.06 and abs(error["ty_m"]) < 0.06, error
for name in ("roll_deg", "yaw_deg", "tx_m"):
    assert "start_spread" in result["uncertainty"]["parameters"][name]
PY
grep -q "^LiDAR time offset: not searched (the frames' motions differ too little" "$tmp/drive-cal.log"
echo "ok: driving calibration with compensation and offsets"
# A weaving drive (the simulator's yaw rate changes sign every 2 s) does tell the offset: 12
# sweeps over 3 s, +-40 ms moves points 8 cm apart beyond what an extrinsic absorbs. The search
# runs and its curve peaks at the truth (+-20 ms: 4 cm, under one range cell, not searched).
"$liraco" simulate --rig orr --frames 12 --drive 8,-15 --lidar-beams 16 --seed 3 --out "$tmp/weave" >/dev/null
"$liraco" calibrate "$tmp/weave" --pairing overlap --init-xi -0.2865,0.4584,0.4518,0.1034,-0.4608,0.2819 --starts 0 --max-evals 200 \
  --no-figures --no-profile --no-model-spread --estimate-time-offset 40:10 --out "$tmp/weave-cal" >/dev/null
python3 - "$tmp/weave-cal/calibration.json" <<'PY'
import json, sys
result = json.load(open(sys.argv[1]))
time = result["secondary_parameters"]["time_offset_ms"]
assert time["observability"]["observable"] is True and "not_searched" not in time, time
assert abs(time["estimate"]) <= 5.0 and len(time["values"]) == 9, time
objectives = time["objectives"]
assert objectives.index(max(objectives)) == 4, objectives  # 0 ms, the truth
error = result["error_vs_truth"]["estimate"]
assert abs(error["yaw_deg"]) < 0.1 and abs(error["tx_m"]) < 0.06, error
PY
echo "ok: a drive whose sweeps turn both ways tells the time offset"
# The same with the frames streamed (read while prepared, again for each range offset): the same result.
"$liraco" calibrate "$tmp/drive-orr-turn" --pairing overlap --init-xi -0.2865,0.4584,0.4518,0.1034,-0.4608,0.2819 --starts 0 --max-evals 200 --no-figures \
  --estimate-time-offset 20:10 --estimate-range-offset 0.1:0.05 --stream-frames on --out "$tmp/drive-cal-streamed" >/dev/null
python3 - "$tmp/drive-cal/calibration.json" "$tmp/drive-cal-streamed/calibration.json" <<'PY'
import json, sys
whole, streamed = (json.load(open(path)) for path in sys.argv[1:])
for key in ("estimate", "cost", "secondary_parameters", "uncertainty", "sweeps_used"):
    assert whole[key] == streamed[key], key
PY
test -s "$tmp/drive-cal-streamed/overlay.h5"
echo "ok: streamed frames calibrate as the whole load does"
"$liraco" landscape "$tmp/drive-orr" --pairing overlap --centre truth --curves time,yaw --curve-range-ms 20 --curve-step-ms 5 \
  --out "$tmp/time.h5" >/dev/null
"$python" - "$tmp/time.h5" <<'PY'
import h5py, sys
with h5py.File(sys.argv[1], "r") as f:
    axis = f["/curves/time_offset_ms/axis0"][:]
    phi = f["/curves/time_offset_ms/phi"][:]
    assert f["/curves/time_offset_ms/axis0"].attrs["unit"] in (b"ms", "ms")
    assert len(axis) == 9 and abs(axis[phi.argmax()]) <= 5.0, (axis, phi)
PY
echo "ok: the time offset maps as a landscape curve peaking at the truth"
# The open road has almost nothing at the radar's height: calibrate must not print a confident
# wrong answer -- every parameter off by more than the simulator issue's bar is flagged.
"$liraco" simulate --rig boreas --scene open-road --frames 6 --lidar-beams 32 --truth-xi 0.6,-0.4,-1.8,0.05,-0.08,0.25 --seed 5 \
  --out "$tmp/open" >/dev/null
"$liraco" calibrate "$tmp/open" --init-xi 2.6,-2.4,0.2,0.55,0.32,0.45 --no-figures --out "$tmp/open-cal" >"$tmp/open-cal.log" \
  2>"$tmp/open-cal.err"
grep -q "POORLY CONSTRAINED" "$tmp/open-cal.log"
# A line a stage on stderr, in order, so a long calibration shows it is alive.
grep "^calibrate: " "$tmp/open-cal.err" | sed 's/ (.*//' >"$tmp/open-stages"
printf '%s\n' "calibrate: preparing 6 frames" "calibrate: local search from the guess and 4 random starts" \
  "calibrate: curvature at the estimate" "calibrate: profile intervals" "calibrate: fits under 5 sensor-model variants" \
  "calibrate: preparing the echo objective" "calibrate: roll, pitch and t_z on the echo objective" \
  | diff - "$tmp/open-stages"
python3 - "$tmp/open-cal/calibration.json" <<'PY'
import json, sys
result = json.load(open(sys.argv[1]))
bars = {"roll_deg": 0.3, "pitch_deg": 0.3, "yaw_deg": 0.1, "tx_m": 0.03, "ty_m": 0.03, "tz_m": 0.05}
per = result["uncertainty"]["parameters"]
err = result["error_vs_truth"]["estimate"]
confident_and_wrong = [p for p, bar in bars.items() if abs(err[p]) > bar and not per[p]["poorly_constrained"]]
assert not confident_and_wrong, (confident_and_wrong, err)
assert sum(per[p]["poorly_constrained"] for p in bars) >= 3, per
PY
echo "ok: the open road's result is flagged as poorly constrained"
# A certified optimum: yaw / t_x / t_y on two simulated frames, certified to 2%; the certificate,
# certify.h5 and the figure agree.
"$liraco" simulate --rig boreas --frames 2 --lidar-beams 32 --seed 4 --out "$tmp/cert" >/dev/null
"$liraco" calibrate "$tmp/cert" --init-xi 0,0,-1.5,0.2,-0.1,0.21 --lock roll,pitch,z --bound-deg 5 --bound-m 1 --no-profile \
  --no-model-spread --no-curves --no-figures --certify --certify-gap 2% --out "$tmp/cert-cal" >"$tmp/cert-cal.log" 2>/dev/null
grep -q "^certificate: certified" "$tmp/cert-cal.log"
"$python" analysis/certify.py "$tmp/cert-cal/certify.h5" --out "$tmp/cert-cal/certify.png" >/dev/null
"$python" - "$tmp/cert-cal" <<'PY'
import json, os, sys
import h5py
folder = sys.argv[1]
result = json.load(open(os.path.join(folder, "calibration.json")))
c = result["certificate"]
assert c["certified"] and c["gap"] <= 0.02 and c["stop_reason"] == "gap reached", c
assert c["upper_bound"] >= c["best"] and c["best"] >= c["search_objective"], c
assert abs(result["cost"]["estimate"]["phi"] - c["best"]) <= 1e-9 * c["best"], (result["cost"], c["best"])
assert c["free_parameters"] == ["yaw_deg", "tx_m", "ty_m"] and c["regions"], c
with h5py.File(os.path.join(folder, "certify.h5"), "r") as f:
    boxes = f["/certificate/boxes/upper_bound"][()]
    assert len(boxes) == c["boxes"] and abs(f["/certificate"].attrs["gap"] - c["gap"]) < 1e-15
    assert boxes[0] >= c["upper_bound"] * (1 - 1e-12)  # a part's bound never exceeds its whole's
assert os.path.getsize(os.path.join(folder, "certify.png")) > 10000
PY
echo "ok: a certified optimum, its certificate, certify.h5 and the figure"
