name: fuzz_seed
seed: 7
target: target_paper.yaml
observation: {pixel_sigma: 0.3}
calibration: {manoeuvre: rotation, images: 2}
world:
  type: waypoints
camera_defaults:
  resolution: [640, 480]
  intrinsics: [790, 790, 319.5, 239.5]
  distortion: [-0.05, 0.02, 0.0, 0.0, 0.0]
cameras:
  - id: 0
    position: [0.0, 1.0, 1.7]
    look_at: [0.0, 0.0, 0.49]
start: [0.0, 0.0, 0.0]
route:
  laps: 1
  waypoints:
    - [0.1, 0.0]
