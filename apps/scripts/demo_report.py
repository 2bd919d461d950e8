#!/usr/bin/python3
"""Figures and report.md for a `camnet compare` results folder.

Usage: demo_report.py DATASET COMPARE_DIR OUT_DIR

Reads the dataset's ground truth (groundtruth/robot.tum, groundtruth/cameras.yaml), the EKF's and
the smoother's results (COMPARE_DIR/{ekf,smoother}/trajectory.tum, cameras.yaml, and the
odometry-only estimate ekf/dead_reckoning.tum) and COMPARE_DIR/metrics.json, and writes:
  OUT_DIR/map.png        cameras with their 3-sigma x-y regions over the four trajectories (the
                         x-y ellipse taken through the floor chart: an arc where the heading
                         error dominates)
  OUT_DIR/errors.png     robot position error against time, per estimate
  OUT_DIR/report.md      the comparison table and the figures
Exits non-zero with a message naming the file when an input is missing or malformed.
"""

import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402


def fail(message):
    print(f"demo_report: {message}", file=sys.stderr)
    sys.exit(1)


def read_tum(path):
    try:
        rows = np.loadtxt(path, comments="#", ndmin=2)
    except (OSError, ValueError) as e:
        fail(f"{path}: {e}")
    if rows.shape[1] != 8:
        fail(f"{path}: expected 8 columns (t x y z qx qy qz qw), got {rows.shape[1]}")
    return rows[:, 0], rows[:, 1], rows[:, 2]


def read_yaml(path):
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        fail(f"{path}: {e}")


def cameras_of(path):
    """cam -> (position xyz, 6x6 box-plus covariance or None, forward direction xy)."""
    doc = read_yaml(path)
    out = {}
    for c in doc.get("cameras", []):
        try:
            T = np.array(c["T_world_cam"], dtype=float)
            cov = np.array(c["covariance"], dtype=float) if "covariance" in c else None
        except (KeyError, ValueError) as e:
            fail(f"{path}: camera {c.get('cam')}: {e}")
        out[int(c["cam"])] = (T[:3, 3], cov, T[:2, 2])
    return out


def ellipse(mean, cov, sigmas=3.0, n=100):
    values, vectors = np.linalg.eigh(cov)
    values = np.clip(values, 0.0, None)
    angles = np.linspace(0.0, 2.0 * math.pi, n)
    circle = np.stack([np.cos(angles), np.sin(angles)])
    points = vectors @ (sigmas * np.sqrt(values)[:, None] * circle)
    return mean[0] + points[0], mean[1] + points[1]


def floor_chart_outline(position, cov6, sigmas=3.0, n=100):
    """The 3-sigma x-y ellipse of a box-plus covariance, bent the way the floor chart bends it
    (docs/conventions.md): each point of the ellipse is traced back to the smallest chart step
    (rho_x, rho_y, a) that reaches it to first order, and that step is then taken exactly (turn by
    a about the world's vertical axis, then translate by V(a) rho). Far from the start, where the
    heading error dominates, the ellipse becomes the arc the camera can swing on."""
    t = np.asarray(position[:2], dtype=float)
    A = np.eye(6)
    A[0, 5], A[1, 5] = t[1], -t[0]
    chart = A @ cov6 @ A.T
    idx = [0, 1, 5]
    C = chart[np.ix_(idx, idx)]
    J = np.array([[1.0, 0.0, -t[1]], [0.0, 1.0, t[0]]])  # d position / d (rho_x, rho_y, a)
    S = J @ C @ J.T  # = the box-plus x-y block
    ex, ey = ellipse(t, S, sigmas, n)
    steps = C @ J.T @ np.linalg.solve(S, np.stack([ex - t[0], ey - t[1]]))
    xs, ys = [], []
    for rx, ry, a in steps.T:
        if abs(a) < 1e-9:
            V = np.eye(2)
        else:
            V = np.array([[math.sin(a), -(1.0 - math.cos(a))], [1.0 - math.cos(a), math.sin(a)]]) / a
        R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        q = R @ t + V @ np.array([rx, ry])
        xs.append(q[0])
        ys.append(q[1])
    return np.array(xs), np.array(ys)


def interpolate_truth(t, truth):
    tt, tx, ty = truth
    return np.interp(t, tt, tx), np.interp(t, tt, ty)


