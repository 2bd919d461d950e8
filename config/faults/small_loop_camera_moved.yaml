# Faults for `camnet experiment faults --scenario tests/pipeline/small_loop.yaml --faults`
# (docs/reliability.md): camera 1 is bumped 20 cm sideways (along its wall) at 250 s, between
# its calibration pass (~116 s) and its second pass (~359 s).
camera_moves:
  - {cam: 1, t_s: 250, translation_m: [0.0, 0.2, 0.0], rotation_deg: [0, 0, 0]}
