name: lab
target: target_paper.yaml
initial_pose: [1, 2, 0.5]
odometry_noise: {k_d: 1.0e-4, k_r: 2.0e-4, k_drift: 3.0e-4}
pixel_sigma: 0.5
image_size: [640, 480]
cameras:
  - {cam: 3, image_size: [1280, 720]}
