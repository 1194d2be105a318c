#!/usr/bin/env python3
"""One self-contained HTML page for a result folder: the estimate with its uncertainty and the
error against the truth, the search's local optima, and every figure the other scripts can draw
from what the folder holds (overlay.h5, landscape*.h5, trials*.h5), embedded as PNG."""
import argparse
import base64
import glob
import html
import os
import subprocess
import sys

import h5py

from liraco_plot import XI_NAMES, load_result

HERE = os.path.dirname(os.path.abspath(__file__))


def run(script, *args):
    subprocess.run([sys.executable, os.path.join(HERE, script), *args], check=True, stdout=subprocess.DEVNULL)


def figures_for(folder, out_dir, result_path):
    figures = []
    overlay = os.path.join(folder, "overlay.h5")
    if os.path.exists(overlay):
        run("overlay.py", overlay, "--out", os.path.join(out_dir, "overlay.png"))
        figures.append(("LiDAR over the radar sweep", "overlay.png"))
    landscapes = sorted(glob.glob(os.path.join(folder, "landscape*.h5")))
    extra = ["--result", result_path] if result_path else []
    if landscapes:
        run("curves.py", *landscapes, "--labels", *[os.path.basename(p) for p in landscapes], *extra,
            "--out", os.path.join(out_dir, "curves.png"))
        figures.append(("1-D cost curves", "curves.png"))
        for path in landscapes:
            with h5py.File(path, "r") as f:
                has_slices = len(f["slices"]) > 0
            if has_slices:
                name = os.path.basename(path).replace(".h5", "-slices.png")
                run("slices.py", path, *extra, "--out", os.path.join(out_dir, name))
                figures.append((f"2-D slices of {os.path.basename(path)}", name))
    for path in sorted(glob.glob(os.path.join(folder, "trials*.h5"))):
        with h5py.File(path, "r") as f:
            thresholds = "thresholds" in f
        name = os.path.basename(path).replace(".h5", ".png")
        run("thresholds.py" if thresholds else "trials.py", path, "--out", os.path.join(out_dir, name))
        figures.append((("Intensity thresholds: " if thresholds else "Trials: ") + os.path.basename(path), name))
    return figures


def estimate_table(result):
    per = result.get("uncertainty", {}).get("parameters", {})
    has_truth = "ground_truth" in result
    rows = ["<tr><th>parameter</th><th>initial</th><th>estimate</th><th>~sigma</th>"
            + ("<th>truth</th><th>error</th>" if has_truth else "") + "<th></th></tr>"]
    for name in XI_NAMES:
        sigma = per.get(name, {}).get("sigma", "locked")
        poor = per.get(name, {}).get("poorly_constrained", False)
        cells = [name, f"{result['initial_guess']['xi'][name]:.4f}", f"{result['estimate']['xi'][name]:.4f}",
                 f"{sigma:.4f}" if isinstance(sigma, float) else str(sigma)]
        if has_truth:
            cells += [f"{result['ground_truth']['xi'][name]:.4f}", f"{result['error_vs_truth']['estimate'][name]:+.4f}"]
        cells.append("<b>POORLY CONSTRAINED</b>" if poor else "")
        rows.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    return "<table>" + "".join(rows) + "</table>"


def optima_table(result):
    optima = result.get("global_search", {}).get("optima_best_first")
    if not optima:
        starts = result.get("starts", [])
        optima = [{"xi": s["end_xi"], "objective": s["objective"], "candidates_converged": "-"} for s in starts]
    rows = ["<tr><th>#</th><th>objective</th>" + "".join(f"<th>{n}</th>" for n in XI_NAMES) + "<th>candidates</th></tr>"]
    for i, o in enumerate(optima):
        rows.append(f"<tr><td>{i + 1}</td><td>{o['objective']:.6g}</td>" + "".join(f"<td>{v:.4f}</td>" for v in o["xi"])
                    + f"<td>{o['candidates_converged']}</td></tr>")
    return "<table>" + "".join(rows) + "</table>"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("folder", help="a result folder (liraco calibrate --out, landscapes and trials beside it)")
    parser.add_argument("--out", help="HTML file to write (default FOLDER/report.html)")
    args = parser.parse_args()
    folder = args.folder
    out = args.out or os.path.join(folder, "report.html")
    out_dir = os.path.join(folder, "figures")
    os.makedirs(out_dir, exist_ok=True)
    result_path = os.path.join(folder, "calibration.json")
    result = load_result(result_path) if os.path.exists(result_path) else None
    figures = figures_for(folder, out_dir, result_path if result else None)
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>liraco report</title><style>",
             "body{font-family:sans-serif;margin:2em;background:#fff;color:#222} table{border-collapse:collapse;margin:1em 0}",
             "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right} img{max-width:100%;border:1px solid #ddd}",
             "</style></head><body>", f"<h1>liraco report: {html.escape(folder)}</h1>"]
    if result:
        parts.append(f"<p>dataset <code>{html.escape(result['dataset'])}</code>, {result['frames']} frames, "
                     f"{result['lidar_points']} LiDAR points, index {result['index']}, {result['evaluations']} evaluations "
                     f"in {result['seconds']:.1f} s, seed {result['seed']}, liraco {result['liraco_version']}</p>")
        parts.append("<h2>Estimate</h2>" + estimate_table(result))
        parts.append("<h2>Local optima found</h2>" + optima_table(result))
    for title, name in figures:
        with open(os.path.join(out_dir, name), "rb") as handle:
            data = base64.b64encode(handle.read()).decode()
        parts.append(f"<h2>{html.escape(title)}</h2><img alt='{html.escape(title)}' src='data:image/png;base64,{data}'>")
    if not result and not figures:
        raise SystemExit(f"{folder}: nothing to report (no calibration.json, overlay.h5, landscape*.h5 or trials*.h5)")
    parts.append("</body></html>")
    with open(out + ".partial", "w") as handle:
        handle.write("\n".join(parts))
    os.replace(out + ".partial", out)
    print(f"wrote {out} ({len(figures)} figures)")


if __name__ == "__main__":
    main()
