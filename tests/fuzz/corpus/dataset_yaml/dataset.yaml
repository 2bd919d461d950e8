# camnet dataset, format version 1 (see include/camnet/io/dataset.h).
version: 1
name: "fuzz_seed"
target: target.yaml
# Robot pose (x m, y m, theta rad) at the first odometry time; fixes the world frame.
initial_pose: [0, 0, 0]
# Odometry noise the data was made with: variances per metre / per radian.
odometry_noise: {k_d: 4e-04, k_r: 0.000776, k_drift: 0.000305}
pixel_sigma: 0.3  # corner noise of the detections, px
# Row counts of every file, so a truncated file is an error.
contents:
  odometry_records: 7
  cameras:
    - {id: 0, images: 2}
  detection_rows: 8
  groundtruth: {robot_poses: 7, cameras: 1}
# Local calibration manoeuvres: each camera's images inside its segment are its
# calibration set.
calibration:
  - {cam: 0, manoeuvre: "rotation", t_begin_ns: 1333333333, t_end_ns: 11258111294}
