#!/usr/bin/env python3
"""2-D heatmaps of the cost for the slices in a landscape file, local maxima marked."""
import argparse
import math

from liraco_plot import XI_NAMES, load_result, local_maxima_2d, plt, read_landscape, save, xi_list


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("landscape", help="a landscape file with slices (liraco landscape --slices ...)")
    parser.add_argument("--result", help="calibration.json, to mark the truth")
    parser.add_argument("--objective", default="phi", choices=["phi", "normalised"])
    parser.add_argument("--out", default="slices.png")
    args = parser.parse_args()
    data, _ = read_landscape(args.landscape)
    slices = data["slices"]
    if not slices:
        raise SystemExit(f"{args.landscape}: no slices (run liraco landscape with --slices)")
    truth = None
    if args.result:
        result = load_result(args.result)
        truth = xi_list(result["ground_truth"]) if "ground_truth" in result else None
    columns = min(3, len(slices))
    rows = math.ceil(len(slices) / columns)
    figure, axes = plt.subplots(rows, columns, figsize=(5 * columns, 4.3 * rows), squeeze=False)
    for axis, (name, s) in zip(axes.flat, sorted(slices.items())):
        p0, p1 = name.split("__")
        a0, a1 = s["axes"]
        values = s[args.objective]
        mesh = axis.imshow(values, origin="lower", aspect="auto", cmap="viridis",
                           extent=[a1[0], a1[-1], a0[0], a0[-1]])
        figure.colorbar(mesh, ax=axis)
        for r, c in local_maxima_2d(values):
            axis.plot(a1[c], a0[r], "w^", ms=5)
        if truth is not None:
            axis.plot(truth[XI_NAMES.index(p1)], truth[XI_NAMES.index(p0)], "r+", ms=12, mew=2)
        axis.set_xlabel(p1)
        axis.set_ylabel(p0)
        axis.set_title(f"{name} ({len(local_maxima_2d(values))} local maxima)")
    for axis in list(axes.flat)[len(slices):]:
        axis.axis("off")
    figure.tight_layout()
    save(figure, args.out)


if __name__ == "__main__":
    main()
