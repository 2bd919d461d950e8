#pragma once
// Loading a TargetModel from YAML. The format (config/target_paper.yaml is the
// annotated example):
//
//   family: tag36h11
//   panels:                       # any number of planar panels ...
//     - name: front
//       size: [0.2159, 0.2794]    # width (panel x), height (panel y), metres
//       pose:                     # T_robot_panel
//         xyz: [0.2, 0.0, 0.5]    # panel centre in the robot frame, metres
//         facing_yaw_deg: 0       # a vertical panel whose face looks toward this
//                                 # azimuth (0 = +x forward, 90 = +y left); or
//         # rpy_deg: [r, p, y]    # any orientation, R = Rz(y) Ry(p) Rx(r)
//       tags:                     # an explicit list ...
//         - {id: 0, center: [0.0, 0.0], size: 0.055}
//       # tags: {grid: {rows: 3, cols: 3, tag_size: 0.055, gap: 0.015, first_id: 0}}
//   plates:                       # ... and/or the compact form for vertical plates
//     azimuths_deg: [0, 100, 220] # that meet on one vertical axis (see the example);
//     ...                         # their panels come first, then the `panels` list
//
// Grid ids run in reading order (left to right, then top to bottom as printed)
// from first_id; `gap` is the distance between neighbouring black squares.
// Tags must fit on their panel with their white quiet border (one module wide).
//
// Every key is checked: unknown or missing keys, wrong types, duplicate ids, a
// tag outside its panel, overlapping panels or an unsupported family throw
// ConfigError "file:line:col: key: what is wrong".

#include <filesystem>
#include <string>

#include "camnet/target/target_model.h"

namespace camnet {

// Throws ConfigError (camnet/config/config_node.h) for any problem in the file.
TargetModel LoadTarget(const std::filesystem::path& yaml_path);

// Same, from YAML text; `source_name` stands in for the file name in messages.
TargetModel LoadTargetFromString(const std::string& yaml_text, const std::string& source_name);

}  // namespace camnet
