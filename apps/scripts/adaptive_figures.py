#!/usr/bin/python3
"""The adaptive strategy against the paper's three (`camnet experiment explore` studies).

Usage: adaptive_figures.py [--out DIR] STUDY.json [STUDY.json ...]

Writes into DIR (default: the working folder):
  adaptive.md          per world class, size and back-end: each strategy's mean camera 3-sigma
                       area (world frame and the first camera's frame) and distance with 95 %
                       intervals, each as a ratio to Return-to-Nearest's, and whether the
                       acceptance holds (area <= Nearest's at <= 60 % of its distance); the
                       forecasts' honesty: per back-end the median over runs of each run's
                       median realized / predicted trace (robot, new camera, map, map reduction)
  pareto_<world>_<size>_<backend>.png
                       for studies holding a lambda sweep (strategies adaptive@L; the cells of
                       all the studies given are pooled, so give studies of the same worlds and
                       seeds): mean distance
                       against mean 3-sigma area, the adaptive points joined in order of lambda,
                       the paper's strategies as points; which of them the adaptive points
                       dominate is printed
Every number comes from the JSON; docs/exploration.md gives the commands.
Exits non-zero with a message naming the file when an input is missing or malformed.
"""

import argparse
import os
import statistics
import sys

import study_json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HEURISTICS = ["depth", "nearest", "origin"]
COLOURS = {"depth": "tab:red", "nearest": "tab:blue", "origin": "tab:green"}
FORECASTS = [
    ("forecast_robot_trace_ratio_median", "robot x-y at the plan's end"),
    ("forecast_new_camera_trace_ratio_median", "the camera found"),
    ("forecast_map_trace_ratio_median", "cameras mapped at the decision"),
    ("forecast_map_reduction_ratio_median", "their trace's reduction (plans forecast to cut it by >= 1 %)"),
]


def fail(message):
    study_json.fail("adaptive_figures", message)


def load(path):
    return study_json.load_study(path, "adaptive_figures")


def fmt(iv, digits):
    if iv["mean"] is None:
        return "-"
    return f"{iv['mean']:.{digits}f} [{iv['lower']:.{digits}f}, {iv['upper']:.{digits}f}]"


def lam(strategy):
    return float(strategy.split("@")[1]) if "@" in strategy else None


