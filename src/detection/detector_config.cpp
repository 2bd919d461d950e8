#include "camnet/detection/detector_config.h"

#include <stdexcept>

#include "camnet/config/config_node.h"

namespace camnet {
namespace {

// Reads one optional field into `options` and validates right away. The
// defaults are valid and every earlier field has passed, so a failure here is
// this field's: the error points at its value's file:line:col.
template <typename T>
void ReadField(const ConfigNode& node, const char* key, T DetectorOptions::*field,
               DetectorOptions& options) {
  const auto child = node.Optional(key);
  if (!child) return;
  options.*field = child->As<T>();
  try {
    options.Validate();
  } catch (const std::invalid_argument& e) {
    child->Fail(e.what());
  }
}

}  // namespace

DetectorOptions ParseDetectorOptions(const ConfigNode& node) {
  node.ExpectMap();
  node.ExpectKeys({"family", "quad_decimate", "quad_sigma", "refine_edges", "subpixel_edges",
                   "decode_sharpening", "nthreads", "max_hamming", "min_decision_margin"});
  DetectorOptions options;
  ReadField(node, "family", &DetectorOptions::family, options);
  ReadField(node, "quad_decimate", &DetectorOptions::quad_decimate, options);
  ReadField(node, "quad_sigma", &DetectorOptions::quad_sigma, options);
  ReadField(node, "refine_edges", &DetectorOptions::refine_edges, options);
  ReadField(node, "subpixel_edges", &DetectorOptions::subpixel_edges, options);
  ReadField(node, "decode_sharpening", &DetectorOptions::decode_sharpening, options);
  ReadField(node, "nthreads", &DetectorOptions::nthreads, options);
  ReadField(node, "max_hamming", &DetectorOptions::max_hamming, options);
  ReadField(node, "min_decision_margin", &DetectorOptions::min_decision_margin, options);
  return options;
}

DetectorOptions LoadDetectorOptions(const std::filesystem::path& yaml_path) {
  const ConfigNode root = ConfigNode::LoadFile(yaml_path);
  root.ExpectMap();
  return ParseDetectorOptions(root["detector"]);
}

DetectorOptions LoadDetectorOptionsFromString(const std::string& yaml_text,
                                              const std::string& source_name) {
  const ConfigNode root = ConfigNode::LoadString(yaml_text, source_name);
  root.ExpectMap();
  return ParseDetectorOptions(root["detector"]);
}

}  // namespace camnet
