#!/usr/bin/env python3
"""Reads a landscape file with h5py and checks it against docs/hdf5-schema.md."""
import sys

import h5py
import numpy as np

path = sys.argv[1]
f = h5py.File(path, "r")
problems = []
for name in ["centre_xi", "parameter_names", "mount", "convention", "liraco_version", "dataset", "layout",
             "pairing", "restrainer", "objective", "index", "ground_removal", "v_threshold", "w_threshold",
             "weak_weight", "strong_weight", "vertical_beamwidth_deg", "horizontal_beamwidth_deg", "max_range_m",
             "seed", "frames", "lidar_points"]:
    if name not in f.attrs:
        problems.append(f"root attribute {name} missing")
if len(f.attrs["centre_xi"]) != 6:
    problems.append("centre_xi is not 6 values")
for attribute in ["seconds_last_run", "evaluations_last_run", "evaluations_per_second"]:
    if attribute not in f["timing"].attrs:
        problems.append(f"/timing:{attribute} missing")
sweeps = 0
for group in ["curves", "slices", "grids"]:
    for name, sweep in f[group].items():
        sweeps += 1
        parameters = name.split("__")
        if [p.decode() if isinstance(p, bytes) else p for p in sweep.attrs["parameters"]] != parameters:
            problems.append(f"{group}/{name}: parameters attribute does not match the name")
        shape = tuple(len(sweep[f"axis{k}"]) for k in range(len(parameters)))
        for dataset in ["phi", "normalised", "objective", "contained_points"]:
            d = sweep[dataset]
            if d.shape != shape:
                problems.append(f"{group}/{name}/{dataset}: shape {d.shape}, axes {shape}")
            if d.compression != "gzip" or d.chunks is None or d.chunks[-1] != shape[-1]:
                problems.append(f"{group}/{name}/{dataset}: not chunked by row and deflated")
            if not np.all(np.isfinite(d[...])):
                problems.append(f"{group}/{name}/{dataset}: non-finite values")
        if sweep["contained_points"].dtype != np.int64:
            problems.append(f"{group}/{name}: contained_points is not int64")
        for k, p in enumerate(parameters):
            axis = sweep[f"axis{k}"]
            unit = axis.attrs["unit"]
            unit = unit.decode() if isinstance(unit, bytes) else unit
            if unit != ("deg" if p.endswith("_deg") else "m"):
                problems.append(f"{group}/{name}/axis{k}: bad unit")
if sweeps == 0:
    problems.append("no sweeps")
for p in problems:
    print("FAIL:", p)
print(f"{path}: {sweeps} sweeps checked, {len(problems)} problems")
sys.exit(1 if problems else 0)
