# The paper's EKF treatment of the calibration, for comparisons: each camera placed when its
# calibration finishes (no cloned pose) and the calibration's error treated as independent noise
# in every detection. `camnet experiment compare --config config/paper_ekf.yaml` gives the
# "paper's filter" rows of docs/filter_vs_smoother.md.
pipeline:
  delayed_camera_placement: false
ekf:
  shared_error: per_measurement
