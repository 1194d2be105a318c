#!/usr/bin/env bash
# Bad input and bad options: each gives exactly one line on stderr and a non-zero exit.
set -u
liraco="$(realpath "$1")"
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
# Described layouts (--layout, liraco.yaml) and the new dataset layouts.
printf 'radar:\n  folder: radar\n  colour: red\n' >"$tmp/bad-layout.yaml"
expect_one_line_error "unknown key in a layout file" "bad-layout.yaml: line 3: radar.colour: unknown key" "$liraco" inspect "$data" --layout "$tmp/bad-layout.yaml"
expect_one_line_error "no such layout" "neither a built-in layout" "$liraco" inspect "$data" --layout kitti
mkdir -p "$tmp/planted"; cp -r "$data/radar" "$data/lidar" "$tmp/planted/"
printf 'lidar:\n  format: [1, 2\n' >"$tmp/planted/liraco.yaml"
expect_one_line_error "broken liraco.yaml in the folder" "liraco.yaml: line" "$liraco" inspect "$tmp/planted"
expect_one_line_error "missing --calib file" "--calib: no such file" "$liraco" inspect "$data" --calib "$tmp/none.yaml"
printf 'lidar_calib:\n  T: [0.6, -0.1]\n  R: [0, 0, 0]\n' >"$tmp/short-calib.yaml"
expect_one_line_error "RADIATE calib with two numbers" "lidar_calib.T must be a list of three numbers" "$liraco" inspect "$data" --calib "$tmp/short-calib.yaml"
cp -r "$PWD/tests/fixtures/radiate" "$tmp/radiate"; rm "$tmp/radiate/Navtech_Polar.txt"
expect_one_line_error "RADIATE without its stamp file" "Navtech_Polar.txt" "$liraco" inspect "$tmp/radiate"
expect_one_line_error "unknown baseline" "unknown baseline 'ndt'" "$liraco" baseline "$data" --method ndt --init truth --out "$tmp/b1"
expect_one_line_error "a baseline image of a million pixels a side" "--bev-extent / --bev-resolution" "$liraco" baseline "$data" --method tm --init truth --bev-resolution 0.05 --bev-extent 300 --out "$tmp/b2"
expect_one_line_error "unknown method to compare" "unknown baseline 'ndt'" "$liraco" compare "$data" --methods liraco,ndt --trials 1 --out "$tmp/c1"
expect_one_line_error "unknown rig" "unknown layout 'kitti'" "$liraco" simulate --rig kitti --frames 1 --out "$tmp/s0"
expect_one_line_error "a drive in a layout without ego-motion" "needs a layout with ego-motion" "$liraco" simulate --rig radiate --drive 10,0 --frames 1 --out "$tmp/s0b"
expect_one_line_error "V_th > W_th" "must not exceed W_th" "$liraco" cost "$data" --v-th 90 --w-th 80
expect_one_line_error "bad xi" "must have 6" "$liraco" cost "$data" --xi 1,2,3
expect_one_line_error "unknown restrainer" "unknown restrainer" "$liraco" cost "$data" --restrainer cubic
expect_one_line_error "unknown index" "unknown index" "$liraco" cost "$data" --index kd
expect_one_line_error "unknown objective" "unknown objective" "$liraco" cost "$data" --objective likelihood
expect_one_line_error "zero coverage saturation" "must be a positive number" "$liraco" cost "$data" --objective coverage --coverage-saturation 0
expect_one_line_error "normalised and coverage at once" "contradicts" "$liraco" cost "$data" --normalised --objective coverage
expect_one_line_error "zero frame stride" "--frame-stride must be 1" "$liraco" cost "$data" --frame-stride 0
expect_one_line_error "negative frame selection" "--select-frames must be 0" "$liraco" cost "$data" --select-frames -2
expect_one_line_error "frame selection under bad thresholds" "threshold" "$liraco" cost "$data" --select-frames 2 --v-th 300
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
expect_one_line_error "prior without a sigma" "not NAME=VALUE:SIGMA" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --prior z=0.2 --out "$tmp/r"
expect_one_line_error "prior of an unknown parameter" "--prior: unknown parameter" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --prior w=1:1 --out "$tmp/r"
expect_one_line_error "zero prior sigma" "positive finite" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --prior z=0.2:0 --out "$tmp/r"
expect_one_line_error "negative antenna tilt" "--antenna-tilt-sigma must be 0 to 5" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --antenna-tilt-sigma -1 --out "$tmp/r"
expect_one_line_error "antenna tilt in trials" "--antenna-tilt-sigma must be 0 to 5" "$liraco" trials "$data" --trials 1 --antenna-tilt-sigma 9 --out "$tmp/r.h5"
expect_one_line_error "echo cell of no bins" "--echo-cell-bins: Value 0 not in range 1 to 64" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --echo-cell-bins 0 --out "$tmp/r"
expect_one_line_error "echo cell in study" "--echo-cell-bins: Value 99 not in range 1 to 64" "$liraco" study --echo-cell-bins 99 --out "$tmp/s.h5"
expect_one_line_error "unknown study scene" "unknown scene" "$liraco" study --scenes mars --out "$tmp/r.h5"
expect_one_line_error "prior in trials" "--prior: " "$liraco" trials "$data" --trials 1 --prior roll=nan:1 --out "$tmp/r.h5"
expect_one_line_error "bad offset grid" "RANGE:STEP" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --estimate-time-offset 40 --out "$tmp/r"
cp -r "$data" "$tmp/no-motion" && rm -f "$tmp/no-motion/applanix/radar_poses.csv"
expect_one_line_error "compensation without ego-motion" "no ego-motion for this sweep" "$liraco" cost "$tmp/no-motion" --motion-compensation on

