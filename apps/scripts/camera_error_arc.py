#!/usr/bin/python3
"""How a back-end's camera errors spread over many runs of one scenario.

Usage: camera_error_arc.py [--backend smoother|ekf] DATASET COMPARE_DIR [COMPARE_DIR ...]

DATASET is any one of the runs' datasets (`camnet simulate`): its groundtruth/cameras.yaml is
the truth, which must be the same for every run (a scenario's seeds differ only in noise).
Each COMPARE_DIR is a `camnet compare --out` folder of one run. For each camera, over the runs:

  dy/dpsi, dx/dpsi, x: psi^2, y: psi^2
                 least-squares fit of the position error on the yaw error psi and psi^2
                 (x, y: world frame; a turn about a vertical axis at distance L gives a linear
                 term across the lever arm and -L/2 psi^2 along it); "P:" the linear
                 slopes the mean covariance implies, P_y,yaw / P_yaw,yaw and P_x,yaw / P_yaw,yaw
  NEES own / mean  box-plus NEES against each run's covariance, and against the mean of them
  var ratio x y  variance of the x, y errors over the runs / the mean covariance's
  intrinsics z^2 mean squared (estimate - truth) / reported sigma of fx fy cx cy k1 k2 p1 p2

docs/smoother_network.md (Consistency, "The banana") gives the commands and reads the output.
Exits non-zero with a message naming the file when an input is missing or malformed.
"""

import os
import re
import sys

import numpy as np
import yaml


def fail(message):
    print(f"camera_error_arc: {message}", file=sys.stderr)
    sys.exit(1)


def load_yaml(path):
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        fail(f"{path}: {e}")


def rotation_vector(R):
    """Log of a rotation matrix (angle below pi), as a 3-vector."""
    c = max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0))
    angle = np.arccos(c)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if angle < 1e-9:
        return 0.5 * w
    return angle / (2.0 * np.sin(angle)) * w


def opencv_matrix(text, key, path):
    m = re.search(key + r":.*?data:\s*\[(.*?)\]", text, re.S)
    if m is None:
        fail(f"{path}: no {key}")
    return np.array([float(x) for x in m.group(1).replace("\n", " ").split(",")])


def main(argv):
    backend = "smoother"
    if len(argv) > 1 and argv[1] == "--backend":
        if len(argv) < 3 or argv[2] not in ("smoother", "ekf"):
            fail("--backend takes smoother or ekf")
        backend = argv[2]
        argv = argv[:1] + argv[3:]
    if len(argv) < 4:
        fail("usage: camera_error_arc.py [--backend smoother|ekf] DATASET COMPARE_DIR "
             "COMPARE_DIR [...] (at least two runs)")
    truth_path = os.path.join(argv[1], "groundtruth", "cameras.yaml")
    truth = load_yaml(truth_path)
    try:
        T_true = {c["cam"]: np.array(c["T_world_cam"], float) for c in truth["cameras"]}
        K_true = {c["cam"]: np.array([float(x) for x in c["intrinsics"] + c["distortion_coeffs"]])
                  for c in truth["cameras"]}
    except (KeyError, TypeError, ValueError) as e:
        fail(f"{truth_path}: {e}")

    errors, covariances, intrinsics_z = {}, {}, {}
    for run in argv[2:]:
        path = os.path.join(run, backend, "cameras.yaml")
        m = load_yaml(path)
        for c in m.get("cameras", []):
            cam = c["cam"]
            if cam not in T_true:
                fail(f"{path}: camera {cam} has no ground truth in {truth_path}")
            T = np.array(c["T_world_cam"], float)
            Tt = T_true[cam]
            e = np.r_[T[:3, 3] - Tt[:3, 3], rotation_vector(T[:3, :3] @ Tt[:3, :3].T)]
            errors.setdefault(cam, []).append(e)
            covariances.setdefault(cam, []).append(np.array(c["covariance"], float))
            if backend == "smoother" and "intrinsics" in c:
                ipath = os.path.join(run, backend, c["intrinsics"])
                try:
                    with open(ipath) as f:
                        text = f.read()
                except OSError as err:
                    fail(f"{ipath}: {err}")
                K = opencv_matrix(text, "camera_matrix", ipath)
                d = opencv_matrix(text, "distortion_coefficients", ipath)
                sd = opencv_matrix(text, "intrinsics_std", ipath)
                est = np.r_[K[0], K[4], K[2], K[5], d[:4]]
                intrinsics_z.setdefault(cam, []).append((est - K_true[cam][:8]) / sd[:8])

    print(f"{backend}, {len(argv) - 2} runs")
    print(f"{'cam':>3} {'runs':>4} | {'dy/dpsi':>8} {'dx/dpsi':>8} {'P: dy':>6} {'dx':>5} "
          f"{'x: psi^2':>15} "
          f"{'y: psi^2':>15} | {'NEES own':>8} {'mean P':>7} | {'var x':>5} {'var y':>5}")
    for cam in sorted(errors):
        E = np.array(errors[cam])
        P = np.array(covariances[cam])
        n = len(E)
        psi = E[:, 5]
        X = np.c_[np.ones(n), psi, psi**2]
        fits = []
        for axis in (0, 1):
            coef, *_ = np.linalg.lstsq(X, E[:, axis], rcond=None)
            resid = E[:, axis] - X @ coef
            cov = np.linalg.inv(X.T @ X) * resid.var(ddof=3)
            fits.append((coef, np.sqrt(np.diag(cov))))
        P_mean = P.mean(0)
        own = np.mean([e @ np.linalg.solve(p, e) for e, p in zip(E, P)])
        mean = np.mean([e @ np.linalg.solve(P_mean, e) for e in E])
        var = E[:, :2].var(0, ddof=1) / np.diag(P_mean)[:2]
        (cx, sx), (cy, sy) = fits
        slope_y, slope_x = P_mean[1, 5] / P_mean[5, 5], P_mean[0, 5] / P_mean[5, 5]
        print(f"{cam:>3} {n:>4} | {cy[1]:>8.1f} {cx[1]:>8.1f} {slope_y:>6.1f} {slope_x:>5.1f} "
              f"{cx[2]:>7.1f} ± {sx[2]:<5.1f} "
              f"{cy[2]:>7.1f} ± {sy[2]:<5.1f} | {own:>8.2f} {mean:>7.2f} | {var[0]:>5.2f} "
              f"{var[1]:>5.2f}")
    if intrinsics_z:
        Z = np.concatenate([np.array(z) for z in intrinsics_z.values()])
        names = ["fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2"]
        print("intrinsics z^2 (1 if the reported sigma is right): " +
              " ".join(f"{a} {b:.2f}" for a, b in zip(names, (Z**2).mean(0))))


if __name__ == "__main__":
    main(sys.argv)
