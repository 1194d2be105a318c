#!/usr/bin/env python3
"""The branch-and-bound of `liraco calibrate --certify` on a 2-D slice: every unsplit box that the
slice through the optimum crosses, coloured by its fate (pruned, leaf, open) and shaded by its
upper bound; the optimum and the near-optimal regions marked; beside it the gap closing over
time (certify.h5, docs/hdf5-schema.md)."""
import argparse

import h5py
import numpy as np
from matplotlib.patches import Rectangle

from liraco_plot import XI_NAMES, plt, save, text

FATE_COLOURS = {"pruned": "tab:blue", "leaf": "tab:orange", "open": "tab:red"}


def read(path):
    with h5py.File(path, "r") as f:
        c = f["certificate"]
        boxes = c["boxes"]
        data = {
            "lower": boxes["lower_xi"][()].reshape(-1, 6),
            "upper": boxes["upper_xi"][()].reshape(-1, 6),
            "bound": boxes["upper_bound"][()],
            "fate": boxes["fate"][()].astype(int),
            "fate_names": [text(n) for n in boxes.attrs["fate_names"]],
            "optimum": np.asarray(c.attrs["optimum_xi"], dtype=float),
            "best": float(c.attrs["best"]),
            "upper_bound": float(c.attrs["upper_bound"]),
            "gap": float(c.attrs["gap"]),
            "free": [text(n) for n in c.attrs["free_parameters"]],
            "trace": c["trace"][()].reshape(-1, 4),
            "regions_lower": c["regions"]["lower_xi"][()].reshape(-1, 6),
            "regions_upper": c["regions"]["upper_xi"][()].reshape(-1, 6),
        }
    return data


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("certify", help="certify.h5 from liraco calibrate --certify")
    parser.add_argument("--params", default="", help="the slice's two parameters, e.g. yaw_deg,tx_m "
                        "(default: the first two free)")
    parser.add_argument("--out", default="certify.png")
    args = parser.parse_args()
    d = read(args.certify)
    names = [n for n in args.params.split(",") if n] or d["free"][:2]
    if len(names) != 2 or any(n not in XI_NAMES for n in names):
        raise SystemExit(f"--params: two of {', '.join(XI_NAMES)} (free here: {', '.join(d['free'])})")
    i, j = (XI_NAMES.index(n) for n in names)
    others = [k for k in range(6) if k not in (i, j)]
    optimum = d["optimum"]
    # Unsplit boxes the slice through the optimum crosses.
    crossing = np.ones(len(d["bound"]), dtype=bool)
    for k in others:
        crossing &= (d["lower"][:, k] <= optimum[k]) & (optimum[k] <= d["upper"][:, k])
    split = d["fate_names"].index("split")
    shown = np.flatnonzero(crossing & (d["fate"] != split))
    figure, (axis, gap_axis) = plt.subplots(1, 2, figsize=(13, 5.2))
    relative = np.clip((d["bound"][shown] - d["best"]) / max(abs(d["best"]), 1e-300), -1.0, 1.0)
    for box, shade in zip(shown, relative):
        fate = d["fate_names"][d["fate"][box]]
        lo, hi = d["lower"][box], d["upper"][box]
        axis.add_patch(Rectangle((lo[j], lo[i]), hi[j] - lo[j], hi[i] - lo[i], linewidth=0.3,
                                 edgecolor="k", facecolor=FATE_COLOURS.get(fate, "grey"),
                                 alpha=0.15 + 0.6 * (shade + 1.0) / 2.0))
    for lo, hi in zip(d["regions_lower"], d["regions_upper"]):
        axis.add_patch(Rectangle((lo[j], lo[i]), hi[j] - lo[j], hi[i] - lo[i], fill=False, edgecolor="lime", lw=1.5))
    axis.plot(optimum[j], optimum[i], "w*", ms=14, mec="k")
    root_lo, root_hi = d["lower"][0], d["upper"][0]
    axis.set_xlim(root_lo[j], root_hi[j])
    axis.set_ylim(root_lo[i], root_hi[i])
    axis.set_xlabel(names[1])
    axis.set_ylabel(names[0])
    handles = [Rectangle((0, 0), 1, 1, color=c, alpha=0.6) for c in FATE_COLOURS.values()]
    axis.legend(handles, list(FATE_COLOURS), loc="upper right", fontsize=8)
    axis.set_title(f"{len(shown)} boxes on the slice through the optimum (darker: higher bound)")
    trace = d["trace"]
    gap = (trace[:, 3] - trace[:, 2]) / np.maximum(np.abs(trace[:, 2]), 1e-300)
    gap_axis.semilogy(trace[:, 0], np.maximum(gap, 1e-6) * 100.0)
    gap_axis.set_xlabel("seconds")
    gap_axis.set_ylabel("gap [% of the best]")
    gap_axis.set_title(f"gap {100.0 * d['gap']:.3g}% after {int(trace[-1, 1])} boxes")
    gap_axis.grid(True, which="both", alpha=0.3)
    figure.tight_layout()
    save(figure, args.out)


if __name__ == "__main__":
    main()