cp -r "$data" "$tmp/nocalib" && rm "$tmp/nocalib/calib/T_radar_lidar.txt"
expect_one_line_error "missing calibration, no guess" "no initial guess" "$liraco" calibrate "$tmp/nocalib" --out "$tmp/r"
cp -r "$data" "$tmp/truncated" && f=$(ls "$tmp/truncated/lidar/"*.bin | head -1) && truncate -s -3 "$f"
expect_one_line_error "truncated LiDAR scan" "not a whole number" "$liraco" cost "$tmp/truncated"
cp -r "$data" "$tmp/badpng" && f=$(ls "$tmp/badpng/radar/"*.png | head -1) && head -c 300 "$f" >"$f.cut" && mv "$f.cut" "$f"
expect_one_line_error "truncated radar PNG" "PNG" "$liraco" cost "$tmp/badpng"
[ ! -e "$tmp/r" ] || { echo "FAIL: a failed run left its output folder"; failures=$((failures + 1)); }

check() {  # description, then a test command that must succeed
  local description="$1"
  shift
  if "$@"; then echo "ok: $description"; else echo "FAIL: $description"; failures=$((failures + 1)); fi
}

# Resource limits and options: every value checked, parser errors one line with exit 2.
expect_one_line_error "absurd thread count" "--threads must be 0" "$liraco" cost "$data" --threads 100000
"$liraco" cost "$data" --bogus >/dev/null 2>"$tmp/err"
check "a parser error is one prefixed line with exit 2" test $? -eq 2 -a "$(wc -l <"$tmp/err")" -eq 1
check "the parser error names liraco" grep -q "^liraco: error: " "$tmp/err"
expect_one_line_error "nan option" "--v-th: 'nan' is not a finite number" "$liraco" cost "$data" --v-th nan
expect_one_line_error "infinite weight" "--strong-weight: 'inf'" "$liraco" cost "$data" --strong-weight inf
expect_one_line_error "zero radar resolution" "--radar-resolution must be" "$liraco" cost "$data" --radar-resolution 0
expect_one_line_error "nan range offset" "--radar-range-offset" "$liraco" cost "$data" --radar-range-offset nan
expect_one_line_error "nan minimum range" "--min-range" "$liraco" cost "$data" --min-range nan
expect_one_line_error "negative minimum range" "--min-range must be" "$liraco" cost "$data" --min-range -3
expect_one_line_error "yaw 1e20" "within +-360 deg" "$liraco" cost "$data" --xi 0,0,1e20,0,0,0
printf -- '1 0 0 0\n0 1 0 0\n0 0 1 1e300\n0 0 0 1\n' >"$tmp/far.txt"
expect_one_line_error "an extrinsic 1e300 m away" "far.txt: a translation beyond" "$liraco" calibrate "$data" --init "$tmp/far.txt" --out "$tmp/r"
printf '1 0 0\0\001zz 0\n' >"$tmp/binary.txt"
expect_one_line_error "a binary guess file: the NUL escaped, the line whole" "'0\\\\x00\\\\x01zz' is not a finite number" "$liraco" calibrate "$data" --init "$tmp/binary.txt" --out "$tmp/r"
head -c 200000 /dev/zero | tr '\0' '[' >"$tmp/nested.json"
"$liraco" calibrate "$data" --init "$tmp/nested.json" --out "$tmp/r" 2>"$tmp/err" >/dev/null
check "a 200 KB nested guess gives a short line" test "$(wc -c <"$tmp/err")" -lt 1200 -a "$(wc -l <"$tmp/err")" -eq 1
mkfifo "$tmp/fifo.json"
expect_one_line_error "a FIFO as the guess" "not a regular file" timeout 20 "$liraco" calibrate "$data" --init "$tmp/fifo.json" --out "$tmp/r"
expect_one_line_error "overlay frame out of range" "--overlay-frame 99" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --overlay-frame 99 --out "$tmp/r"
start=$(date +%s)
expect_one_line_error "unwritable output, before the search" "/proc/x" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --out /proc/x
check "the unwritable output is found within 20 s" test $(( $(date +%s) - start )) -lt 20
check "no failed calibrate left its output folder" test ! -e "$tmp/r"
expect_one_line_error "curve sampling overflow" "more than 1000001 samples" "$liraco" landscape "$data" --curves yaw --curve-range-deg 1e9 --curve-step-deg 1e-9 --out "$tmp/l.h5"
expect_one_line_error "a grid of 1e15 evaluations" "at most 2.5e8" "$liraco" landscape "$data" --curves none --grid yaw,x,y --grid-steps 100000 --out "$tmp/l.h5"
expect_one_line_error "a grid beyond the budget" "give --force" "$liraco" landscape "$data" --curves none --grid yaw,x,y --grid-steps 300 --out "$tmp/l.h5"
expect_one_line_error "a global grid beyond the budget" "give --force" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --global --grid-steps 30 --out "$tmp/r"
expect_one_line_error "--certify with the coverage objective" "--certify bounds phi only" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --certify --objective coverage --out "$tmp/r"
expect_one_line_error "a --certify-gap that is not a share" "--certify-gap 'abc'" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --certify --certify-gap abc --out "$tmp/r"
expect_one_line_error "a --certify-gap of 150%" "below 100%" "$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --certify --certify-gap 150% --out "$tmp/r"
expect_one_line_error "trials --certify with the normalised cost" "--certify bounds phi only" "$liraco" trials "$data" --certify --objective normalised --trials 1 --out "$tmp/t.h5"
expect_one_line_error "too many trials" "give --force" "$liraco" trials "$data" --trials 200000 --out "$tmp/t.h5"
(cd "$tmp" && mkdir -p cwd && cd cwd && "$liraco" landscape "$data" --curves yaw --curve-range-deg 0.2 --out "" >/dev/null 2>"$tmp/err")
check "an empty --out is refused" grep -q "output path must name a file" "$tmp/err"
check "an empty --out leaves nothing in the folder" test -z "$(ls -A "$tmp/cwd")"
expect_one_line_error "convexity window 0" "--window-deg must be" "$liraco" convexity "$tmp/none.h5" --window-deg 0
expect_one_line_error "convexity window -1" "--window-deg must be" "$liraco" convexity "$tmp/none.h5" --window-deg -1
expect_one_line_error "convexity window nan" "--window-deg: 'nan'" "$liraco" convexity "$tmp/none.h5" --window-deg nan

