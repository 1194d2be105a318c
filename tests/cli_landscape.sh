#!/usr/bin/env bash
# landscape -> h5py schema check -> convexity; and a sweep killed with SIGKILL midway, rerun,
# ends identical to an uninterrupted one (but for /timing).
set -eu
liraco="$1"
python="$2"
here="$(cd "$(dirname "$0")" && pwd)"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$liraco" demo --out "$tmp/demo" --frames 3 --lidar-beams 16 --starts 0 >/dev/null
data="$tmp/demo/data"
args=(landscape "$data" --centre truth --curves all --curve-range-deg 1 --curve-range-m 0.3 --curve-step-m 0.02
      --slices yaw:x,roll:pitch --slice-steps 15 --grid yaw,x,y --grid-steps 15)
"$liraco" "${args[@]}" --out "$tmp/whole.h5" >/dev/null 2>"$tmp/whole.err"
# Not on a terminal, progress comes as lines: the first step's, and the last with no time left.
grep -Eq '^landscape rows 1/[0-9]+ \([0-9]+%\) [0-9.hms]+ elapsed' "$tmp/whole.err" ||
  { echo "FAIL: no first progress line"; cat "$tmp/whole.err"; exit 1; }
grep -Eq '^landscape rows ([0-9]+)/\1 \(100%\) [0-9.hms]+ elapsed$' "$tmp/whole.err" ||
  { echo "FAIL: no last progress line"; cat "$tmp/whole.err"; exit 1; }
"$python" "$here/check_landscape_schema.py" "$tmp/whole.h5"
"$liraco" convexity "$tmp/whole.h5" --json >"$tmp/convexity.json"
"$python" - "$tmp/convexity.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
assert set(c["curves"]) == {"roll_deg", "pitch_deg", "yaw_deg", "tx_m", "ty_m", "tz_m"}, c["curves"].keys()
assert c["curves"]["ty_m"]["local_maxima"] >= 1 and "hessian_at_centre" in c
assert set(c["slices"]) == {"yaw_deg__tx_m", "roll_deg__pitch_deg"}
PY
# --no-grid-samples: the same file but the grid's four sample arrays.
"$liraco" "${args[@]}" --no-grid-samples --out "$tmp/reduced.h5" >/dev/null 2>&1
"$python" "$here/check_landscape_schema.py" "$tmp/reduced.h5"
"$python" - "$tmp/whole.h5" "$tmp/reduced.h5" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
names = lambda f: sorted(n for n in (lambda out: (f.visit(out.append), out)[1])([]) if isinstance(f[n], h5py.Dataset))
samples = {f"grids/yaw_deg__tx_m__ty_m/{d}" for d in ["phi", "normalised", "objective", "contained_points"]}
assert set(names(a)) - set(names(b)) == samples and set(names(b)) <= set(names(a)), set(names(a)) ^ set(names(b))
for n in names(b):
    if not n.startswith("timing"):
        assert np.array_equal(a[n][...], b[n][...]), n
print("--no-grid-samples: the reductions and every other dataset equal the full file's")
PY
# Kill midway: wait until some rows are checkpointed, then SIGKILL. The six curves' records are
# ~5.2 KB and a slice row's 0.5 KB, so 8 KB in the checkpoint is past the curves and into the
# first slice. The wait allows a loaded machine 30 s to reach it; the 15^3 grid after it keeps
# the run alive well past the kill.
"$liraco" "${args[@]}" --out "$tmp/killed.h5" >/dev/null &
pid=$!
for _ in $(seq 1 1500); do
  if [ -f "$tmp/killed.h5.partial" ] && [ "$(stat -c %s "$tmp/killed.h5.partial")" -gt 8000 ]; then break; fi
  sleep 0.02
done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
[ ! -e "$tmp/killed.h5" ] || { echo "FAIL: the killed run left its final file"; exit 1; }
"$liraco" "${args[@]}" --out "$tmp/killed.h5" | tee "$tmp/rerun.log"
grep -q "([1-9][0-9]* resumed)" "$tmp/rerun.log"
"$python" - "$tmp/whole.h5" "$tmp/killed.h5" <<'PY'
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
def walk(g, prefix=""):
    for k, v in g.items():
        if isinstance(v, h5py.Group):
            yield from walk(v, prefix + k + "/")
        else:
            yield prefix + k
names = sorted(walk(a))
assert names == sorted(walk(b)), "different datasets"
for n in names:
    assert np.array_equal(a[n][...], b[n][...]), n
assert dict((k, str(v)) for k, v in a.attrs.items()) == dict((k, str(v)) for k, v in b.attrs.items())
print("resumed file matches the uninterrupted one:", len(names), "datasets")
PY
echo "ok: landscape, schema, convexity, kill and resume"
