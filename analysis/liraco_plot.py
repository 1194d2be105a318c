"""Shared helpers of the analysis scripts: reading liraco's documented outputs, saving figures."""
import json
import math
import os
import tempfile

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

XI_NAMES = ["roll_deg", "pitch_deg", "yaw_deg", "tx_m", "ty_m", "tz_m"]


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def write_atomically(path, write, binary=True):
    """Writes through a fresh hidden sibling (created exclusively: a link planted there is never
    followed) and renames it over `path` (which replaces a link there instead of writing through it)."""
    folder, name = os.path.split(os.path.abspath(path))
    descriptor, temporary = tempfile.mkstemp(prefix=f".{name}.", dir=folder)
    try:
        with os.fdopen(descriptor, "wb" if binary else "w") as handle:
            write(handle)
        os.chmod(temporary, 0o644)
        os.replace(temporary, path)
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def save(figure, path, dpi=100):
    extension = os.path.splitext(path)[1].lstrip(".") or "png"
    write_atomically(path, lambda handle: figure.savefig(handle, dpi=dpi, format=extension))
    plt.close(figure)
    print(f"wrote {path}")


def load_result(path):
    """calibration.json: estimate, initial guess, truth (xi dicts), uncertainty, global optima."""
    with open(path) as handle:
        return json.load(handle)


def xi_list(extrinsic):
    return [extrinsic["xi"][name] for name in XI_NAMES]


def read_landscape(path):
    """{group: {name: {"axes": [...], "phi": ..., "normalised": ..., "objective": array}}} and the root
    attributes; "objective" is the values of the objective the file was sampled with (phi in files
    that predate it)."""
    out = {}
    with h5py.File(path, "r") as f:
        attrs = {k: f.attrs[k] for k in f.attrs}
        for group in ("curves", "slices", "grids"):
            out[group] = {}
            for name, sweep in f[group].items():
                axes = []
                k = 0
                while f"axis{k}" in sweep:
                    axes.append(sweep[f"axis{k}"][...])
                    k += 1
                out[group][name] = {"axes": axes, "phi": sweep["phi"][...], "normalised": sweep["normalised"][...],
                                    "objective": sweep["objective"][...] if "objective" in sweep else sweep["phi"][...]}
    return out, attrs


def local_maxima_2d(values, rise_fraction=0.02):
    """Indices of 8-neighbourhood maxima that rise a share of the range above their 5x5 minimum."""
    rows, cols = values.shape
    threshold = rise_fraction * (values.max() - values.min())
    found = []
    for r in range(rows):
        for c in range(cols):
            window = values[max(0, r - 1):r + 2, max(0, c - 1):c + 2]
            if values[r, c] < window.max():
                continue
            wide = values[max(0, r - 2):r + 3, max(0, c - 2):c + 3]
            if threshold > 0 and values[r, c] - wide.min() >= threshold:
                found.append((r, c))
    return found


def radar_bev(power, azimuths, resolution, offset, centre_fraction, half_extent_m, pixels):
    """The polar sweep resampled onto a Cartesian grid (x up, y right), nearest row and bin."""
    coords = (np.arange(pixels) + 0.5) / pixels * 2 * half_extent_m - half_extent_m
    x = coords[::-1][:, None] * np.ones((1, pixels))
    y = np.ones((pixels, 1)) * coords[None, :]
    r = np.hypot(x, y)
    theta = np.arctan2(y, x)
    spacing = 2 * math.pi / len(azimuths)
    rows = np.floor(np.mod(theta - (azimuths[0] - spacing / 2), 2 * math.pi) / spacing).astype(int) % len(azimuths)
    bins = np.floor((r - offset) / resolution - centre_fraction + 0.5).astype(int)
    image = np.zeros_like(r)
    valid = (bins >= 0) & (bins < power.shape[1])
    image[valid] = power[rows[valid], bins[valid]]
    return image