# Numbers in the ego-motion CSV go through the checked parser.
poses=applanix/radar_poses.csv
for cell in nan inf 1e300; do
  cp -r "$data" "$tmp/csv-$cell"
  awk -F, -v OFS=, -v cell="$cell" 'NR == 3 { $5 = cell } { print }' "$data/$poses" >"$tmp/csv-$cell/$poses"
  expect_one_line_error "a CSV cell $cell" "$poses: line 3" "$liraco" cost "$tmp/csv-$cell"
done
cp -r "$data" "$tmp/csv-header" && head -1 "$data/$poses" >"$tmp/csv-header/$poses"
"$liraco" inspect "$tmp/csv-header" >"$tmp/out" 2>&1
check "a CSV with only its header is a warning" grep -q "warning: .*has no rows" "$tmp/out"
cp -r "$data" "$tmp/twice" && f=$(ls "$tmp/twice/radar/" | head -1) && cp "$tmp/twice/radar/$f" "$tmp/twice/radar/0$f"
expect_one_line_error "the same sweep under two names" "names the same time as" "$liraco" cost "$tmp/twice"

# Resume verifies the checkpoint instead of trusting it.
largs=(landscape "$data" --curves yaw,x --curve-range-deg 0.3 --curve-range-m 0.1 --slices yaw:x --slice-steps 5)
head -c 5000 /dev/urandom >"$tmp/lie.h5.partial"
"$liraco" "${largs[@]}" --out "$tmp/lie.h5" >"$tmp/out" 2>&1
check "a foreign checkpoint is not resumed" grep -q "(0 resumed)" "$tmp/out"

# Every output the CLI writes: a link planted at its name or its old temporary name is never
# written through.
echo precious >"$tmp/victim"
victim_intact() { [ "$(cat "$tmp/victim")" = precious ]; }
mkdir -p "$tmp/linked"
for name in calibration.json T_radar_lidar.txt overlay.h5 overlay.png; do
  ln -s "$tmp/victim" "$tmp/linked/$name.partial"
