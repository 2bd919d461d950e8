#!/usr/bin/python3
"""Figures and tables of exploration studies (`camnet experiment explore --out STUDY.json`).

Usage: explore_figures.py [--backend ekf|smoother] [--out DIR] STUDY.json [STUDY.json ...]

Writes into DIR (default: the working folder):
  table2.md          per world class and strategy: the mean camera 3-sigma area (world frame and
                     the first camera's frame) and the distance (means with 95 % intervals),
                     their ratios to Return-to-Nearest's, and the paper's ratios beside them
                     (Rekleitis, Meger & Dudek 2006, Table 2); Return-to-Origin against
                     Return-to-Nearest seed by seed (median ratio, seeds where Origin is below);
                     for a study of two sizes or more, Fig. 10d's errors per size
  fig9_<world>.png   for each study holding a world of 30 nodes (else its largest), the first
                     seed's world: the graph, the true cameras and each strategy's final
                     estimates with their 3-sigma ellipses
  fig10d_<world>.png for each world class with two sizes or more: the mean camera position
                     error in the first camera's frame against the size per strategy (mean over the runs, bars from the
                     lowest to the highest run), and the fitted slope with its interval
Every number printed comes from the JSON; docs/exploration.md gives the commands.
Exits non-zero with a message naming the file when an input is missing or malformed.
"""

import argparse
import math
import os
import statistics

import study_json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Ellipse  # noqa: E402

# The paper's Table 2: 3-sigma uncertainty and distance per strategy, its units unclear.
PAPER = {
    "graph": {"origin": (0.209, 1210.0), "nearest": (0.114, 578.0), "depth": (3.05, 243.0)},
    "hospital": {"origin": (0.524, 2125.0), "nearest": (0.482, 322.0), "depth": (6.065, 115.0)},
}
ORDER = ["depth", "nearest", "origin"]
COLOURS = {"depth": "tab:red", "nearest": "tab:blue", "origin": "tab:green"}


def fail(message):
    study_json.fail("explore_figures", message)


def load(path):
    return study_json.load_study(path, "explore_figures")


def strategies(cells):
    found = {c["strategy"] for c in cells}
    return [s for s in ORDER if s in found] + sorted(found - set(ORDER))


def fmt(interval, digits):
    m, lo, hi = interval["mean"], interval["lower"], interval["upper"]
    if m is None:
        return "-"
    return f"{m:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"


