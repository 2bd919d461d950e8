
name: office
seed: 1                          # default run seed: drives odometry and pixel noise only
target: target_paper.yaml

odometry_noise:
  k_d: 4.0e-4                    # m^2 per m driven      (2 cm after 1 m)
  k_r: 7.76e-4                   # rad^2 per rad turned  (2 deg after 90 deg)
  k_drift: 3.05e-4               # rad^2 per m driven    (1 deg of heading after 1 m)

observation:
  pixel_sigma: 0.3               # corner noise, px
  max_view_angle_deg: 70         # panel normal vs. the ray to the camera
  image_margin_px: 5             # corners this far inside the image border
  min_tag_side_px: 15            # sqrt(projected tag area): below this a tag does not decode
  min_tags: 4                    # an image is taken when at least this many tags are visible
  every_n_steps: 1               # after calibration: an image every n steps while visible ...
  max_per_pass: 10               # ... and at most this many per pass through the view

motion:
  step_length_m: 0.1             # rotate-then-translate steps of at most 10 cm
  speed_mps: 0.3
  turn_rate_deg_s: 30
  image_interval_s: 0.25         # between images taken while standing still

calibration:
  manoeuvre: rotation            # stationary | one_panel_translation | multi_panel_translation
  images: 30
  images_per_stop: 4             # rotation: images at each 90 deg stop that shows two panels
  min_tags_per_panel: 4          # a panel counts as seen with at least this many tags

world:
  type: waypoints

camera_defaults:
  resolution: [640, 480]
  intrinsics: [790, 790, 319.5, 239.5]       # fx, fy, cx, cy (px)
  distortion: [-0.05, 0.02, 0.0, 0.0, 0.0]   # k1, k2, p1, p2, k3 (OpenCV order)

cameras:
  - id: 0                        # rectangle, north side (robot drives west)
    position: [6.0, 9.5, 2.1]
    look_at: [6.0, 8.0, 0.49]
    intrinsics: [786.0, 788.5, 322.1, 236.4]
    distortion: [-0.062, 0.031, 0.0004, -0.0003, 0.0]
  - id: 1                        # rectangle, west side (robot drives south)
    position: [-1.4, 4.0, 2.2]
    look_at: [0.0, 4.0, 0.49]
    intrinsics: [795.3, 794.1, 316.8, 242.9]
    distortion: [-0.041, 0.012, -0.0006, 0.0002, 0.0]
  - id: 2                        # rectangle, south side, on an inner wall (robot drives east)
    position: [7.0, 1.4, 2.0]
    look_at: [7.0, 0.0, 0.49]
    intrinsics: [781.7, 783.0, 324.5, 238.0]
    distortion: [-0.083, 0.045, 0.0002, 0.0007, 0.0]
  - id: 3                        # hallway, north wall (driven east, then west)
    position: [24.5, 5.4, 2.0]
    look_at: [24.5, 4.0, 0.49]
    intrinsics: [799.2, 797.6, 318.3, 235.1]
    distortion: [-0.024, -0.008, -0.0002, -0.0005, 0.0]
  - id: 4                        # triangle, north-west side
    position: [40.58, 7.80, 2.1]
    look_at: [41.33, 6.50, 0.49]
    intrinsics: [790.8, 792.2, 321.0, 244.6]
    distortion: [-0.057, 0.026, 0.0005, 0.0001, 0.0]
  - id: 5                        # triangle, east side, inside the triangle
    position: [44.2, 4.0, 2.2]
    look_at: [45.66, 4.0, 0.49]
    intrinsics: [784.4, 785.9, 315.2, 240.7]
    distortion: [-0.071, 0.038, -0.0003, 0.0004, 0.0]
  - id: 6                        # triangle, south-west side
    position: [40.58, 0.20, 2.1]
    look_at: [41.33, 1.50, 0.49]
    intrinsics: [793.9, 791.4, 325.7, 233.8]
    distortion: [-0.035, 0.017, 0.0001, -0.0006, 0.0]

start: [12.0, 4.0, 90.0]         # x, y, heading (deg)
route:
  laps: 3
  waypoints:                     # one lap, 120 m: rectangle counter-clockwise, hallway east,
    - [12.0, 8.0]                # triangle, hallway west
    - [0.0, 8.0]
    - [0.0, 0.0]
    - [12.0, 0.0]
    - [12.0, 4.0]
    - [37.0, 4.0]
    - [45.66, 9.0]
    - [45.66, -1.0]
    - [37.0, 4.0]
    - [12.0, 4.0]