def table(studies):
    lines = ["| world | size | back-end | strategy | runs | 3σ area m², world | 3σ area m², own frame | "
             "distance m | area / nearest (world, own) | distance / nearest | area ≤ nearest, distance ≤ 0.6 |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for _, study in studies:
        cells = study["summary"]["cells"]
        keys = sorted({(c["world_class"], c["size"], c["backend"]) for c in cells})
        for wc, size, backend in keys:
            at = {c["strategy"]: c for c in cells
                  if (c["world_class"], c["size"], c["backend"]) == (wc, size, backend)}
            ref = at.get("nearest")
            order = [s for s in HEURISTICS if s in at] + sorted(s for s in at if s not in HEURISTICS)
            for s in order:
                c = at[s]
                ra = rd = ok = "-"
                if ref and s != "nearest":
                    a, ao, d = (c[k]["mean"] for k in ("sigma3_area_m2", "sigma3_area_origin_frame_m2", "distance_m"))
                    na, nao, nd = (ref[k]["mean"] for k in ("sigma3_area_m2", "sigma3_area_origin_frame_m2", "distance_m"))
                    ra = f"{a / na:.2f}, {ao / nao:.2f}"
                    rd = f"{d / nd:.2f}"
                    if not s in HEURISTICS:
                        ok = ("yes" if a <= na and d <= 0.6 * nd else "no") + \
                             (", own frame yes" if ao <= nao and d <= 0.6 * nd else ", own frame no")
                lines.append(f"| {wc} | {size} | {backend} | {s} | {c['runs']} | {fmt(c['sigma3_area_m2'], 2)} | "
                             f"{fmt(c['sigma3_area_origin_frame_m2'], 2)} | {fmt(c['distance_m'], 0)} | "
                             f"{ra} | {rd} | {ok} |")
    return lines


def honesty(studies):
    by_backend = {}
    for _, study in studies:
        for r in study["runs"]:
            if r.get("driven_by"):
                by_backend.setdefault(r["driven_by"], []).append(r)
    if not by_backend:
        return []
    lines = ["", "Forecasts against what driving the plan gave: the median over runs of each run's "
             "median realized / predicted trace (1 is an exact forecast).", "",
             "| driven by | runs | " + " | ".join(name for _, name in FORECASTS) + " |",
             "|---|---|" + "---|" * len(FORECASTS)]
    for backend, runs in sorted(by_backend.items()):
        cols = []
        for key, _ in FORECASTS:
            vals = [r[key] for r in runs if r.get(key) is not None]
            cols.append(f"{statistics.median(vals):.3f} (n={len(vals)})" if vals else "-")
        lines.append(f"| {backend} | {len(runs)} | " + " | ".join(cols) + " |")
    return lines


def pareto(cells, out_dir):
    made = []
    for wc, size, backend in sorted({(c["world_class"], c["size"], c["backend"]) for c in cells}):
        at = {c["strategy"]: c for c in cells if (c["world_class"], c["size"], c["backend"]) == (wc, size, backend)}
        sweep = sorted((lam(s), c) for s, c in at.items() if lam(s) is not None)
        if len(sweep) < 2:
            continue
        fig, ax = plt.subplots(figsize=(6, 4.2))
        xs = [c["distance_m"]["mean"] for _, c in sweep]
        ys = [c["sigma3_area_m2"]["mean"] for _, c in sweep]
        ax.plot(xs, ys, "o-", color="black", label="adaptive, λ sweep")
        for (l, c), x, y in zip(sweep, xs, ys):
            ax.annotate(f"λ={l:g}", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
        for s in HEURISTICS:
            if s in at:
                c = at[s]
                x, y = c["distance_m"]["mean"], c["sigma3_area_m2"]["mean"]
                dominated = [f"{l:g}" for (l, a), ax_, ay in zip(sweep, xs, ys) if ax_ <= x and ay <= y]
                ax.plot([x], [y], "s", color=COLOURS[s], markersize=9, label=s)
                print(f"{wc} {size} {backend}: {s} ({x:.0f} m, {y:.3g} m²) dominated by λ = "
                      f"{', '.join(dominated) if dominated else 'none'}")
        ax.set_xlabel("distance driven (m), mean over runs")
        ax.set_ylabel("mean camera 3σ area (m², world frame)")
        ax.set_yscale("log")
        ax.set_title(f"{wc} {size}, {backend}: {sweep[0][1]['runs']} runs per point", fontsize=10)
        ax.legend(fontsize=8)
        fig.tight_layout()
        target = os.path.join(out_dir, f"pareto_{wc}_{size}_{backend}.png")
        fig.savefig(target, dpi=110)
        plt.close(fig)
        made.append(target)
    return made


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default=".")
    parser.add_argument("studies", nargs="+")
    args = parser.parse_args()
    studies = [(p, load(p)) for p in args.studies]
    os.makedirs(args.out, exist_ok=True)
    text = "\n".join(table(studies) + honesty(studies)) + "\n"
    with open(os.path.join(args.out, "adaptive.md"), "w") as f:
        f.write(text)
    print(text)
    # The sweep's points may come from several studies of the same worlds (the same class, size
    # and seeds): their cells are pooled, a later study's cell replacing an earlier one's.
    pooled = {}
    for _, study in studies:
        for c in study["summary"]["cells"]:
            pooled[(c["world_class"], c["size"], c["backend"], c["strategy"])] = c
    for made in pareto(list(pooled.values()), args.out):
        print(f"wrote {made}")


if __name__ == "__main__":
    main()
