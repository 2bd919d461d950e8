#!/usr/bin/python3
"""The adaptive strategy against the paper's three (`camnet experiment explore` studies).

Usage: adaptive_figures.py [--out DIR] STUDY.json [STUDY.json ...]

Writes into DIR (default: the working folder):
  adaptive.md          per world class, size and back-end: each strategy's mean camera 3-sigma
                       area (world frame and the first camera's frame) and distance with 95 %
                       intervals, each as a ratio to Return-to-Nearest's, and whether the
                       acceptance holds (area <= Nearest's at <= 60 % of its distance); the
                       forecasts' honesty: per back-end the median over runs of each run's
                       median realized / predicted trace (robot, new camera, map, map reduction),
                       and for studies that record the EKF's gate, the robot's and the new
                       camera's again over the plans without a gated detection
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
import re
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


def label(study, strategy):
    """The strategy's name, with the adaptive options that are not the defaults."""
    if strategy in HEURISTICS:
        return strategy
    a = study["options"].get("adaptive", {})
    extra = []
    if a.get("criterion", "d") != "d":
        extra.append(f"criterion {a['criterion']}")
    if a.get("lambda_relative"):
        extra.append("relative")
    if a.get("lambda_end", a.get("lambda_start")) != a.get("lambda_start"):
        extra.append(f"λ {a['lambda_start']:g} → {a['lambda_end']:g}")
    return strategy + (f" ({', '.join(extra)})" if extra else "")


def same_worlds(study):
    o = study["options"]
    return (o["world_class"], o["first_seed"], o["seeds"], o.get("knowledge"), o.get("config_file"))


def table(studies):
    # Return-to-Nearest does not depend on the adaptive options: its cell from any study of the
    # same worlds (class, seeds, knowledge, config) is the reference for every study's rows.
    nearest = {}
    for _, study in studies:
        for c in study["summary"]["cells"]:
            if c["strategy"] == "nearest":
                nearest[(same_worlds(study), c["size"], c["backend"])] = c
    lines = ["| world | size | back-end | strategy | runs | 3σ area m², world | 3σ area m², own frame | "
             "distance m | area / nearest (world, own) | distance / nearest | area ≤ nearest, distance ≤ 0.6 |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for _, study in studies:
        cells = study["summary"]["cells"]
        keys = sorted({(c["world_class"], c["size"], c["backend"]) for c in cells})
        for wc, size, backend in keys:
            at = {c["strategy"]: c for c in cells
                  if (c["world_class"], c["size"], c["backend"]) == (wc, size, backend)}
            ref = nearest.get((same_worlds(study), size, backend))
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
                lines.append(f"| {wc} | {size} | {backend} | {label(study, s)} | {c['runs']} | "
                             f"{fmt(c['sigma3_area_m2'], 2)} | "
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
    # The split by the EKF's gate (studies from 2026-12-25 on): the forecast counts every
    # sighting as taken, the EKF gates out those whose innovation fails its test.
    split = {b: [r for r in runs if r.get("forecast_gated_plans", -1) >= 0]
             for b, runs in by_backend.items()}
    if any(split.values()):
        lines += ["", "The same over the plans during which the EKF gated out no detection, and the "
                  "share of plans it gated at least one out of.", "",
                  "| driven by | runs | robot x-y at the plan's end | the camera found | "
                  "plans with a gated detection |", "|---|---|---|---|---|"]
        for backend, runs in sorted(split.items()):
            if not runs:
                continue
            cols = []
            for key in ("forecast_robot_trace_ratio_median_ungated",
                        "forecast_new_camera_trace_ratio_median_ungated"):
                vals = [r[key] for r in runs if r.get(key) is not None]
                cols.append(f"{statistics.median(vals):.3f} (n={len(vals)})" if vals else "-")
            gated = sum(r["forecast_gated_plans"] for r in runs)
            plans = sum(r["decisions"] for r in runs)
            cols.append(f"{gated} of {plans} ({100.0 * gated / plans:.0f} %)" if plans else "-")
            lines.append(f"| {backend} | {len(runs)} | " + " | ".join(cols) + " |")
    return lines


def pareto(cells, out_dir):
    """One plot per world, size and back-end: each series of adaptive runs (the same options
    but lambda) as a line over its lambdas, the heuristics as points."""
    made = []
    for wc, size, backend in sorted({(c["world_class"], c["size"], c["backend"]) for c in cells}):
        here = [c for c in cells if (c["world_class"], c["size"], c["backend"]) == (wc, size, backend)]
        series = {}
        for c in here:
            if lam(c["strategy"]) is not None:
                series.setdefault(c["series"], []).append((lam(c["strategy"]), c))
        series = {k: sorted(v, key=lambda p: p[0]) for k, v in series.items() if len(v) >= 2}
        if not series:
            continue
        fig, ax = plt.subplots(figsize=(6, 4.2))
        points = []
        for name, sweep in sorted(series.items()):
            xs = [c["distance_m"]["mean"] for _, c in sweep]
            ys = [c["sigma3_area_m2"]["mean"] for _, c in sweep]
            ax.plot(xs, ys, "o-", label=f"{name}, λ sweep")
            for (l, c), x, y in zip(sweep, xs, ys):
                ax.annotate(f"λ={l:g}", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7)
                points.append((f"{name} λ={l:g}", x, y))
        for c in here:
            s = c["strategy"]
            if s not in HEURISTICS:
                continue
            x, y = c["distance_m"]["mean"], c["sigma3_area_m2"]["mean"]
            dominated = [n for n, px, py in points if px <= x and py <= y]
            ax.plot([x], [y], "s", color=COLOURS[s], markersize=9, label=s)
            print(f"{wc} {size} {backend}: {s} ({x:.0f} m, {y:.3g} m²) dominated by "
                  f"{', '.join(dominated) if dominated else 'none'}")
        ax.set_xlabel("distance driven (m), mean over runs")
        ax.set_ylabel("mean camera 3σ area (m², world frame)")
        ax.set_yscale("log")
        runs = next(iter(series.values()))[0][1]["runs"]
        ax.set_title(f"{wc} {size}, {backend}: {runs} runs per point", fontsize=10)
        ax.legend(fontsize=7)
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
    text = "\n".join(table(studies) + honesty(studies) + study_json.failed_runs_lines(studies)) + "\n"
    with open(os.path.join(args.out, "adaptive.md"), "w") as f:
        f.write(text)
    print(text)
    # The sweep's points may come from several studies of the same worlds (the same class, size
    # and seeds): their cells are pooled, a later study's cell replacing an earlier one's.
    pooled = {}
    for _, study in studies:
        for c in study["summary"]["cells"]:
            name = label(study, c["strategy"])
            c = dict(c, series=re.sub(r"@[0-9.eE+-]+", "", name))
            pooled[(c["world_class"], c["size"], c["backend"], name)] = c
    for made in pareto(list(pooled.values()), args.out):
        print(f"wrote {made}")


if __name__ == "__main__":
    main()