def table2(studies, backend):
    lines = [
        f"Back-end: {backend}. Means over the runs with 95 % intervals; ratios are to "
        "Return-to-Nearest's mean; the paper's ratios from its Table 2.",
        "",
        "| world | size | strategy | runs | 3σ area m², world | 3σ area m², first camera's frame | "
        "distance m | area / nearest (world, own frame) | paper | distance / nearest | paper |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for path, study in studies:
        cells = [c for c in study["summary"]["cells"] if c["backend"] == backend]
        sizes = sorted({c["size"] for c in cells})
        for size in sizes:
            at = {c["strategy"]: c for c in cells if c["size"] == size}
            if not at:
                continue
            ref = at.get("nearest")
            wc = next(iter(at.values()))["world_class"]
            paper = PAPER["hospital" if wc.startswith("hospital") else "graph"]
            # A study whose robot was not seen everywhere (--sightings stops|ends) says so.
            sightings = study["options"].get("sightings", "all")
            world = wc + ("" if sightings == "all" else f" (sightings: {sightings})")
            for s in strategies(list(at.values())):
                c = at[s]
                ra = rd = pa = pd = "-"

                def ratio(key):
                    a, b = c[key]["mean"], ref[key]["mean"] if ref else None
                    return "-" if a is None or not b else f"{a / b:.2f}"

                if ref:
                    ra = f"{ratio('sigma3_area_m2')}, {ratio('sigma3_area_origin_frame_m2')}"
                    rd = ratio("distance_m")
                if s in paper:
                    pa = f"{paper[s][0] / paper['nearest'][0]:.2f}"
                    pd = f"{paper[s][1] / paper['nearest'][1]:.2f}"
                lines.append(
                    f"| {world} | {size} | {s} | {c['runs']} | {fmt(c['sigma3_area_m2'], 3)} | "
                    f"{fmt(c['sigma3_area_origin_frame_m2'], 3)} | "
                    f"{fmt(c['distance_m'], 0)} | {ra} | {pa} | {rd} | {pd} |"
                )
    growth = [g for _, st in studies for g in st["summary"]["error_growth"] if g["backend"] == backend]
    if growth:
        lines += ["", "Growth of the mean camera error (first camera's frame) with the size, least "
                  "squares over every run, 95 % interval:", "",
                  "| world | strategy | runs | slope mm/node | 95 % | intercept m |", "|---|---|---|---|---|---|"]
        for g in growth:
            lo, hi = g["slope_interval"]
            lines.append(f"| {g['world_class']} | {g['strategy']} | {g['runs']} | "
                         f"{1000 * g['slope_m_per_node']:.2f} | [{1000 * lo:.2f}, {1000 * hi:.2f}] | "
                         f"{g['intercept_m']:.3f} |")
    lines += error_by_size(studies, backend)
    lines += paired(studies, backend)
    nav = [c for _, st in studies for c in st["summary"]["cells"]
           if c["backend"] == backend and c["navigation_error_m"]["mean"] is not None]
    if nav:
        lines += ["", "The navigation test after each mapping (EKF, localizing in the map just built):", "",
                  "| world | size | strategy | runs | final position error m | final robot 3σ area m² |",
                  "|---|---|---|---|---|---|"]
        for c in nav:
            lines.append(f"| {c['world_class']} | {c['size']} | {c['strategy']} | {c['runs']} | "
                         f"{fmt(c['navigation_error_m'], 3)} | {fmt(c['navigation_sigma3_area_m2'], 3)} |")
    return "\n".join(lines) + "\n"


def error_by_size(studies, backend):
    """Fig. 10d's numbers: per size and strategy, the mean camera position error in the first
    camera's frame, mean over the runs (lowest-highest run), for studies of two sizes or more."""
    lines = []
    for _, study in studies:
        cells = [c for c in study["summary"]["cells"] if c["backend"] == backend]
        sizes = sorted({c["size"] for c in cells})
        if len(sizes) < 2:
            continue
        names = strategies(cells)
        at = {(c["size"], c["strategy"]): c for c in cells}
        lines += ["", f"Mean camera error in the first camera's frame, m ({study['options']['world_class']}; "
                  "mean over the runs, lowest-highest run):", "",
                  "| size | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
        for size in sizes:
            row = []
            for name in names:
                c = at.get((size, name))
                m = c["camera_error_origin_frame_m"]["mean"] if c else None
                row.append("-" if m is None else f"{m:.2f} ({c['camera_error_origin_frame_min_m']:.2f}-"
                           f"{c['camera_error_origin_frame_max_m']:.2f})")
            lines.append(f"| {size} | " + " | ".join(row) + " |")
    return lines


def paired(studies, backend):
    """Return-to-Origin against Return-to-Nearest seed by seed (the same world and noise): the
    median of origin / nearest and the seeds where origin is below, per score."""
    keys = [("sigma3_area_m2_mean", "3σ area, world"),
            ("sigma3_area_origin_frame_m2_mean", "3σ area, first camera's frame"),
            ("camera_error_origin_frame_mean_m", "error, first camera's frame"),
            ("camera_position_rmse_aligned_m", "aligned RMSE")]
    rows = []
    for _, study in studies:
        sightings = study["options"].get("sightings", "all")
        by = {}
        for r in study["runs"]:
            if backend in r["scores"] and r["strategy"] in ("nearest", "origin"):
                by.setdefault((r["world_class"], r["size"], r["strategy"]), {})[r["seed"]] = \
                    r["scores"][backend]
        for (wc, size, strategy), nearest in sorted(by.items()):
            origin = by.get((wc, size, "origin")) if strategy == "nearest" else None
            seeds = sorted(set(nearest) & set(origin or {}))
            if not seeds:
                continue
            cells = []
            for key, _ in keys:
                ratios = [origin[s][key] / nearest[s][key] for s in seeds
                          if origin[s][key] is not None and nearest[s][key]]
                below = sum(1 for x in ratios if x < 1.0)
                cells.append(f"{statistics.median(ratios):.2f} ({below}/{len(ratios)})"
                             if ratios else "-")
            rows.append(f"| {wc} | {size} | {sightings} | {len(seeds)} | " + " | ".join(cells) + " |")
    if not rows:
        return []
    return ["", "Return-to-Origin against Return-to-Nearest on the same seeds: the median of origin / "
            "nearest, and in brackets the seeds where Origin is below:", "",
            "| world | size | sightings | seeds | " + " | ".join(k[1] for k in keys) + " |",
            "|---|---|---|---|" + "---|" * len(keys)] + rows


def ellipse(ax, x, y, cxx, cxy, cyy, colour):
    # 3-sigma ellipse of the 2x2 covariance: axes along its eigenvectors.
    tr, det = cxx + cyy, cxx * cyy - cxy * cxy
    disc = math.sqrt(max(tr * tr / 4.0 - det, 0.0))
    l1, l2 = tr / 2.0 + disc, max(tr / 2.0 - disc, 0.0)
    angle = math.degrees(math.atan2(l1 - cxx, cxy)) if abs(cxy) > 1e-15 else (0.0 if cxx >= cyy else 90.0)
    ax.add_patch(Ellipse((x, y), 6.0 * math.sqrt(l1), 6.0 * math.sqrt(l2), angle=angle,
                         fill=False, color=colour, lw=0.8))


def fig9(path, study, backend, out_dir):
    runs = [r for r in study["runs"] if backend in r["scores"]]
    if not runs:
        return None
    sizes = sorted({r["size"] for r in runs})
    size = 30 if 30 in sizes else sizes[-1]
    seed = min(r["seed"] for r in runs if r["size"] == size)
    chosen = [r for r in runs if r["size"] == size and r["seed"] == seed]
    world = next((r for r in chosen if "nodes" in r), None)
    names = strategies([{"strategy": r["strategy"]} for r in chosen])
    fig, axes = plt.subplots(1, len(names), figsize=(5 * len(names), 5), squeeze=False)
    for ax, name in zip(axes[0], names):
        run = next(r for r in chosen if r["strategy"] == name)
        score = run["scores"][backend]
        if world is not None:
            nodes = world["nodes"]
            for a, b in world["edges"]:
                ax.plot([nodes[a][0], nodes[b][0]], [nodes[a][1], nodes[b][1]], color="0.85", lw=0.6)
        for cam in score["cameras"]:
            _, x, y, tx, ty, cxx, cxy, cyy, _ = cam
            ax.plot(tx, ty, "k+", ms=5)
            ax.plot(x, y, ".", color=COLOURS.get(name, "k"), ms=3)
            ellipse(ax, x, y, cxx, cxy, cyy, COLOURS.get(name, "k"))
        area = score["sigma3_area_m2_mean"]
        ax.set_title(f"{name}: {run['distance_m']:.0f} m, mean 3σ area "
                     f"{area if area is None else round(area, 3)} m²", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    fig.suptitle(f"{study['options']['world_class']} {size}, seed {seed}, {backend}: "
                 "truth (+), estimates and 3σ ellipses", fontsize=10)
    fig.tight_layout()
    target = os.path.join(out_dir, f"fig9_{study['options']['world_class']}_{backend}.png")
    fig.savefig(target, dpi=110)
    plt.close(fig)
    return target


def fig10d(path, study, backend, out_dir):
    cells = [c for c in study["summary"]["cells"] if c["backend"] == backend]
    if len({c["size"] for c in cells}) < 2:
        return None
    fig, ax = plt.subplots(figsize=(6, 4))
    for i, s in enumerate(strategies(cells)):
        pts = sorted((c["size"], c) for c in cells if c["strategy"] == s)
        xs = [p[0] + 0.4 * (i - 1) for p in pts]
        ys = [p[1]["camera_error_origin_frame_m"]["mean"] for p in pts]
        lo = [y - p[1]["camera_error_origin_frame_min_m"] for y, p in zip(ys, pts)]
        hi = [p[1]["camera_error_origin_frame_max_m"] - y for y, p in zip(ys, pts)]
        label = s
        for g in study["summary"]["error_growth"]:
            if g["strategy"] == s and g["backend"] == backend:
                label += (f" (slope {1000 * g['slope_m_per_node']:.1f} mm/node, 95 % "
                          f"[{1000 * g['slope_interval'][0]:.1f}, {1000 * g['slope_interval'][1]:.1f}])")
        ax.errorbar(xs, ys, yerr=[lo, hi], marker="o", capsize=3, color=COLOURS.get(s), label=label)
    ax.set_xlabel("cameras (graph nodes)")
    ax.set_ylabel("mean camera position error,\nfirst camera's frame (m)")
    ax.set_title(f"{study['options']['world_class']}, {backend}: mean, min and max over runs", fontsize=10)
    ax.legend(fontsize=7)
    fig.tight_layout()
    target = os.path.join(out_dir, f"fig10d_{study['options']['world_class']}_{backend}.png")
    fig.savefig(target, dpi=110)
    plt.close(fig)
    return target


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--backend", default="ekf", choices=["ekf", "smoother"])
    parser.add_argument("--out", default=".")
    parser.add_argument("studies", nargs="+")
    args = parser.parse_args()
    studies = [(p, load(p)) for p in args.studies]
    os.makedirs(args.out, exist_ok=True)
    table = table2(studies, args.backend)
    failed = study_json.failed_runs_lines(studies)
    if failed:
        table += "\n".join(failed) + "\n"
    with open(os.path.join(args.out, "table2.md"), "w") as f:
        f.write(table)
    print(table)
    for path, study in studies:
        for made in (fig9(path, study, args.backend, args.out),
                     fig10d(path, study, args.backend, args.out)):
            if made:
                print(f"wrote {made}")


if __name__ == "__main__":
    main()
