#!/usr/bin/env bash
# simulate -> inspect -> calibrate -> cost, for both layouts, through the CLI.
set -eu
liraco="$1"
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
# Driving data through liraco simulate: the loaders read the motion back.
"$liraco" simulate --rig boreas --frames 3 --drive 10,5 --lidar-beams 8 --seed 3 --out "$tmp/drive-boreas" >/dev/null
"$liraco" simulate --rig orr --frames 3 --drive 8,-3 --lidar-beams 8 --seed 3 --out "$tmp/drive-orr" >/dev/null
for layout in boreas orr; do
  "$liraco" inspect "$tmp/drive-$layout" --pairing overlap --json >"$tmp/drive-$layout.json"
  python3 - "$tmp/drive-$layout.json" "$layout" <<'PY'
import json, sys
report = json.load(open(sys.argv[1]))
expected = 10.0 if sys.argv[2] == "boreas" else 8.0
speeds = [f["speed_mps"] for f in report["frames"]]
assert all(abs(s - expected) < 0.05 for s in speeds), speeds
scans = [len(f["lidar_scans"]) for f in report["frames"]]
assert min(scans) >= (2 if sys.argv[2] == "boreas" else 4), scans
assert report["stationary_frames"] == 0 and report["problems"] == [], report["problems"]
PY
  echo "ok: $layout driving data reads back at its speed"
done
if "$liraco" simulate --rig boreas --frames 2 --drive 10 --out "$tmp/bad" 2>"$tmp/err"; then echo "FAIL: bad --drive accepted"; exit 1; fi
grep -q "SPEED,YAWRATE" "$tmp/err"
