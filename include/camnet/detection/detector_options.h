#pragma once
// Settings of the AprilTag 3 detector behind camnet::TagDetector. The
// libapriltag fields default to the library's own (apriltag_detector_create,
// add_family), so a default TagDetector finds exactly the tags the upstream
// library does; their corners are then re-measured (subpixel_edges) unless
// that is turned off. A `detector:` mapping in YAML (detector_config.h)
// overrides any subset.

#include <string>

namespace camnet {

struct DetectorOptions {
  // Tag family to decode: one libapriltag ships (tag36h11, tag36h10, tag25h9,
  // tag16h5, tagStandard41h12, tagStandard52h13, tagCircle21h7,
  // tagCircle49h12, tagCustom48h12). The target's tags are tag36h11.
  std::string family = "tag36h11";
  // Quads are searched on an image this many times smaller (>= 1; 1 = full
  // resolution). Faster, at a cost in detection rate for small tags; the
  // payload is always decoded at full resolution. The paper's 15-30 px tags
  // need 1: on the office scenario's rendered images 2 finds 29 % of the
  // visible target tags, 1 finds 99.6 % (about 4x slower, bench_detection).
  double quad_decimate = 2.0;
  // Standard deviation (pixels, >= 0) of the Gaussian blur applied before
  // segmentation; 0 = none. Noisy images benefit from about 0.8.
  double quad_sigma = 0.0;
  // Snap quad edges to strong nearby gradients: recovers the corner accuracy
  // that decimation loses. Cheap. libapriltag 3.3 applies it at every
  // quad_decimate (its header says it is ignored at 1; the code does not), and
  // it pulls corners about 0.05-0.12 px toward the image origin (upstream
  // issue #334, fixed in 3.4.3); camnet does not correct that bias.
  bool refine_edges = true;
  // camnet's own last step (not libapriltag's): re-measure each edge of the
  // black square where the image crosses halfway between the tag's black and
  // white, on transversals placed with the quad's homography, fit a line to
  // each edge and intersect them (detection/edge_refinement.h). It removes
  // two libapriltag 3.3 biases: refine_edges' outward pull on black borders
  // under ~2.5 px wide (small or foreshortened tags come out too large,
  // +0.05 px per corner on exact renders from the near test camera, more on
  // 50-degree tilts) and its pull toward the image origin. Families with the
  // classic layout only (one-module black border in a one-module white quiet
  // zone: tag36h11, tag36h10, tag25h9, tag16h5); a tag whose edges cannot be
  // measured keeps libapriltag's corners. false = libapriltag's corners as is.
  bool subpixel_edges = true;
  // Sharpening (>= 0) of the sampled payload before decoding; helps small tags.
  double decode_sharpening = 0.25;
  // Threads libapriltag uses inside one detection (>= 1). Batch detection
  // over many images parallelizes across images instead (one detector per
  // worker), so this normally stays 1.
  int nthreads = 1;
  // Bit errors corrected when decoding, 0..2. Larger accepts more damaged tags
  // but raises the false-positive rate; libapriltag's table for 3 needs
  // prohibitive memory, so 3 is refused.
  int max_hamming = 2;
  // Detections whose decision margin (mean distance of the payload bits from
  // the decision threshold, in grey levels, >= 0) is below this are dropped.
  // 0 keeps everything libapriltag returns.
  double min_decision_margin = 0.0;

  // Throws std::invalid_argument naming the field when a value is outside its
  // range or not finite, or the family is not one libapriltag ships.
  void Validate() const;
};

// The families DetectorOptions::family accepts, comma separated (for messages).
std::string SupportedDetectorFamilies();

}  // namespace camnet
