#!/usr/bin/env python3
"""Initial versus estimated value per parameter over all trials, the truth as a line (the
paper's scatter figure), and the summary table. Reads `liraco trials` files."""
import argparse

import h5py
import numpy as np

from liraco_plot import XI_NAMES, plt, save


def summary(f):
    start, end, truth = f["start_xi"][...], f["end_xi"][...], f["truth_xi"][...]
    error = end - truth
    lines = [f"{name:10s} {error[:, k].mean():+.4f} ({error[:, k].std():.4f})" for k, name in enumerate(XI_NAMES)]
    lines.append(f"success: {int(f['success'][...].sum())} of {len(end)}")
    return start, end, truth, lines


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("trials", help="a trials file (guesses or noise experiment)")
    parser.add_argument("--out", default="trials.png")
    parser.add_argument("--table", help="also write the summary table to this text file")
    args = parser.parse_args()
    with h5py.File(args.trials, "r") as f:
        if "end_xi" not in f:
            raise SystemExit(f"{args.trials}: no trials at the root (a thresholds file? use thresholds.py)")
        start, end, truth, lines = summary(f)
    figure, axes = plt.subplots(2, 3, figsize=(15, 8))
    for k, name in enumerate(XI_NAMES):
        axis = axes.flat[k]
        axis.scatter(start[:, k], end[:, k], s=12, label="trials")
        lo, hi = min(start[:, k].min(), truth[:, k].min()), max(start[:, k].max(), truth[:, k].max())
        axis.plot([lo, hi], [truth[0, k], truth[0, k]], "k--", lw=1, label="truth")
        axis.set_xlabel(f"initial {name}")
        axis.set_ylabel(f"estimated {name}")
        axis.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    figure.suptitle("error mean (std): " + "; ".join(lines[:-1]) + "; " + lines[-1], fontsize=8)
    figure.tight_layout()
    save(figure, args.out)
    if args.table:
        with open(args.table, "w") as handle:
            handle.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
