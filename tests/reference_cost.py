#!/usr/bin/env python3
"""An independent reference of DESIGN.md's cost, in numpy, against `liraco cost` on the ORR
sample: nearest pairing, no motion compensation, ground removal off, default thresholds,
100 m crop, SDK range reading (bin j covers [j, j+1) * 0.0432 m) and centred azimuths.
Exit 77 (skipped) when the data is absent."""
import glob
import json
import math
import os
import subprocess
import sys

import numpy as np
from matplotlib import image as mpimg

liraco, root = sys.argv[1], sys.argv[2]
if not os.path.isdir(root):
    print(f"{root} is absent: reference test skipped")
    sys.exit(77)

RES, V_TH, W_TH, MAX_RANGE = 0.0432, 50, 80, 100.0
TAN = math.tan(math.radians(0.9))
HALF_AZ = math.radians(0.45)


def read_sweep(path):
    img = np.rint(mpimg.imread(path) * 255.0).astype(np.uint8)
    times = img[:, 0:8].copy().view("<i8").ravel()
    counts = img[:, 8:10].copy().view("<u2").ravel().astype(np.float64)
    valid = img[:, 10] == 255
    power = img[:, 11:].astype(np.int32)
    weight = np.where(power > W_TH, 1.5, np.where(power > V_TH, 1.0, 0.0))
    weight[~valid] = 0.0
    centres = (np.arange(power.shape[1]) + 0.5) * RES
    weight[:, centres > MAX_RANGE] = 0.0
    return times, counts * 2 * math.pi / 5600, weight, int(np.sum(centres <= MAX_RANGE))


def read_scan(path):
    data = np.fromfile(path, dtype="<f4").reshape(4, -1)
    return data[0].astype(np.float64), data[1].astype(np.float64), data[2].astype(np.float64)


def transform(xi):
    r, p, y = (math.radians(a) for a in xi[:3])
    rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    mount = np.diag([-1.0, -1.0, 1.0])  # Rz(180 deg)
    return mount @ rz @ ry @ rx, np.array(xi[3:])


def restrainer(name, z, half):
    if name == "box":
        return np.ones_like(z)
    if name == "parabolic":
        return 1.0 - (z / half) ** 2
    if name == "authors":
        return half * half / (half * half + z * z)
    h = 2 * half
    du = np.maximum(half - z, 0.05 * h)
    dl = np.maximum(z + half, 0.05 * h)
    return h * h / (2 * du * du * dl * dl)


def reference_phi(xi, name):
    R, t = transform(xi)
    scans = sorted(glob.glob(os.path.join(root, "velodyne_left", "*.bin")))
    scan_times = np.array([int(os.path.basename(s)[:-4]) for s in scans])
    phi, contained = 0.0, 0
    for png in sorted(glob.glob(os.path.join(root, "radar", "*.png"))):
        times, azimuths, weight, kept_bins = read_sweep(png)
        middle = 0.5 * (times[0] + times[-1])
        x, y, z = read_scan(scans[int(np.argmin(np.abs(scan_times - middle)))])
        p = R @ np.vstack([x, y, z]) + t[:, None]
        r = np.hypot(p[0], p[1])
        in_band = np.abs(p[2]) <= r * TAN
        bins = np.floor(r / RES).astype(np.int64)
        in_band &= (bins >= 0) & (bins < kept_bins)
        lower0 = azimuths[0] - HALF_AZ
        rows = np.floor(np.mod(np.arctan2(p[1], p[0]) - lower0, 2 * math.pi) / (2 * math.pi / 400)).astype(np.int64) % 400
        w = np.zeros_like(r)
        w[in_band] = weight[rows[in_band], bins[in_band]]
        hit = w > 0
        phi += float(np.sum(restrainer(name, p[2][hit], r[hit] * TAN) * w[hit]))
        contained += int(np.sum(hit))
    return phi, contained


# The SDK's readings (no range offset, centred azimuths) and the paper's setting (no motion
# compensation), which the reference implements; liraco's ORR defaults differ (docs/accuracy.md).
SDK = ["--azimuth-reading", "centre", "--radar-range-offset", "0", "--motion-compensation", "off"]
truth = json.loads(subprocess.check_output([liraco, "cost", root, "--json", "--no-ground-removal"] + SDK))["xi"]
failures = 0
for xi in (truth, [t + d for t, d in zip(truth, [1.0, -1.0, 2.0, 0.3, -0.2, 0.1])]):
    for name in ("parabolic", "paper", "box", "authors"):
        out = json.loads(subprocess.check_output(
            [liraco, "cost", root, "--json", "--no-ground-removal", "--restrainer", name,
             "--xi", ",".join(repr(v) for v in xi)] + SDK))
        ref_phi, ref_count = reference_phi(xi, name)
        rel = abs(out["phi"] - ref_phi) / ref_phi
        ok = rel <= 1e-6 and out["contained_points"] == ref_count
        failures += 0 if ok else 1
        print(f"{'ok' if ok else 'FAIL'}: {name:9s} xi={['%.3f' % v for v in xi]} liraco {out['phi']:.6f} "
              f"({out['contained_points']}) reference {ref_phi:.6f} ({ref_count}) rel {rel:.1e}")
print(f"{6 - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