def main():
    if len(sys.argv) != 4:
        fail("usage: demo_report.py DATASET COMPARE_DIR OUT_DIR")
    dataset, compare, out = sys.argv[1:]
    os.makedirs(out, exist_ok=True)
    truth = read_tum(os.path.join(dataset, "groundtruth", "robot.tum"))
    truth_cams = cameras_of(os.path.join(dataset, "groundtruth", "cameras.yaml"))
    runs = {
        "odometry only": read_tum(os.path.join(compare, "ekf", "dead_reckoning.tum")),
        "EKF": read_tum(os.path.join(compare, "ekf", "trajectory.tum")),
        "smoother": read_tum(os.path.join(compare, "smoother", "trajectory.tum")),
    }
    cams = {
        "EKF": cameras_of(os.path.join(compare, "ekf", "cameras.yaml")),
        "smoother": cameras_of(os.path.join(compare, "smoother", "cameras.yaml")),
    }
    metrics_path = os.path.join(compare, "metrics.json")
    try:
        with open(metrics_path) as f:
            metrics = json.load(f)
        ekf, smoother = metrics["ekf"], metrics["smoother"]
    except (OSError, ValueError, KeyError) as e:
        fail(f"{metrics_path}: {e}")

    colours = {"ground truth": "k", "odometry only": "tab:gray", "EKF": "tab:red",
               "smoother": "tab:blue"}
    fig, ax = plt.subplots(figsize=(11, 7))
    ax.plot(truth[1], truth[2], color=colours["ground truth"], lw=1.2, label="ground truth")
    for name, (_, x, y) in runs.items():
        ax.plot(x, y, color=colours[name], lw=0.8, alpha=0.8, label=name)
    for cam, (p, _, forward) in truth_cams.items():
        ax.plot(p[0], p[1], "k^", ms=8)
        ax.annotate(f"cam{cam}", (p[0], p[1]), textcoords="offset points", xytext=(6, 6))
        ax.arrow(p[0], p[1], 0.8 * forward[0], 0.8 * forward[1], color="k", width=0.02)
    for name, estimate in cams.items():
        for cam, (p, cov, _) in estimate.items():
            ax.plot(p[0], p[1], "o", color=colours[name], ms=4)
            if cov is not None and np.all(np.isfinite(cov)):
                ex, ey = floor_chart_outline(p, cov)
                ax.plot(ex, ey, color=colours[name], lw=1.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("cameras (triangles: truth; dots and 3-sigma regions, bent along the heading "
                 "turn: estimates) and trajectories", fontsize=10)
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "map.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(11, 4))
    for name, (t, x, y) in runs.items():
        gx, gy = interpolate_truth(t, truth)
        ax.plot(t - t[0], np.hypot(x - gx, y - gy), color=colours[name], lw=0.8, label=name)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("robot position error (m)")
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "errors.png"), dpi=120)
    plt.close(fig)

    rows = [
        ("robot ATE (m)", "robot_ate_m"),
        ("robot ATE after the SE(2) alignment (m)", "robot_ate_aligned_m"),
        ("robot max single-step correction (m)", "robot_max_jump_m"),
        ("camera position RMSE (m)", "camera_position_rmse_m"),
        ("camera position RMSE after that alignment (m)", "camera_position_rmse_aligned_m"),
        ("camera orientation RMSE (deg)", "camera_orientation_rmse_deg"),
        ("camera NEES, mean (6 dof)", "camera_nees_mean"),
        ("camera NEES in the floor chart, mean (6 dof)", "camera_nees_floor_mean"),
        ("final robot NEES (3 dof)", "robot_final_nees"),
        ("3-sigma ellipse area, sum (m^2)", "ellipse_area_3sigma_sum_m2"),
        ("run time (s)", "run_time_s"),
    ]
    lines = [
        f"# camnet demo: {metrics.get('dataset', '?')}",
        "",
        "The EKF (online, the paper's filter) and the Ceres smoother (offline, the whole run in",
        "one problem) on the same detections and calibrations, against the simulator's ground",
        "truth. Generated by `apps/scripts/demo_report.py` from `metrics.json`.",
        "",
        "| metric | EKF | smoother | smoother / EKF |",
        "|---|---:|---:|---:|",
    ]
    for label, key in rows:
        a, b = ekf.get(key), smoother.get(key)
        if a is None or b is None:
            continue
        ratio = f"{b / a:.3f}" if a else "n/a"
        lines.append(f"| {label} | {a:.4g} | {b:.4g} | {ratio} |")
    for label, key in [("fx, fy error RMSE (px)", "focal_rmse_px"),
                       ("cx, cy error RMSE (px)", "principal_point_rmse_px")]:
        a = ekf.get("intrinsics", {}).get(key)
        b = smoother.get("intrinsics", {}).get(key)
        if a is not None and b is not None:
            lines.append(f"| {label} (EKF: per-camera calibration) | {a:.4g} | {b:.4g} | "
                         f"{b / a:.3f} |")
    lines += [
        "",
        "![map](map.png)",
        "",
        "![robot position error](errors.png)",
        "",
    ]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines))
    print(f"demo_report: wrote {out}/report.md, map.png, errors.png")


if __name__ == "__main__":
    main()
