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


def grid_reduction_problems(name, sweep, shape):
    """The reductions agree with the samples: every pair's max-projection and argmax, the local
    maxima (none has a higher axis neighbour) and their basins (they add up to the grid), the
    histogram's counts."""
    found = []
    values = sweep["objective"][...]
    parameters = name.split("__")
    for a in range(len(shape)):
        for b in range(a + 1, len(shape)):
            pair = f"{parameters[a]}__{parameters[b]}"
            if pair not in sweep["max_projection"]:
                found.append(f"grids/{name}: no max_projection/{pair}")
                continue
            other = tuple(k for k in range(len(shape)) if k not in (a, b))
            expected = values.max(axis=other) if other else values
            projection = sweep["max_projection"][pair]
            if not np.array_equal(projection["objective"][...], expected):
                found.append(f"grids/{name}/max_projection/{pair}: not the maximum over the other axes")
            argmax = projection["argmax"][...]
            if not np.array_equal(values.reshape(-1)[argmax], expected):
                found.append(f"grids/{name}/max_projection/{pair}/argmax: does not point at the maxima")
    maxima = sweep["local_maxima"]
    flat = maxima["flat_index"][...]
    if not np.array_equal(values.reshape(-1)[flat], maxima["objective"][...]) or maxima["objective"][0] != values.max():
        found.append(f"grids/{name}/local_maxima: objective does not match the samples or misses the best")
    for index in flat:
        point = np.unravel_index(index, shape)
        for axis in range(len(shape)):
            for step in (-1, 1):
                neighbour = list(point)
                neighbour[axis] += step
                if 0 <= neighbour[axis] < shape[axis] and values[tuple(neighbour)] > values[point]:
                    found.append(f"grids/{name}/local_maxima: {index} has a higher neighbour")
    if maxima["basin_samples"][...].sum() > values.size or maxima.attrs["count"] < len(flat):
        found.append(f"grids/{name}/local_maxima: basins or count inconsistent")
    if sweep["histogram"]["counts"][...].sum() != values.size:
        found.append(f"grids/{name}/histogram: counts do not add up to the samples")
    return found


sweeps = 0
for group in ["curves", "slices", "grids"]:
    for name, sweep in f[group].items():
        sweeps += 1
        parameters = name.split("__")
        if [p.decode() if isinstance(p, bytes) else p for p in sweep.attrs["parameters"]] != parameters:
            problems.append(f"{group}/{name}: parameters attribute does not match the name")
        shape = tuple(len(sweep[f"axis{k}"]) for k in range(len(parameters)))
        if group == "grids" and "objective" not in sweep:  # --no-grid-samples: the reductions alone
            for member in ["max_projection", "local_maxima", "histogram"]:
                if member not in sweep:
                    problems.append(f"grids/{name}: no samples and no {member}")
            if any(d in sweep for d in ["phi", "normalised", "contained_points"]):
                problems.append(f"grids/{name}: some sample arrays but no objective")
            continue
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
        if group == "grids" and len(parameters) >= 2:
            problems += grid_reduction_problems(name, sweep, shape)
if sweeps == 0:
    problems.append("no sweeps")
for p in problems:
    print("FAIL:", p)
print(f"{path}: {sweeps} sweeps checked, {len(problems)} problems")
sys.exit(1 if problems else 0)
