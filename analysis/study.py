#!/usr/bin/env python3
"""Per run of a `liraco study` file (a world x radar variant): each parameter's errors against
the sigma calibrate reported, with the +-2 sigma band and the bars; and the family's table
(error mean (std), RMS error, median sigma, truth within 2 sigma, flagged, within the bars) as
Markdown for docs/accuracy.md."""
import argparse

import h5py
import numpy as np

from liraco_plot import XI_NAMES, plt, save, write_atomically


def runs(f):
    for name in sorted(f["runs"]):
        group = f["runs"][name]
        error = group["end_xi"][...] - group["truth_xi"][...]
        sigma = group["reported_sigma"][...]
        yield name, group.attrs, error, sigma


def table(f):
    rows = ["| run | radar | " + " | ".join(XI_NAMES) + " |", "|---|---|" + "---|" * len(XI_NAMES)]
    total_within = np.zeros(6)
    total = 0
    for name, attrs, error, sigma in runs(f):
        within = (np.abs(error) <= 2 * sigma).sum(axis=0)
        flagged = attrs["flagged"]
        cells = [f"{error[:, k].mean():+.3f} ({error[:, k].std():.3f}) / {np.median(sigma[:, k]):.3f}, "
                 f"{within[k]}/{len(error)} in 2s, {int(flagged[k])} flagged" for k in range(6)]
        radar = attrs["radar"].decode() if isinstance(attrs["radar"], bytes) else str(attrs["radar"])
        rows.append(f"| {name} | {radar} | " + " | ".join(cells) + " |")
        total_within += within
        total += len(error)
    rows.append("| all | | " + " | ".join(f"{int(w)}/{total} within 2 sigma" for w in total_within) + " |")
    return "\n".join(rows) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("study", help="a liraco study file")
    parser.add_argument("--out", default="study.png")
    parser.add_argument("--table", help="also write the Markdown table to this file")
    args = parser.parse_args()
    with h5py.File(args.study, "r") as f:
        if "runs" not in f or not len(f["runs"]):
            raise SystemExit(f"{args.study}: no /runs (not a liraco study file)")
        bars = f.attrs["success_tolerance"]
        data = list(runs(f))
        text = table(f)
    figure, axes = plt.subplots(2, 3, figsize=(15, 8))
    for k, name in enumerate(XI_NAMES):
        axis = axes.flat[k]
        for r, (run, _, error, sigma) in enumerate(data):
            x = np.full(len(error), r, dtype=float)
            axis.errorbar(x, error[:, k], yerr=2 * np.where(np.isfinite(sigma[:, k]), sigma[:, k], np.nan), fmt="o",
                          ms=4, capsize=3)
        axis.axhspan(-bars[k], bars[k], color="green", alpha=0.1, label="bar")
        axis.axhline(0.0, color="k", lw=0.8)
        axis.set_xticks(range(len(data)))
        axis.set_xticklabels([d[0] for d in data], rotation=60, fontsize=7)
        axis.set_ylabel(f"error {name} (+-2 sigma)")
        axis.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    figure.tight_layout()
    save(figure, args.out)
    if args.table:
        write_atomically(args.table, lambda handle: handle.write(text), binary=False)
    print(text, end="")


if __name__ == "__main__":
    main()
