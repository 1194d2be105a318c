#!/usr/bin/env python3
"""Simulated versus real: two ORR-layout datasets side by side -- radar intensity histograms,
the share of cells above V_th and W_th, LiDAR points per scan and their elevation
distribution, and one bird's-eye picture of a sweep from each. Reads the datasets' own files."""
import argparse
import glob
import math
import os

import numpy as np
from matplotlib import image as mpimg

from liraco_plot import plt, radar_bev, save


def sweeps(root):
    for path in sorted(glob.glob(os.path.join(root, "radar", "*.png"))):
        img = np.rint(mpimg.imread(path) * 255.0).astype(np.uint8)
        counts = img[:, 8:10].copy().view("<u2").ravel().astype(float)
        yield img[:, 11:], counts * 2 * math.pi / 5600


def scans(root):
    for path in sorted(glob.glob(os.path.join(root, "velodyne_left", "*.bin"))):
        yield np.fromfile(path, dtype="<f4").reshape(4, -1)


def summarise(root, max_bin, v_th, w_th):
    powers = [p[:, :max_bin] for p, _ in sweeps(root)]
    cloud = [s for s in scans(root)]
    power = np.concatenate([p.ravel() for p in powers])
    elevations = np.concatenate([np.degrees(np.arctan2(-s[2], np.hypot(s[0], s[1]))) for s in cloud])
    return {"power": power, "above_v": float(np.mean(power > v_th)), "above_w": float(np.mean(power > w_th)),
            "points": [s.shape[1] for s in cloud], "elevations": elevations, "first": next(sweeps(root))}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("real", help="a real ORR dataset folder")
    parser.add_argument("simulated", help="a simulated ORR-layout folder (liraco simulate --rig orr)")
    parser.add_argument("--out", default="realism.png")
    parser.add_argument("--max-range", type=float, default=100.0)
    args = parser.parse_args()
    max_bin = int(args.max_range / 0.0432)
    data = {name: summarise(root, max_bin, 50, 80) for name, root in (("real", args.real), ("simulated", args.simulated))}
    figure, axes = plt.subplots(2, 3, figsize=(16, 9.5))
    for name, d in data.items():
        axes[0, 0].hist(d["power"], bins=64, range=(0, 256), histtype="step", density=True, log=True, label=name)
        axes[0, 1].hist(d["elevations"], bins=90, range=(-35, 15), histtype="step", density=True, label=name)
    axes[0, 0].axvline(50, color="k", ls=":", lw=1)
    axes[0, 0].axvline(80, color="k", ls="--", lw=1)
    axes[0, 0].set_xlabel("radar power (0-255), V_th and W_th dotted/dashed")
    axes[0, 0].legend()
    axes[0, 1].set_xlabel("LiDAR elevation [deg] (up positive)")
    axes[0, 1].legend()
    rows = [["", "real", "simulated"],
            ["cells > V_th (50)", f"{100 * data['real']['above_v']:.2f}%", f"{100 * data['simulated']['above_v']:.2f}%"],
            ["cells > W_th (80)", f"{100 * data['real']['above_w']:.2f}%", f"{100 * data['simulated']['above_w']:.2f}%"],
            ["points per scan", f"{np.mean(data['real']['points']):.0f}", f"{np.mean(data['simulated']['points']):.0f}"],
            ["median power", f"{np.median(data['real']['power']):.0f}", f"{np.median(data['simulated']['power']):.0f}"]]
    axes[0, 2].axis("off")
    table = axes[0, 2].table(cellText=rows, loc="center")
    table.scale(1, 2)
    for axis, (name, d) in zip(axes[1, :2], data.items()):
        power, azimuths = d["first"]
        image = radar_bev(power, azimuths, 0.0432, 0.0, 0.5, 60.0, 600)
        axis.imshow(image, cmap="gray", vmin=0, vmax=160, extent=[-60, 60, -60, 60])
        axis.set_title(f"{name}: first sweep")
    axes[1, 2].axis("off")
    figure.tight_layout()
    save(figure, args.out)
    for row in rows[1:]:
        print(f"{row[0]:20s} real {row[1]:>8s}   simulated {row[2]:>8s}")


if __name__ == "__main__":
    main()