done
ln -s "$tmp/victim" "$tmp/linked/calibration.json"
ln -s "$tmp/victim" "$tmp/linked/landscape.h5"
"$liraco" calibrate "$data" --init-xi 0,0,0,0,0,0 --starts 0 --max-evals 30 --no-profile --out "$tmp/linked" >/dev/null 2>&1
check "calibrate: planted links not written through" victim_intact
check "calibrate: calibration.json is a file, not the link" test -f "$tmp/linked/calibration.json" -a ! -L "$tmp/linked/calibration.json"
check "calibrate: landscape.h5 is a file, not the link" test -f "$tmp/linked/landscape.h5" -a ! -L "$tmp/linked/landscape.h5"
mkdir -p "$tmp/linked-curves" && ln -s "$tmp/victim" "$tmp/linked-curves/landscape.h5.partial"
expect_one_line_error "calibrate: a link at the curves' checkpoint" "symbolic link" "$liraco" calibrate "$data" \
  --init-xi 0,0,0,0,0,0 --starts 0 --max-evals 30 --no-profile --out "$tmp/linked-curves"
check "calibrate: refused before writing anything" test ! -e "$tmp/linked-curves/calibration.json"
ln -s "$tmp/victim" "$tmp/landscape.h5.partial"
expect_one_line_error "landscape: a link at the checkpoint" "symbolic link" "$liraco" "${largs[@]}" --out "$tmp/landscape.h5"
rm "$tmp/landscape.h5.partial" && ln -s "$tmp/victim" "$tmp/landscape.h5"
"$liraco" "${largs[@]}" --out "$tmp/landscape.h5" >/dev/null 2>&1
check "landscape: a link at the output is replaced" test -f "$tmp/landscape.h5" -a ! -L "$tmp/landscape.h5"
ln -s "$tmp/victim" "$tmp/trials.h5.partial" && ln -s "$tmp/victim" "$tmp/trials.h5"
expect_one_line_error "trials: a link at the checkpoint" "symbolic link" "$liraco" trials "$data" --trials 1 --starts 0 \
  --max-evals 20 --no-profile --out "$tmp/trials.h5"
rm "$tmp/trials.h5.partial"
"$liraco" trials "$data" --trials 1 --starts 0 --max-evals 20 --no-profile --out "$tmp/trials.h5" >/dev/null 2>&1
check "trials: planted links not written through" test -f "$tmp/trials.h5" -a ! -L "$tmp/trials.h5"
check "trials: the victim is intact" victim_intact
ln -s "$tmp/victim" "$tmp/study.h5.partial"
expect_one_line_error "study: a link at the checkpoint" "symbolic link" "$liraco" study --scenes urban --variants 1 \
  --frames 1 --lidar-beams 16 --trials 1 --starts 0 --max-evals 20 --no-profile --out "$tmp/study.h5"
rm "$tmp/study.h5.partial"
mkdir -p "$tmp/sim" "$tmp/elsewhere" && ln -s "$tmp/elsewhere" "$tmp/sim/radar"
expect_one_line_error "simulate: a planted subfolder" "exists and is not empty" "$liraco" simulate --frames 1 --lidar-beams 8 --out "$tmp/sim"
check "simulate: nothing written through the linked folder" test -z "$(ls -A "$tmp/elsewhere")"
ln -s "$tmp/victim" "$tmp/linked/report.html" && ln -s "$tmp/victim" "$tmp/linked/report.html.partial"
"$liraco" report "$tmp/linked" >/dev/null 2>&1
check "report: planted links not written through" test -f "$tmp/linked/report.html" -a ! -L "$tmp/linked/report.html"
rm -rf "$tmp/linked/figures" && ln -s "$tmp/elsewhere" "$tmp/linked/figures"
expect_one_line_error "report: a linked figures folder" "symbolic link" "$liraco" report "$tmp/linked"
check "no output wrote through any planted link" victim_intact

# report on broken result folders: one line, nothing created.
mkdir -p "$tmp/empty" "$tmp/braces" "$tmp/corrupt"
expect_one_line_error "report on an empty folder" "nothing to report" "$liraco" report "$tmp/empty"
check "report on an empty folder creates nothing" test -z "$(ls -A "$tmp/empty")"
echo '{}' >"$tmp/braces/calibration.json"
expect_one_line_error "report on {}" "not a liraco calibration result" "$liraco" report "$tmp/braces"
head -c 3000 /dev/urandom >"$tmp/corrupt/overlay.h5"
expect_one_line_error "report on a corrupt overlay" "overlay.h5" "$liraco" report "$tmp/corrupt"

echo "$failures failures"
[ "$failures" -eq 0 ]
