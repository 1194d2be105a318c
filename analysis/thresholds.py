#!/usr/bin/env python3
"""Cost curves for each V_th / W_th pair of a `liraco trials --experiment thresholds` file."""
import argparse

import h5py

from liraco_plot import XI_NAMES, plt, save, text


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("trials", help="a thresholds-experiment trials file")
    parser.add_argument("--out", default="thresholds.png")
    args = parser.parse_args()
    figure, axes = plt.subplots(2, 3, figsize=(15, 8))
    with h5py.File(args.trials, "r") as f:
        if "thresholds" not in f:
            raise SystemExit(f"{args.trials}: not a thresholds experiment")
        reference = f.attrs["reference_xi"]
        for pair, group in f["thresholds"].items():
            label = f"V {group.attrs['v_threshold']:g} / W {group.attrs['w_threshold']:g} ({int(group.attrs['successes'])} ok)"
            for k, name in enumerate(XI_NAMES):
                curve = group["curves"][name]
                phi = curve["phi"][...]
                axes.flat[k].plot(curve["axis0"][...], phi / max(phi.max(), 1e-12), label=label)
        for k, name in enumerate(XI_NAMES):
            axes.flat[k].axvline(reference[k], color="k", ls="--", lw=1)
            axes.flat[k].set_xlabel(name)
            axes.flat[k].set_ylabel("phi / max")
            axes.flat[k].grid(alpha=0.3)
        axes.flat[0].legend(fontsize=8)
        figure.suptitle(f"{text(f.attrs['dataset'])}: cost curves per intensity threshold pair")
    figure.tight_layout()
    save(figure, args.out)


if __name__ == "__main__":
    main()
