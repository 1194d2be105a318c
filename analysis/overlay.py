#!/usr/bin/env python3
"""LiDAR points over the radar sweep (bird's-eye view) for the initial guess, the estimate and the
ground truth, plus a zoomed side view of points against the radar's height band.
Reads the overlay file `liraco calibrate` writes (docs/hdf5-schema.md, "Overlay file")."""
import argparse
import math

import h5py
import numpy as np

from liraco_plot import plt, radar_bev, save


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("overlay", help="overlay.h5 written by liraco calibrate")
    parser.add_argument("--out", default="overlay.png", help="PNG to write")
    parser.add_argument("--extent", type=float, default=50.0, help="half width of the bird's-eye view [m]")
    parser.add_argument("--pixels", type=int, default=700, help="bird's-eye image resolution")
    args = parser.parse_args()
    with h5py.File(args.overlay, "r") as f:
        radar = f["radar"]
        power = radar["power"][...]
        azimuths = radar["row_centre_azimuth_rad"][...]
        attrs = {k: radar.attrs[k] for k in radar.attrs}
        points = f["lidar/points_lidar"][...]
        transforms = {name.replace("T_radar_lidar_", ""): f["extrinsics"][name][...] for name in f["extrinsics"]}
    tan_half = math.tan(math.radians(float(attrs["vertical_beamwidth_deg"]) / 2))
    image = radar_bev(power, azimuths, float(attrs["resolution_m"]), float(attrs["range_offset_m"]),
                      float(attrs["bin_centre_fraction"]), args.extent, args.pixels)
    order = [name for name in ("initial", "estimate", "truth") if name in transforms]
    figure, axes = plt.subplots(1, len(order) + 1, figsize=(5.2 * (len(order) + 1), 5.4))
    homogeneous = np.hstack([points, np.ones((len(points), 1))])
    for axis, name in zip(axes, order):
        p = (transforms[name] @ homogeneous.T).T[:, :3]
        r = np.hypot(p[:, 0], p[:, 1])
        in_band = np.abs(p[:, 2]) <= r * tan_half
        axis.imshow(image, cmap="gray", vmin=0, vmax=160, extent=[-args.extent, args.extent, -args.extent, args.extent])
        axis.scatter(p[in_band, 1], p[in_band, 0], s=0.6, c="#ff3030", linewidths=0, label="LiDAR in the radar band")
        axis.set_xlim(-args.extent, args.extent)
        axis.set_ylim(-args.extent, args.extent)
        axis.set_title(f"{name}: {int(in_band.sum())} points in band")
        axis.set_xlabel("radar y [m]")
        axis.set_ylabel("radar x [m]")
    side = axes[-1]
    p = (transforms["estimate"] @ homogeneous.T).T[:, :3]
    strip = (np.abs(p[:, 1]) < 3.0) & (p[:, 0] > 0) & (p[:, 0] < args.extent)
    side.scatter(p[strip, 0], p[strip, 2], s=1.0, c="#1f77b4", linewidths=0)
    reach = np.array([0.0, args.extent])
    side.plot(reach, reach * tan_half, "r-", lw=1, label="radar band")
    side.plot(reach, -reach * tan_half, "r-", lw=1)
    side.set_ylim(-3, 3)
    side.set_xlabel("radar x [m] (|y| < 3 m)")
    side.set_ylabel("radar z [m]")
    side.set_title("side view at the estimate")
    side.legend(loc="upper left")
    figure.tight_layout()
    save(figure, args.out)


if __name__ == "__main__":
    main()
