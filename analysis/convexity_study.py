#!/usr/bin/env python3
"""A convexity study through the Python module: the objective on a 2-D slice (two parameters
around a centre, the other four held), computed in Python with liraco.landscape, its local
maxima counted and the slice plotted with the centre and the best sample marked.

  PYTHONPATH=build/python python3 analysis/convexity_study.py DATASET --pair yaw:x --out slice.png
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build", "python"))
try:
    import liraco
except ImportError as missing:
    raise SystemExit(f"liraco: error: the Python module is not built or not on PYTHONPATH ({missing}); "
                     "build with pybind11-dev and python3-dev installed") from None

import numpy as np  # noqa: E402

from liraco_plot import XI_NAMES, local_maxima_2d, plt, save  # noqa: E402

NAMES = {"roll": 0, "pitch": 1, "yaw": 2, "x": 3, "y": 4, "z": 5}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dataset", help="a dataset folder (ORR or Boreas layout)")
    parser.add_argument("--pair", default="yaw:x", help="two parameters, e.g. yaw:x or roll:pitch")
    parser.add_argument("--centre", help="six comma-separated xi values (default: the dataset's ground truth)")
    parser.add_argument("--range-deg", type=float, default=3.0)
    parser.add_argument("--range-m", type=float, default=0.6)
    parser.add_argument("--steps", type=int, default=25)
    parser.add_argument("--objective", default="phi", help="phi, normalised or coverage")
    parser.add_argument("--frames", type=int, default=0, help="use at most this many frames (0: all)")
    parser.add_argument("--out", default="convexity-slice.png")
    args = parser.parse_args()
    a, b = args.pair.split(":")
    dataset = liraco.load_dataset(args.dataset, frames=args.frames)
    centre = np.array([float(v) for v in args.centre.split(",")]) if args.centre else np.array(dataset.truth_xi)
    objective = liraco.Objective(dataset, objective=args.objective)
    sweeps = liraco.landscape(objective, centre, curves="none", slices=f"{a}:{b}", slice_range_deg=args.range_deg,
                              slice_range_m=args.range_m, slice_steps=args.steps)
    (name, sweep), = sweeps.items()
    values = sweep["objective"]
    maxima = local_maxima_2d(values)
    row, column = np.unravel_index(np.argmax(values), values.shape)
    axis0, axis1 = sweep["axes"]
    print(f"{name}: {len(maxima)} local maxima; best at {XI_NAMES[NAMES[a]]}={axis0[row]:.4f}, "
          f"{XI_NAMES[NAMES[b]]}={axis1[column]:.4f} (centre {centre[NAMES[a]]:.4f}, {centre[NAMES[b]]:.4f})")
    figure, axes = plt.subplots(figsize=(7, 5.5))
    image = axes.imshow(values, origin="lower", aspect="auto", cmap="viridis",
                        extent=[axis1[0], axis1[-1], axis0[0], axis0[-1]])
    axes.plot(centre[NAMES[b]], centre[NAMES[a]], "w+", markersize=14, label="centre")
    axes.plot(axis1[column], axis0[row], "rx", markersize=10, label="best sample")
    axes.set_xlabel(XI_NAMES[NAMES[b]])
    axes.set_ylabel(XI_NAMES[NAMES[a]])
    axes.set_title(f"{args.objective} on the {a}:{b} slice, {objective.frames} frames ({len(maxima)} local maxima)")
    axes.legend(loc="upper right")
    figure.colorbar(image, ax=axes, label=args.objective)
    save(figure, args.out)


if __name__ == "__main__":
    main()
