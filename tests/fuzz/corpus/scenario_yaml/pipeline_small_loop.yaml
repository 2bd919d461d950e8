
name: small_loop
seed: 1
target: target_paper.yaml

odometry_noise: {k_d: 4.0e-4, k_r: 7.76e-5, k_drift: 3.05e-5}
observation: {pixel_sigma: 0.3}
calibration: {manoeuvre: rotation, images: 30}

world:
  type: waypoints

camera_defaults:
  resolution: [640, 480]
  intrinsics: [790, 790, 319.5, 239.5]
  distortion: [-0.05, 0.02, 0.0, 0.0, 0.0]

cameras:
  - id: 0                        # north side (robot drives west)
    position: [4.0, 5.5, 2.1]
    look_at: [4.0, 4.0, 0.49]
    intrinsics: [786.0, 788.5, 322.1, 236.4]
  - id: 1                        # west side (robot drives south)
    position: [-1.4, 2.0, 2.2]
    look_at: [0.0, 2.0, 0.49]
  - id: 2                        # south side (robot drives east)
    position: [4.0, -1.4, 2.0]
    look_at: [4.0, 0.0, 0.49]
    distortion: [-0.083, 0.045, 0.0002, 0.0007, 0.0]

start: [8.0, 2.0, 90.0]
route:
  laps: 2
  waypoints:
    - [8.0, 4.0]
    - [0.0, 4.0]
    - [0.0, 0.0]
    - [8.0, 0.0]
    - [8.0, 2.0]
