#!/usr/bin/env python3
"""The comparison's trial scatter: per parameter, every method's estimates from the same seeded
guesses against the guess, the reference as a line; a method's panel is left empty where it does
not estimate the parameter. Reads `liraco compare` output (compare.h5)."""
import argparse

import h5py

from liraco_plot import XI_NAMES, plt, save


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("compare", help="compare.h5 from liraco compare")
    parser.add_argument("--out", default="compare.png")
    args = parser.parse_args()
    with h5py.File(args.compare, "r") as f:
        if "methods" not in f or "starts" not in f:
            raise SystemExit(f"{args.compare}: not a liraco compare file (no /starts or /methods)")
        starts, reference = f["starts"][...], f.attrs["reference_xi"]
        methods = {name: (group["ends"][...], group.attrs["estimated"]) for name, group in f["methods"].items()}
    figure, axes = plt.subplots(2, 3, figsize=(15, 8))
    markers = "os^Dvx"
    for k, name in enumerate(XI_NAMES):
        axis = axes.flat[k]
        for m, (method, (ends, estimated)) in enumerate(methods.items()):
            if estimated[k]:
                axis.scatter(starts[:, k], ends[:, k], s=14, marker=markers[m % len(markers)], label=method)
        lo, hi = starts[:, k].min(), starts[:, k].max()
        axis.plot([lo, hi], [reference[k], reference[k]], "k--", lw=1, label="reference")
        axis.set_xlabel(f"initial {name}")
        axis.set_ylabel(f"estimated {name}")
        axis.grid(alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    figure.suptitle(f"{len(starts)} seeded guesses, every method from each", fontsize=10)
    save(figure, args.out)


if __name__ == "__main__":
    main()
