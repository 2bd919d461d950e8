# AprilTag detector settings for camnet's own images. Full resolution
# (quad_decimate 1) because the target's markers are only 15-25 px wide at the
# paper's 1.5-2.5 m range: the library default (2) misses about 70 % of them
# in the office renders (see docs and `camnet detect`).
detector:
  family: tag36h11
  quad_decimate: 1
  refine_edges: true
  # camnet re-measures every edge after libapriltag: its refine_edges makes small
  # and foreshortened tags too large (docs/calibration.md, "Rendered images").
  subpixel_edges: true
