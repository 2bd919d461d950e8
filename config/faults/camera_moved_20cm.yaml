# Faults for `camnet experiment faults --faults` (docs/reliability.md): office camera 2 is
# bumped 20 cm sideways (along its wall) at 800 s, between its calibration pass (~280 s) and
# its second pass (~1020 s).
camera_moves:
  - {cam: 2, t_s: 800, translation_m: [0.2, 0.0, 0.0], rotation_deg: [0, 0, 0]}
