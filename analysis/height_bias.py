#!/usr/bin/env python3
"""Where each objective's 1-D curves peak around the truth: per dataset (with ground truth) and
objective setting, the offset of the curve's maximum from the truth in each chosen parameter
(the other five at the truth), and the RMS of those offsets over the datasets. An objective whose
curves peak off the truth is biased there whatever the search does; this is how the objectives'
roll / pitch / t_z biases were compared across sensor models (docs/accuracy.md).

  height_bias.py DATASET... [--objectives phi coverage '{"objective": "coverage", "vertical_beamwidth": 2.2}']
                 [--params roll,pitch,z] [--json OUT.json]

An objective setting is a name or a JSON object of liraco.Objective's options. Needs the Python
module on PYTHONPATH (build/python)."""
import argparse
import json
import math
import sys

import numpy as np

import liraco

def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("datasets", nargs="+", help="dataset folders with ground truth")
    parser.add_argument("--objectives", nargs="+", default=["phi", "normalised", "coverage"],
                        help="objective names or JSON objects of liraco.Objective options")
    parser.add_argument("--params", default="roll,pitch,z", help="comma-separated: roll,pitch,yaw,x,y,z,time")
    parser.add_argument("--range-deg", type=float, default=1.2, help="half-width of the angle curves [deg]")
    parser.add_argument("--step-deg", type=float, default=0.1)
    parser.add_argument("--range-m", type=float, default=0.3, help="half-width of the translation curves [m]")
    parser.add_argument("--step-m", type=float, default=0.02)
    parser.add_argument("--json", help="write every peak here")
    args = parser.parse_args(argv)
    args.params = [p.strip() for p in args.params.split(",")]
    for value, name in ((args.range_deg, "--range-deg"), (args.step_deg, "--step-deg"), (args.range_m, "--range-m"),
                        (args.step_m, "--step-m")):
        if not (math.isfinite(value) and value > 0):
            parser.error(f"{name} must be a positive number")
    args.settings = [setting_of(text, parser) for text in args.objectives]
    return args


def setting_of(text, parser):
    if text.lstrip().startswith("{"):
        try:
            setting = json.loads(text)
        except json.JSONDecodeError as error:
            parser.error(f"--objectives: '{text}' is not JSON ({error})")
        if not isinstance(setting, dict):
            parser.error(f"--objectives: '{text}' is not a JSON object")
        return setting
    return {"objective": text}


def peak_offset(offsets, values):
    """The maximum's offset, refined by the parabola through it and its neighbours; None when the
    maximum is at an end of the curve (the peak lies beyond it)."""
    values = np.asarray(values, dtype=float)
    i = int(np.argmax(values))
    if i == 0 or i == len(values) - 1:
        return None
    a, b, c = values[i - 1], values[i], values[i + 1]
    curvature = a - 2.0 * b + c
    shift = 0.5 * (a - c) / curvature if curvature < 0 else 0.0
    return float(offsets[i] + shift * (offsets[1] - offsets[0]))


def peaks_of(objective, truth, args):
    """The 1-D curves through the truth, as `liraco landscape --curves` samples them."""
    curves = liraco.landscape(objective, np.array(truth), curves=",".join(args.params), curve_range_deg=args.range_deg,
                              curve_step_deg=args.step_deg, curve_range_m=args.range_m, curve_step_m=args.step_m)
    out = {}
    for param, curve in zip(args.params, curves.values()):
        axis = curve["axes"][0]
        out[param] = peak_offset(axis - axis[len(axis) // 2], curve["objective"])
    return out


def main(argv):
    args = parse_args(argv)
    rows = []
    for path in args.datasets:
        dataset = liraco.load_dataset(path)
        truth = dataset.truth_xi
        if truth is None:
            print(f"{path}: no ground truth to measure a bias against", file=sys.stderr)
            return 2
        for setting in args.settings:
            try:
                objective = liraco.Objective(dataset, **setting)
            except (ValueError, TypeError) as error:
                print(f"--objectives {json.dumps(setting)}: {error}", file=sys.stderr)
                return 2
            try:
                peaks = peaks_of(objective, truth, args)
            except ValueError as error:
                print(f"--params: {error}", file=sys.stderr)
                return 2
            rows.append({"dataset": path, "setting": setting, "peaks": peaks})
            text = "  ".join(f"{p} {'beyond' if v is None else f'{v:+.3f}'}" for p, v in peaks.items())
            print(f"{path}  {json.dumps(setting)}  {text}", flush=True)
    print(f"\nRMS of the peaks' offsets from the truth over {len(args.datasets)} dataset(s) "
          f"(deg for angles, m for translations; 'beyond': a peak outside the curve in some dataset):")
    for setting in args.settings:
        mine = [r["peaks"] for r in rows if r["setting"] == setting]
        parts = []
        for p in args.params:
            values = [m[p] for m in mine]
            parts.append(f"{p} beyond" if any(v is None for v in values)
                         else f"{p} {math.sqrt(sum(v * v for v in values) / len(values)):.3f}")
        print(f"  {json.dumps(setting):60s} " + "  ".join(parts))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"params": args.params, "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
