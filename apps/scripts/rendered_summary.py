#!/usr/bin/env python3
"""Means over seeds of a rendered_study.sh folder: each back-end's camera position RMSE (world
frame and after the trajectory's SE(2) alignment) beside the Cramer-Rao bound's RMS for the
same cameras, at the dataset's corner noise and at the detector's measured one.

Usage: rendered_summary.py OUT
"""
import json
import math
import pathlib
import sys


def bound_rms(crlb, key):
    traces = [sum(s * s for s in c[key]) for c in crlb["cameras"]]
    return math.sqrt(sum(traces) / len(traces))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = pathlib.Path(sys.argv[1])
    seeds = sorted(int(p.name[len("compare"):]) for p in out.glob("compare*") if p.is_dir())
    if not seeds:
        sys.exit(f"{out}: no compare<seed> folders")
    rows = {k: [] for k in ("ekf", "ekf_aligned", "smoother", "smoother_aligned", "bound",
                            "bound_aligned", "bound_measured", "bound_measured_aligned",
                            "corner_rms_px")}
    for s in seeds:
        m = json.loads((out / f"compare{s}" / "metrics.json").read_text())
        b = json.loads((out / f"crlb{s}" / "crlb.json").read_text())
        bm = json.loads((out / f"crlb_measured{s}" / "crlb.json").read_text())
        for name in ("ekf", "smoother"):
            rows[name].append(m[name]["camera_position_rmse_m"])
            rows[name + "_aligned"].append(m[name]["camera_position_rmse_aligned_m"])
        rows["bound"].append(bound_rms(b, "position_std_m"))
        rows["bound_aligned"].append(bound_rms(b, "position_aligned_std_m"))
        rows["bound_measured"].append(bound_rms(bm, "position_std_m"))
        rows["bound_measured_aligned"].append(bound_rms(bm, "position_aligned_std_m"))
        rows["corner_rms_px"].append(b["corner_residual_rms_at_truth_px"])
    print(f"{len(seeds)} seeds ({seeds[0]}-{seeds[-1]}) of {out}: means over seeds (m)")
    for key, values in rows.items():
        mean = sum(values) / len(values)
        sd = math.sqrt(sum((v - mean) ** 2 for v in values) / max(1, len(values) - 1))
        print(f"  {key:24s} {mean:9.4f}  (std over seeds {sd:.4f})")


if __name__ == "__main__":
    main()
