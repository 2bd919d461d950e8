// DetectorOptions: defaults are libapriltag's own, Validate rejects each bad
// field, and the `detector:` YAML mapping is read and checked with file:line.

#include <apriltag/apriltag.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include "camnet/config/config_node.h"
#include "camnet/detection/detector_config.h"
#include "camnet/detection/detector_options.h"

namespace camnet {
namespace {

TEST(DetectorOptions, DefaultsAreLibapriltagDefaults) {
  apriltag_detector_t* td = apriltag_detector_create();
  const DetectorOptions options;
  EXPECT_EQ(options.nthreads, td->nthreads);
  EXPECT_EQ(static_cast<float>(options.quad_decimate), td->quad_decimate);
  EXPECT_EQ(static_cast<float>(options.quad_sigma), td->quad_sigma);
  EXPECT_EQ(options.refine_edges, td->refine_edges);
  EXPECT_EQ(options.decode_sharpening, td->decode_sharpening);
  apriltag_detector_destroy(td);
  // apriltag_detector_add_family corrects 2 bits; no margin filter upstream.
  EXPECT_EQ(options.max_hamming, 2);
  EXPECT_EQ(options.min_decision_margin, 0.0);
  EXPECT_EQ(options.family, "tag36h11");
  EXPECT_NO_THROW(options.Validate());
}

TEST(DetectorOptions, ValidateAcceptsEveryShippedFamily) {
  for (const char* family :
       {"tag36h11", "tag36h10", "tag25h9", "tag16h5", "tagStandard41h12", "tagStandard52h13",
        "tagCircle21h7", "tagCircle49h12", "tagCustom48h12"}) {
    DetectorOptions options;
    options.family = family;
    EXPECT_NO_THROW(options.Validate()) << family;
    EXPECT_NE(SupportedDetectorFamilies().find(family), std::string::npos) << family;
  }
}

// Each case breaks one field; the message must name that field.
TEST(DetectorOptions, ValidateRejectsEachBadField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    void (*apply)(DetectorOptions&, double, double);
  };
  const Case cases[] = {
      {"family", [](DetectorOptions& o, double, double) { o.family = "tag36h12"; }},
      {"family", [](DetectorOptions& o, double, double) { o.family = ""; }},
      {"quad_decimate", [](DetectorOptions& o, double, double) { o.quad_decimate = 0.5; }},
      {"quad_decimate", [](DetectorOptions& o, double n, double) { o.quad_decimate = n; }},
      {"quad_decimate", [](DetectorOptions& o, double, double i) { o.quad_decimate = i; }},
      {"quad_sigma", [](DetectorOptions& o, double, double) { o.quad_sigma = -0.1; }},
      {"quad_sigma", [](DetectorOptions& o, double n, double) { o.quad_sigma = n; }},
      {"decode_sharpening", [](DetectorOptions& o, double, double) { o.decode_sharpening = -1; }},
      {"decode_sharpening", [](DetectorOptions& o, double, double i) { o.decode_sharpening = i; }},
      {"nthreads", [](DetectorOptions& o, double, double) { o.nthreads = 0; }},
      {"max_hamming", [](DetectorOptions& o, double, double) { o.max_hamming = -1; }},
      {"max_hamming", [](DetectorOptions& o, double, double) { o.max_hamming = 3; }},
      {"min_decision_margin",
       [](DetectorOptions& o, double, double) { o.min_decision_margin = -5; }},
      {"min_decision_margin",
       [](DetectorOptions& o, double n, double) { o.min_decision_margin = n; }},
  };
  for (const Case& c : cases) {
    DetectorOptions options;
    c.apply(options, nan, inf);
    try {
      options.Validate();
      ADD_FAILURE() << "accepted a bad " << c.field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
    }
  }
}

TEST(DetectorConfig, ReadsEveryKey) {
  const DetectorOptions options = LoadDetectorOptionsFromString(
      "detector:\n"
      "  family: tag25h9\n"
      "  quad_decimate: 1.5\n"
      "  quad_sigma: 0.8\n"
      "  refine_edges: false\n"
      "  subpixel_edges: false\n"
      "  decode_sharpening: 0.5\n"
      "  nthreads: 3\n"
      "  max_hamming: 1\n"
      "  min_decision_margin: 20\n",
      "detector.yaml");
  EXPECT_EQ(options.family, "tag25h9");
  EXPECT_EQ(options.quad_decimate, 1.5);
  EXPECT_EQ(options.quad_sigma, 0.8);
  EXPECT_FALSE(options.refine_edges);
  EXPECT_FALSE(options.subpixel_edges);
  EXPECT_EQ(options.decode_sharpening, 0.5);
  EXPECT_EQ(options.nthreads, 3);
  EXPECT_EQ(options.max_hamming, 1);
  EXPECT_EQ(options.min_decision_margin, 20.0);
}

TEST(DetectorConfig, MissingKeysKeepDefaultsAndOtherSectionsAreIgnored) {
  const DetectorOptions options = LoadDetectorOptionsFromString(
      "scenario: {name: office}\n"
      "detector:\n"
      "  quad_decimate: 1\n",
      "mixed.yaml");
  const DetectorOptions defaults;
  EXPECT_EQ(options.quad_decimate, 1.0);
  EXPECT_EQ(options.family, defaults.family);
  EXPECT_EQ(options.quad_sigma, defaults.quad_sigma);
  EXPECT_EQ(options.refine_edges, defaults.refine_edges);
  EXPECT_EQ(options.subpixel_edges, defaults.subpixel_edges);
  EXPECT_EQ(options.decode_sharpening, defaults.decode_sharpening);
  EXPECT_EQ(options.nthreads, defaults.nthreads);
  EXPECT_EQ(options.max_hamming, defaults.max_hamming);
  EXPECT_EQ(options.min_decision_margin, defaults.min_decision_margin);
}

// The error must start with "file:line:col" of the offending node and say what
// is wrong.
void ExpectConfigError(const std::string& yaml, const std::string& where, const std::string& what) {
  try {
    LoadDetectorOptionsFromString(yaml, "det.yaml");
    ADD_FAILURE() << "accepted:\n" << yaml;
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(where, 0), 0u) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

TEST(DetectorConfig, ErrorsPointAtTheOffendingValue) {
  ExpectConfigError("detector:\n  quad_decimat: 1\n", "det.yaml:2:", "quad_decimat");
  ExpectConfigError("detector:\n  refine_edges: true\n  quad_decimate: 0.25\n",
                    "det.yaml:3:", "quad_decimate");
  ExpectConfigError("detector:\n  family: tag99h1\n", "det.yaml:2:", "tag99h1");
  ExpectConfigError("detector:\n  nthreads: two\n", "det.yaml:2:", "integer");
  ExpectConfigError("detector:\n  max_hamming: 3\n", "det.yaml:2:", "max_hamming");
  ExpectConfigError("detector:\n  refine_edges: maybe\n", "det.yaml:2:", "boolean");
  ExpectConfigError("detector: [1, 2]\n", "det.yaml:1:", "mapping");
  ExpectConfigError("detectors:\n  nthreads: 1\n", "det.yaml:1:", "detector");
}

TEST(DetectorConfig, LoadsFromFile) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "camnet_detector_config_test.yaml";
  {
    std::ofstream out(file);
    out << "detector:\n  quad_decimate: 1.0\n  min_decision_margin: 35\n";
  }
  const DetectorOptions options = LoadDetectorOptions(file);
  EXPECT_EQ(options.quad_decimate, 1.0);
  EXPECT_EQ(options.min_decision_margin, 35.0);
  std::filesystem::remove(file);
  EXPECT_THROW(LoadDetectorOptions(file), ConfigError);
}

}  // namespace
}  // namespace camnet
