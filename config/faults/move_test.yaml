# A mapping config (`--config`) that switches the moved-camera test on (docs/reliability.md):
# a camera is declared moved when 6 of its latest 10 innovations were gated out.
pipeline:
  move_window: 10
  move_min_gated: 6
