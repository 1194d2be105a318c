#!/usr/bin/env python3
"""Per run of a `liraco study` file (a world x radar variant): each parameter's errors against
the sigma calibrate reported, with the +-2 sigma band and the bars; and the family's tables as
Markdown for docs/accuracy.md: per run error mean (std) / median sigma, truth within 2 sigma and
flags, with the run's verdict against the bars; over all runs the RMS error, median sigma, their
ratio, truth within 2 sigma, flagged and within the bars.

A run's verdict: "bars" when at least 90% of its trials are within the bars in every parameter;
"flags" when, instead, in every trial each of roll, pitch and t_z is flagged with its error within
2 sigma or is within its bar, and yaw, t_x and t_y are unflagged and within theirs (the data
cannot tell the height, and calibrate says so); "no" otherwise. A trial's parameter is flagged
when its sigma exceeds the POORLY CONSTRAINED threshold (0.3 deg / 0.05 m)."""
import argparse

import h5py
import numpy as np

from liraco_plot import XI_NAMES, plt, save, write_atomically


# calibrate's POORLY CONSTRAINED threshold (deg for angles, m for translations); each run's flag
# counts in the file are checked against it, so a file made with another threshold is refused.
FLAG_THRESHOLD = np.array([0.3, 0.3, 0.3, 0.05, 0.05, 0.05])
HEIGHT = [0, 1, 5]
PLANAR = [2, 3, 4]


def runs(f, path):
    """Per run: name, radar, errors, sigmas and per-trial flags (trials x 6 each)."""
    out = []
    for name in sorted(f["runs"]):
        group = f["runs"][name]
        error = group["end_xi"][...] - group["truth_xi"][...]
        sigma = group["reported_sigma"][...]
        flagged = sigma > FLAG_THRESHOLD
        if not np.array_equal(flagged.sum(axis=0), group.attrs["flagged"]):
            raise SystemExit(f"{path}: run {name}'s flags are not sigma > 0.3 deg / 0.05 m (another threshold?)")
        radar = group.attrs["radar"]
        out.append((name, radar.decode() if isinstance(radar, bytes) else str(radar), error, sigma, flagged))
    return out


def verdict(error, sigma, flagged, bars):
    within_bars = np.abs(error) <= bars
    if within_bars.all(axis=1).mean() >= 0.9:
        return "bars"
    covered = np.abs(error) <= 2 * sigma
    height_ok = (flagged[:, HEIGHT] & covered[:, HEIGHT]) | within_bars[:, HEIGHT]
    planar_ok = ~flagged[:, PLANAR] & within_bars[:, PLANAR]
    return "flags" if height_ok.all() and planar_ok.all() else "no"


def totals(data, bars):
    error = np.concatenate([d[2] for d in data])
    sigma = np.concatenate([d[3] for d in data])
    flagged = np.concatenate([d[4] for d in data])
    rms = np.sqrt((error ** 2).mean(axis=0))
    median = np.median(sigma, axis=0)
    n = len(error)
    lines = [f"| over the {n} calibrations | " + " | ".join(XI_NAMES) + " |", "|---|" + "---|" * len(XI_NAMES)]
    lines.append("| RMS error | " + " | ".join(f"{v:.4f}" for v in rms) + " |")
    lines.append("| median sigma | " + " | ".join(f"{v:.4f}" for v in median) + " |")
    lines.append("| median sigma / RMS error | " + " | ".join(f"{m / r:.1f}" if r > 0 else "-" for m, r in zip(median, rms)) + " |")
    lines.append("| truth within 2 sigma | " + " | ".join(f"{int(v)} of {n}" for v in (np.abs(error) <= 2 * sigma).sum(axis=0)) + " |")
    lines.append("| flagged | " + " | ".join(str(int(v)) for v in flagged.sum(axis=0)) + " |")
    lines.append("| within the bars | " + " | ".join(str(int(v)) for v in (np.abs(error) <= bars).sum(axis=0)) + " |")
    verdicts = [verdict(d[2], d[3], d[4], bars) for d in data]
    lines.append("")
    lines.append(f"Runs meeting the bars: {verdicts.count('bars')} of {len(verdicts)}; flagging honestly instead: "
                 f"{verdicts.count('flags')}; neither: {verdicts.count('no')}.")
    return "\n".join(lines) + "\n"


def table(data, bars):
    rows = ["| run | radar | " + " | ".join(XI_NAMES) + " | verdict |", "|---|---|" + "---|" * (len(XI_NAMES) + 1)]
    total_within = np.zeros(6)
    total = 0
    for name, radar, error, sigma, flagged in data:
        within = (np.abs(error) <= 2 * sigma).sum(axis=0)
        cells = [f"{error[:, k].mean():+.3f} ({error[:, k].std():.3f}) / {np.median(sigma[:, k]):.3f}, "
                 f"{within[k]}/{len(error)} in 2s, {int(flagged[:, k].sum())} flagged" for k in range(6)]
        rows.append(f"| {name} | {radar} | " + " | ".join(cells) + f" | {verdict(error, sigma, flagged, bars)} |")
        total_within += within
        total += len(error)
    rows.append("| all | | " + " | ".join(f"{int(w)}/{total} within 2 sigma" for w in total_within) + " | |")
    return "\n".join(rows) + "\n\n" + totals(data, bars)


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
        data = runs(f, args.study)
    text = table(data, bars)
    figure, axes = plt.subplots(2, 3, figsize=(15, 8))
    for k, name in enumerate(XI_NAMES):
        axis = axes.flat[k]
        for r, (run, _, error, sigma, _) in enumerate(data):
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
