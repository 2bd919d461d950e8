# Faults for `camnet experiment faults --faults` (docs/reliability.md): 5 % of the tags that
# calibrated cameras report are outliers, half with a wrong id, half with their corners
# displaced by 30 px.
wrong_tag_id_fraction: 0.025
corrupted_corner_fraction: 0.025
corner_displacement_px: 30
