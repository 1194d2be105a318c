#!/usr/bin/env python3
"""An N-D grid of `liraco landscape --grid` seen two parameters at a time: for every pair its
max-projection (the best objective over all the other parameters), as a triangle of maps, with
the grid's best sample (white star), its other local maxima (circles, area ~ basin) and an
optional truth (red cross); beside it the histogram of every sample (docs/hdf5-schema.md)."""
import argparse

import h5py
import numpy as np

from liraco_plot import XI_NAMES, plt, save, text


def read(path, name):
    with h5py.File(path, "r") as f:
        grids = f["grids"]
        if not len(grids):
            raise SystemExit(f"{path}: no grids (liraco landscape --grid ...)")
        name = name or next(iter(grids))
        if name not in grids:
            raise SystemExit(f"{path}: no grid {name} (there: {', '.join(grids)})")
        g = grids[name]
        parameters = [text(p) for p in g.attrs["parameters"]]
        if "max_projection" not in g:
            raise SystemExit(f"{path}: grid {name} has no reductions (a 1-D grid, or a file before them)")
        axes = [g[f"axis{k}"][()] for k in range(len(parameters))]
        projections = {}
        for a in range(len(parameters)):
            for b in range(a + 1, len(parameters)):
                projections[a, b] = g["max_projection"][f"{parameters[a]}__{parameters[b]}"]["objective"][()]
        maxima = g["local_maxima"]
        return {
            "name": name, "parameters": parameters, "axes": axes, "projections": projections,
            "maxima": maxima["position"][()], "basins": maxima["basin_samples"][()],
            "maxima_count": int(maxima.attrs["count"]),
            "edges": g["histogram"]["edges"][()], "counts": g["histogram"]["counts"][()],
        }


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("landscape", help="landscape.h5 with a grid of two or more parameters")
    parser.add_argument("--grid", default="", help="which grid (default: the first)")
    parser.add_argument("--truth", default="", help="roll,pitch,yaw,x,y,z to mark (deg, m)")
    parser.add_argument("--out", default="grid.png")
    args = parser.parse_args()
    d = read(args.landscape, args.grid)
    truth = [float(v) for v in args.truth.split(",")] if args.truth else None
    if truth is not None and len(truth) != 6:
        raise SystemExit("--truth: six values roll,pitch,yaw,x,y,z")
    n = len(d["parameters"])
    size = max(n - 1, 1)
    figure, grid_axes = plt.subplots(size, size + 1, figsize=(2.6 * (size + 1), 2.4 * size), squeeze=False)
    for row in range(size):
        for column in range(size + 1):
            grid_axes[row][column].axis("off")
    best = d["maxima"][0]
    weights = np.sqrt(d["basins"] / max(d["basins"].max(), 1))
    for (a, b), values in d["projections"].items():
        axis = grid_axes[b - 1][a]
        axis.axis("on")
        xa, xb = d["axes"][a], d["axes"][b]
        axis.imshow(values.T, origin="lower", aspect="auto", cmap="viridis",
                    extent=[xa[0], xa[-1], xb[0], xb[-1]])
        axis.scatter(d["maxima"][1:, a], d["maxima"][1:, b], s=60 * weights[1:], facecolors="none", edgecolors="w", lw=0.8)
        axis.plot(best[a], best[b], "w*", ms=10, mec="k")
        if truth is not None:
            pa, pb = d["parameters"][a], d["parameters"][b]
            if pa in XI_NAMES and pb in XI_NAMES:
                axis.plot(truth[XI_NAMES.index(pa)], truth[XI_NAMES.index(pb)], "r+", ms=10, mew=1.5)
        if b == n - 1:
            axis.set_xlabel(d["parameters"][a])
        if a == 0:
            axis.set_ylabel(d["parameters"][b])
        axis.tick_params(labelsize=7)
    histogram = grid_axes[0][size]
    histogram.axis("on")
    centres = 0.5 * (d["edges"][:-1] + d["edges"][1:])
    histogram.bar(centres, d["counts"], width=np.diff(d["edges"]), color="tab:grey")
    histogram.set_yscale("log")
    histogram.set_xlabel("objective")
    histogram.set_title(f"{d['counts'].sum()} samples, {d['maxima_count']} local maxima", fontsize=9)
    figure.suptitle(f"{d['name']}: max-projections (best over the other parameters)")
    figure.tight_layout()
    save(figure, args.out)


if __name__ == "__main__":
    main()
