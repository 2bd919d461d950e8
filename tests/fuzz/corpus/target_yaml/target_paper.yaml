# The rigid target of Rekleitis, Meger & Dudek (2006), with AprilTags.
#
# Three vertical plates meet on one vertical axis, 100, 120 and 140 degrees
# apart (a "Y" seen from above). Both faces of each plate carry a letter-size
# panel (portrait) with a 3x3 grid of tag36h11 tags: 6 panels, 54 tags.
#
# Frames: robot x forward, y left, z up, origin on the floor under the robot
# centre. panel<k>: origin at the panel centre, x right and y up as seen by a
# viewer facing the printed face, z out of the face. Units: metres, degrees.
#
# The compact `plates` form below expands to 2 panels per plate, in this order:
#   panel 2i   "plate<i>_ccw": the face looking toward azimuth (azimuth_i + 90)
#   panel 2i+1 "plate<i>_cw":  the face looking toward azimuth (azimuth_i - 90)
# (counter-clockwise / clockwise seen from above). Panel k holds the ids
# first_id + k*rows*cols ... in reading order (left to right, top to bottom, as
# printed). A target of any other shape uses the general `panels:` list instead
# (see include/camnet/target/target_config.h), or both together.

family: tag36h11

plates:
  axis_xy: [0.0, 0.0]             # where the common vertical axis stands in the robot frame
  azimuths_deg: [0.0, 100.0, 220.0]  # direction of each plate from the axis (0 = +x, 90 = +y)
  thickness: 0.006                # plate thickness: the two faces of a plate are this far apart
  inner_gap: 0.012                # axis to each panel's inner edge: room for the other plates
  bottom_z: 0.35                  # panel bottom edge above the floor
  panel_size: [0.2159, 0.2794]    # width (radial), height: US letter, portrait
  first_id: 0
  grid:
    rows: 3
    cols: 3
    tag_size: 0.055               # black square side (AprilTag tag_size)
    gap: 0.015                    # between neighbouring black squares
