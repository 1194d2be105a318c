#!/usr/bin/env python3
"""One self-contained HTML page for a result folder: the estimate with its uncertainty and the
error against the truth, the search's local optima, and every figure the other scripts can draw
from what the folder holds (overlay.h5, landscape*.h5, trials*.h5), embedded as PNG."""
import argparse
import base64
import glob
import html
import json
import os
import subprocess
import sys

try:
    import h5py

    from liraco_plot import XI_NAMES, write_atomically
except ImportError as missing:
    sys.stderr.write(f"liraco: error: analysis/report.py: {missing} (it needs Debian's python3-numpy, python3-h5py "
                     "and python3-matplotlib)\n")
    sys.exit(4)

HERE = os.path.dirname(os.path.abspath(__file__))
# Exit codes liraco report reads: the one line on stderr has said it all.
EXIT_BAD_INPUT = 3


class ReportError(Exception):
    """A fault in the result folder: the file and the problem, reported as one line."""

    def __init__(self, path, problem):
        super().__init__(f"{path}: {problem}")


def one_line(text, limit=300):
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[:limit] + "..."


def run(script, source, *args):
    """Runs another analysis script on `source`; its failure is the source's fault, said in one line."""
    done = subprocess.run([sys.executable, os.path.join(HERE, script), *args], stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        lines = [line for line in done.stderr.splitlines() if line.strip()]
        raise ReportError(source, f"{script} cannot draw it: {one_line(lines[-1]) if lines else f'exit {done.returncode}'}")


def open_landscape(path, want):
    try:
        with h5py.File(path, "r") as f:
            return want(f)
    except (OSError, KeyError, ValueError, TypeError) as error:
        raise ReportError(path, f"not a readable liraco HDF5 file ({one_line(error)})") from None


REQUIRED_RESULT_KEYS = {"estimate": dict, "initial_guess": dict, "dataset": str, "frames": int, "lidar_points": int,
                        "index": str, "evaluations": int, "seconds": (int, float), "seed": int, "liraco_version": str}


def load_checked_result(path):
    """calibration.json as liraco calibrate writes it, or a ReportError naming what is wrong."""
    try:
        with open(path) as handle:
            result = json.load(handle)
    except (OSError, UnicodeDecodeError, ValueError) as error:
        raise ReportError(path, f"not a readable JSON file ({one_line(error)})") from None
    if not isinstance(result, dict):
        raise ReportError(path, "not a liraco calibration result (not a JSON object)")
    for key, kind in REQUIRED_RESULT_KEYS.items():
        if not isinstance(result.get(key), kind):
            raise ReportError(path, f"not a liraco calibration result (no valid '{key}')")
    for key in ("estimate", "initial_guess"):
        xi = result[key].get("xi")
        if not isinstance(xi, dict) or not all(isinstance(xi.get(n), (int, float)) for n in XI_NAMES):
            raise ReportError(path, f"not a liraco calibration result ('{key}' has no six xi values)")
    return result


MEANING = {
    "overlay": "The LiDAR points of one frame (cropped, ground removed) over the radar sweep's occupied cells, "
               "at the initial guess, the estimate and the ground truth when it is known. At a right extrinsic "
               "the points lie on the occupied cells; a shift or turn between them is the error left.",
    "curves": "The objective each file was sampled with (for liraco calibrate's landscape.h5: the one it "
              "maximised) along each parameter, the other five held at the centre (for calibrate: the estimate; "
              "the paper's convexity figure). One sharp peak at the centre: the data pin that "
              "parameter down. A flat top, a plateau or several peaks: they hardly do, whatever the optimiser "
              "returned -- read it beside the sigma and the POORLY CONSTRAINED flags above.",
    "slices": "The objective over pairs of parameters. A round peak: both observed independently; a long "
              "diagonal ridge: the data trade one for the other (e.g. pitch against t_z), so their errors go together.",
    "trials": "Calibrations from seeded random initial guesses: where each start ended against the reference or "
              "truth. Ends clustered at one point: the search is robust over that range of guesses.",
    "thresholds": "How the estimate and its error move with the intensity thresholds V_th and W_th.",
}


def figures_for(folder, out_dir, result_path):
    """(title, png, what it means) for every figure the folder's files give."""
    figures = []
    overlay = os.path.join(folder, "overlay.h5")
    if os.path.exists(overlay):
        run("overlay.py", overlay, overlay, "--out", os.path.join(out_dir, "overlay.png"))
        figures.append(("LiDAR over the radar sweep", "overlay.png", MEANING["overlay"]))
    landscapes = sorted(glob.glob(os.path.join(folder, "landscape*.h5")))
    extra = ["--result", result_path] if result_path else []
    if landscapes:
        run("curves.py", ", ".join(landscapes), *landscapes, "--labels", *[os.path.basename(p) for p in landscapes],
            *extra, "--objective", "objective", "--out", os.path.join(out_dir, "curves.png"))
        figures.append(("1-D cost curves", "curves.png", MEANING["curves"]))
        for path in landscapes:
            if open_landscape(path, lambda f: len(f["slices"]) > 0):
                name = os.path.basename(path).replace(".h5", "-slices.png")
                run("slices.py", path, path, *extra, "--out", os.path.join(out_dir, name))
                figures.append((f"2-D slices of {os.path.basename(path)}", name, MEANING["slices"]))
    for path in sorted(glob.glob(os.path.join(folder, "trials*.h5"))):
        thresholds = open_landscape(path, lambda f: "thresholds" in f)
        name = os.path.basename(path).replace(".h5", ".png")
        run("thresholds.py" if thresholds else "trials.py", path, path, "--out", os.path.join(out_dir, name))
        figures.append((("Intensity thresholds: " if thresholds else "Trials: ") + os.path.basename(path), name,
                        MEANING["thresholds" if thresholds else "trials"]))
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


def inputs_of(folder):
    """The files the report is drawn from; none at all is a fault."""
    names = ["calibration.json", "overlay.h5"]
    found = [n for n in names if os.path.exists(os.path.join(folder, n))]
    found += glob.glob(os.path.join(folder, "landscape*.h5")) + glob.glob(os.path.join(folder, "trials*.h5"))
    if not found:
        raise ReportError(folder, "nothing to report (no calibration.json, overlay.h5, landscape*.h5 or trials*.h5)")
    return found


def figures_folder(folder):
    out_dir = os.path.join(folder, "figures")
    if os.path.islink(out_dir):
        raise ReportError(out_dir, "is a symbolic link; not writing through it")
    if os.path.exists(out_dir) and not os.path.isdir(out_dir):
        raise ReportError(out_dir, "is not a folder")
    os.makedirs(out_dir, exist_ok=True)
    return out_dir


def write_report(folder, out):
    inputs_of(folder)
    result_path = os.path.join(folder, "calibration.json")
    result = load_checked_result(result_path) if os.path.exists(result_path) else None
    out_dir = figures_folder(folder)
    figures = figures_for(folder, out_dir, result_path if result else None)
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>liraco report</title><style>",
             "body{font-family:sans-serif;margin:2em;background:#fff;color:#222} table{border-collapse:collapse;margin:1em 0}",
             "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right} img{max-width:100%;border:1px solid #ddd}",
             "</style></head><body>", f"<h1>liraco report: {html.escape(folder)}</h1>"]
    if result:
        try:
            parts.append(f"<p>dataset <code>{html.escape(result['dataset'])}</code>, {result['frames']} frames, "
                         f"{result['lidar_points']} LiDAR points, index {html.escape(result['index'])}, "
                         f"{result['evaluations']} evaluations in {result['seconds']:.1f} s, seed {result['seed']}, "
                         f"liraco {html.escape(result['liraco_version'])}</p>")
            parts.append("<h2>Estimate</h2>" + estimate_table(result))
            parts.append("<h2>Local optima found</h2>" + optima_table(result))
        except (KeyError, TypeError, ValueError, IndexError) as error:
            raise ReportError(result_path, f"not a liraco calibration result ({one_line(error)})") from None
    for title, name, meaning in figures:
        with open(os.path.join(out_dir, name), "rb") as handle:
            data = base64.b64encode(handle.read()).decode()
        parts.append(f"<h2>{html.escape(title)}</h2><p>{html.escape(meaning)}</p>"
                     f"<img alt='{html.escape(title)}' src='data:image/png;base64,{data}'>")
    parts.append("</body></html>")
    write_atomically(out, lambda handle: handle.write("\n".join(parts)), binary=False)
    print(f"wrote {out} ({len(figures)} figures)")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("folder", help="a result folder (liraco calibrate --out, landscapes and trials beside it)")
    parser.add_argument("--out", help="HTML file to write (default FOLDER/report.html)")
    args = parser.parse_args()
    try:
        write_report(args.folder, args.out or os.path.join(args.folder, "report.html"))
    except ReportError as error:
        sys.stderr.write(f"liraco: error: {one_line(error, 600)}\n")
        sys.exit(EXIT_BAD_INPUT)
    except OSError as error:
        sys.stderr.write(f"liraco: error: {one_line(f'{error.filename or args.folder}: {error.strerror or error}', 600)}\n")
        sys.exit(EXIT_BAD_INPUT)


if __name__ == "__main__":
    main()
