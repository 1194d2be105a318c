#!/usr/bin/env python3
"""The six 1-D cost curves around the initial guess and around the result (the paper's
convergence figure), with the truth marked. Reads landscape files (docs/hdf5-schema.md)."""
import argparse

import numpy as np

from liraco_plot import XI_NAMES, load_result, plt, read_landscape, save, xi_list


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("landscapes", nargs="+", help="landscape files, e.g. around the guess and around the result")
    parser.add_argument("--labels", nargs="*", help="one label per file")
    parser.add_argument("--result", help="calibration.json, to mark the truth and the estimate")
    parser.add_argument("--objective", default="phi", choices=["phi", "normalised", "objective"],
                        help="objective: whatever each file was sampled with (calibrate's curves: what it maximised)")
    parser.add_argument("--out", default="curves.png")
    args = parser.parse_args()
    truth = estimate = None
    if args.result:
        result = load_result(args.result)
        estimate = xi_list(result["estimate"])
        truth = xi_list(result["ground_truth"]) if "ground_truth" in result else None
    ylabel = args.objective
    if ylabel == "objective":  # named by the first file's root attribute
        name = read_landscape(args.landscapes[0])[1].get("objective", "objective")
        ylabel = name.decode() if isinstance(name, bytes) else str(name)
    figure, axes = plt.subplots(2, 3, figsize=(15, 8))
    for k, name in enumerate(XI_NAMES):
        axis = axes.flat[k]
        for f, path in enumerate(args.landscapes):
            curves, _ = read_landscape(path)
            if name not in curves["curves"]:
                continue
            c = curves["curves"][name]
            values = c[args.objective]
            label = args.labels[f] if args.labels and f < len(args.labels) else path
            axis.plot(c["axes"][0], values / max(values.max(), 1e-12), label=label)
        if truth is not None:
            axis.axvline(truth[k], color="k", ls="--", lw=1, label="truth")
        if estimate is not None:
            axis.axvline(estimate[k], color="r", ls=":", lw=1, label="estimate")
        axis.set_xlabel(name)
        axis.set_ylabel(f"{ylabel} / max")
        axis.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    figure.tight_layout()
    save(figure, args.out)


if __name__ == "__main__":
    main()
