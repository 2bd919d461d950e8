# Ground truth of every camera (camnet dataset v1). T_world_cam maps camera
# coordinates (OpenCV: x right, y down, z forward) to world coordinates, 4x4 row-major.
# intrinsics: [fx, fy, cx, cy] px; distortion_coeffs: [k1, k2, p1, p2, k3] (OpenCV).
cameras:
  - cam: 0
    T_world_cam:
      - [-1, 0, 0, 0]
      - [0, 0.7708257354521129, -0.637046062357118, 1]
      - [0, -0.637046062357118, -0.7708257354521129, 1.7]
      - [0, 0, 0, 1]
    resolution: [640, 480]
    camera_model: pinhole
    intrinsics: [790, 790, 319.5, 239.5]
    distortion_model: radtan
    distortion_coeffs: [-0.05, 0.02, 0, 0, 0]
