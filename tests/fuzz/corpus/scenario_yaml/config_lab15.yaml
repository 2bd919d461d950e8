
name: lab15
seed: 1
target: target_paper.yaml

odometry_noise:                  # the office's (placeholders: docs/design.md, "Models")
  k_d: 4.0e-4                    # m^2 per m driven      (2 cm after 1 m)
  k_r: 7.76e-4                   # rad^2 per rad turned  (2 deg after 90 deg)
  k_drift: 3.05e-4               # rad^2 per m driven    (1 deg of heading after 1 m)

observation:
  pixel_sigma: 0.3
  max_view_angle_deg: 70
  image_margin_px: 5
  min_tag_side_px: 15
  min_tags: 4
  every_n_steps: 1
  max_per_pass: 10

motion:
  step_length_m: 0.1
  speed_mps: 0.3
  turn_rate_deg_s: 30
  image_interval_s: 0.25

calibration:
  manoeuvre: rotation
  images: 30
  images_per_stop: 4
  min_tags_per_panel: 4

world:
  type: waypoints

camera_defaults:
  resolution: [640, 480]
  intrinsics: [790, 790, 319.5, 239.5]
  distortion: [-0.05, 0.02, 0.0, 0.0, 0.0]

cameras:
  - id: 0                        # south wall (robot drives east)
    position: [2.0, -1.5, 2.1]
    look_at: [2.0, 0.0, 0.49]
    intrinsics: [786.0, 788.5, 322.1, 236.4]
    distortion: [-0.062, 0.031, 0.0004, -0.0003, 0.0]
  - id: 1                        # east wall (robot drives north)
    position: [5.5, 1.25, 2.1]
    look_at: [4.0, 1.25, 0.49]
    intrinsics: [795.3, 794.1, 316.8, 242.9]
    distortion: [-0.041, 0.012, -0.0006, 0.0002, 0.0]
  - id: 2                        # north wall (robot drives west)
    position: [2.0, 4.0, 2.0]
    look_at: [2.0, 2.5, 0.49]
    intrinsics: [781.7, 783.0, 324.5, 238.0]
    distortion: [-0.083, 0.045, 0.0002, 0.0007, 0.0]
  - id: 3                        # west wall (robot drives south)
    position: [-1.5, 1.25, 2.1]
    look_at: [0.0, 1.25, 0.49]
    intrinsics: [799.2, 797.6, 318.3, 235.1]
    distortion: [-0.024, -0.008, -0.0002, -0.0005, 0.0]

start: [0.0, 0.0, 0.0]           # x, y, heading (deg)
route:
  laps: 1
  waypoints:
    - [4.0, 0.0]
    - [4.0, 2.5]
    - [0.0, 2.5]
    - [0.0, 0.0]
    - [2.5, 0.0]
