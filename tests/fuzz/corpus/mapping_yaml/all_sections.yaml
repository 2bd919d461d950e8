pipeline:
  detection_source: images
  detection_workers: 2
  calibration_images: 20
  min_calibration_points: 40
  calibration_retry_images: 40
  max_calibration_attempts: 3
  intrinsics_in_measurement_covariance: false
  delayed_camera_placement: false
  max_detection_odometry_gap_ns: 5000000
detector: {quad_decimate: 1.0, nthreads: 1, refine_edges: true}
calibration: {free_distortion: [k1, k2], huber_scale_px: 1.0, min_points_per_view: 8, max_iterations: 50}
pose_estimate: {min_points: 8, max_rms_px: 1.5, huber_scale_px: 1.0, max_iterations: 50}
ekf: {gate_chi2: 1.0e12, shared_error: per_measurement, first_estimate_jacobians: false, min_cos_pitch: 0.1}
smoother:
  alternative_starts: true
  keyframe_distance_m: 0.5
  keyframe_angle_rad: 0.3
  corner_loss: huber
  corner_loss_scale_px: 1.0
  max_iterations: 100
  num_threads: 1
  compute_covariance: true
