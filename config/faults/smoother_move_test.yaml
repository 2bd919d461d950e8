# A mapping config (`--config`) that switches the smoother's moved-camera test on
# (docs/reliability.md, "A moved camera"): every pass of a camera gets its own pose in one
# solve, a change-point test on them with their joint covariance decides which cameras moved,
# at a false-alarm rate of 1e-3 per run over every camera and candidate split.
smoother:
  move_test: true
  move_pass_gap_s: 30
  move_false_alarm_rate: 0.001
