#pragma once
// Reading DetectorOptions from YAML. A detector config file holds one
// `detector:` mapping; every key is optional (missing ones keep the defaults of
// detector_options.h), unknown keys and out-of-range values are errors:
//
//   detector:
//     family: tag36h11
//     quad_decimate: 1.0        # 1 = full resolution: safer for small tags
//     quad_sigma: 0.0
//     refine_edges: true
//     subpixel_edges: true      # camnet's re-measured edges (false: libapriltag's corners)
//     decode_sharpening: 0.25
//     nthreads: 1
//     max_hamming: 2
//     min_decision_margin: 0.0

#include <filesystem>
#include <string>

#include "camnet/detection/detector_options.h"

namespace camnet {

class ConfigNode;

// Parses the `detector:` mapping itself (not the document holding it). Throws
// ConfigError "file:line:col: ..." for an unknown key, a value of the wrong
// type, or one DetectorOptions::Validate rejects.
DetectorOptions ParseDetectorOptions(const ConfigNode& detector_node);

// Loads a YAML file whose top level has a `detector:` mapping (other top-level
// keys are left for other readers). Throws ConfigError.
DetectorOptions LoadDetectorOptions(const std::filesystem::path& yaml_path);

// Same, from YAML text; `source_name` stands in for the file name in messages.
DetectorOptions LoadDetectorOptionsFromString(const std::string& yaml_text,
                                              const std::string& source_name);

}  // namespace camnet
