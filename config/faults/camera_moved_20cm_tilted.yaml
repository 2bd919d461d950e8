# Faults for `camnet experiment faults --faults` (docs/reliability.md): office camera 2 is
# bumped 20 cm sideways (along its wall, world x) at 800 s and tilted by 1 degree about its own
# x axis (rotation_deg is in the camera's frame), between its calibration pass (~280 s) and its
# second pass (~1020 s). The tilt, unlike the sideways shift, does not look like the robot's
# odometry error.
camera_moves:
  - {cam: 2, t_s: 800, translation_m: [0.2, 0.0, 0.0], rotation_deg: [1, 0, 0]}
