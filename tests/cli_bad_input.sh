#!/usr/bin/env bash
# Bad input and bad options: each gives exactly one line on stderr and a non-zero exit.
set -u
liraco="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

expect_one_line_error() {  # description, expected fragment, command...
  local description="$1" fragment="$2"
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local code=$? lines
  lines=$(wc -l <"$tmp/err")
  if [ "$code" -eq 0 ] || [ "$lines" -ne 1 ] || ! grep -q -- "$fragment" "$tmp/err"; then
    echo "FAIL: $description (exit $code, $lines stderr lines):"; cat "$tmp/err"
    failures=$((failures + 1))
  else
    echo "ok: $description: $(cat "$tmp/err")"
  fi
}

"$liraco" demo --out "$tmp/demo" --frames 3 --lidar-beams 8 --starts 0 >/dev/null 2>&1 || { echo "FAIL: demo"; exit 1; }
data="$tmp/demo/data"
mkdir -p "$tmp/unknown/images"

printf '{"name": "x", "layout": "street", "mater' >"$tmp/truncated-scene.json"
expect_one_line_error "unknown scene" "unknown scene 'mars'" "$liraco" simulate --scene mars --frames 1 --out "$tmp/s1"
expect_one_line_error "truncated scene file" "truncated-scene.json" "$liraco" simulate --scene "$tmp/truncated-scene.json" --frames 1 --out "$tmp/s2"
expect_one_line_error "a radar model as the LiDAR" "not a lidar model" "$liraco" simulate --lidar "$PWD/data/sensors/navtech-cts350x.json" --frames 1 --out "$tmp/s3"
expect_one_line_error "unknown radar model" "unknown radar model" "$liraco" simulate --radar navtech-ciao --frames 1 --out "$tmp/s4"
expect_one_line_error "sweep spacing without a drive" "--sweep-spacing needs --drive" "$liraco" simulate --sweep-spacing 12 --frames 1 --out "$tmp/s5"
expect_one_line_error "a drive at zero speed" "the speed must be positive" "$liraco" simulate --drive 0,5 --frames 1 --out "$tmp/s6"
expect_one_line_error "missing folder" "not a folder" "$liraco" inspect "$tmp/nope"
expect_one_line_error "unknown layout" "unknown dataset layout" "$liraco" inspect "$tmp/unknown"
expect_one_line_error "V_th > W_th" "must not exceed W_th" "$liraco" cost "$data" --v-th 90 --w-th 80
expect_one_line_error "bad xi" "must have 6" "$liraco" cost "$data" --xi 1,2,3
expect_one_line_error "unknown restrainer" "unknown restrainer" "$liraco" cost "$data" --restrainer cubic
expect_one_line_error "unknown index" "unknown index" "$liraco" cost "$data" --index kd
expect_one_line_error "unknown objective" "unknown objective" "$liraco" cost "$data" --objective likelihood
expect_one_line_error "zero coverage saturation" "must be a positive number" "$liraco" cost "$data" --objective coverage --coverage-saturation 0
expect_one_line_error "normalised and coverage at once" "contradicts" "$liraco" cost "$data" --normalised --objective coverage
expect_one_line_error "negative polish rounds" "polish" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --polish-rounds -1 --out "$tmp/r"
expect_one_line_error "unknown algorithm" "unknown algorithm" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --algorithm newton --out "$tmp/r"
expect_one_line_error "bounds exclude the random starts" "inside the bounds" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --bound-m 0.5 --out "$tmp/r"
expect_one_line_error "zero bounds" "bounds must be positive" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --bound-deg 0 --out "$tmp/r"
expect_one_line_error "everything locked" "nothing to calibrate" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --lock roll,pitch,yaw,x,y,z --out "$tmp/r"
expect_one_line_error "radar empty after cropping" "no radar bins left" "$liraco" cost "$data" --min-range 0.99 --max-range 1.0
expect_one_line_error "LiDAR empty after cropping" "no LiDAR points left" "$liraco" cost "$data" --lidar-max-range 0.5
expect_one_line_error "unknown pairing" "unknown pairing" "$liraco" inspect "$data" --pairing all
expect_one_line_error "unknown motion compensation" "must be auto, on or off" "$liraco" cost "$data" --motion-compensation yes
expect_one_line_error "unknown LiDAR stamp" "unknown LiDAR stamp" "$liraco" cost "$data" --lidar-stamp late
expect_one_line_error "absurd time offset" "within +-1000 ms" "$liraco" cost "$data" --lidar-time-offset-ms 5000
expect_one_line_error "bad offset grid" "RANGE:STEP" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --estimate-time-offset 40 --out "$tmp/r"
cp -r "$data" "$tmp/no-motion" && rm -f "$tmp/no-motion/applanix/radar_poses.csv"
expect_one_line_error "compensation without ego-motion" "no ego-motion for this sweep" "$liraco" cost "$tmp/no-motion" --motion-compensation on

cp -r "$data" "$tmp/nocalib" && rm "$tmp/nocalib/calib/T_radar_lidar.txt"
expect_one_line_error "missing calibration, no guess" "no initial guess" "$liraco" calibrate "$tmp/nocalib" --out "$tmp/r"
cp -r "$data" "$tmp/truncated" && f=$(ls "$tmp/truncated/lidar/"*.bin | head -1) && truncate -s -3 "$f"
expect_one_line_error "truncated LiDAR scan" "not a whole number" "$liraco" cost "$tmp/truncated"
cp -r "$data" "$tmp/badpng" && f=$(ls "$tmp/badpng/radar/"*.png | head -1) && head -c 300 "$f" >"$f.cut" && mv "$f.cut" "$f"
expect_one_line_error "truncated radar PNG" "PNG" "$liraco" cost "$tmp/badpng"
[ ! -e "$tmp/r/calibration.json" ] || { echo "FAIL: a failed run left a result file"; failures=$((failures + 1)); }

echo "$failures failures"
[ "$failures" -eq 0 ]
