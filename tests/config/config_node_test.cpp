// ConfigNode turns every malformed-input case into "file:line:column: what is wrong".

#include "camnet/config/config_node.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace camnet {
namespace {

using ::testing::HasSubstr;

// Returns the ConfigError message thrown by `fn`, or "" if nothing was thrown.
template <typename Fn>
std::string ErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kGood =
    "name: office\n"       // line 1
    "seed: 42\n"           // line 2
    "noise:\n"             // line 3
    "  sigma_px: 0.3\n"    // line 4
    "  enabled: true\n"    // line 5
    "size: [640, 480]\n";  // line 6

TEST(ConfigNode, ReadsTypedValuesFromAWellFormedDocument) {
  const ConfigNode root = ConfigNode::LoadString(kGood, "good.yaml");
  EXPECT_EQ(root.Get<std::string>("name"), "office");
  EXPECT_EQ(root.Get<int>("seed"), 42);
  EXPECT_DOUBLE_EQ(root["noise"].Get<double>("sigma_px"), 0.3);
  EXPECT_TRUE(root["noise"].Get<bool>("enabled"));
  EXPECT_EQ(root.GetNumbers("size", 2), (std::vector<double>{640, 480}));
  EXPECT_EQ(root.Get<double>("absent", 7.5), 7.5);
  EXPECT_NO_THROW(root.ExpectKeys({"name", "seed", "noise", "size"}));
  EXPECT_EQ(root["noise"].Path(), "noise");
}

TEST(ConfigNode, MissingKeyNamesTheKeyAndTheParentsLine) {
  const ConfigNode root = ConfigNode::LoadString(kGood, "good.yaml");
  const std::string msg = ErrorOf([&] { root["noise"].Get<double>("sigma_deg"); });
  EXPECT_THAT(msg, HasSubstr("good.yaml:4:"));  // the 'noise' mapping starts on line 4
  EXPECT_THAT(msg, HasSubstr("missing key 'sigma_deg'"));
}

TEST(ConfigNode, WrongTypeSaysWhatWasExpectedAndWhere) {
  const ConfigNode root = ConfigNode::LoadString(kGood, "good.yaml");
  EXPECT_THAT(ErrorOf([&] { root.Get<int>("name"); }),
              HasSubstr("good.yaml:1:7: name: expected an integer, got 'office'"));
  EXPECT_THAT(ErrorOf([&] { root.Get<double>("noise"); }), HasSubstr("good.yaml:4:"));
  EXPECT_THAT(ErrorOf([&] { root.Get<double>("noise"); }), HasSubstr("expected a number"));
  EXPECT_THAT(ErrorOf([&] { root.GetNumbers("size", 3); }),
              HasSubstr("size: expected 3 numbers, got 2"));
}

TEST(ConfigNode, BadNumberIsRejectedNotTruncated) {
  const ConfigNode root = ConfigNode::LoadString("a: 1.5x\nb: 12abc\nc: nan\n", "bad.yaml");
  EXPECT_THAT(ErrorOf([&] { root.Get<double>("a"); }),
              HasSubstr("bad.yaml:1:4: a: expected a number, got '1.5x'"));
  EXPECT_THAT(ErrorOf([&] { root.Get<int>("b"); }),
              HasSubstr("bad.yaml:2:4: b: expected an integer, got '12abc'"));
  EXPECT_THAT(ErrorOf([&] { root.Get<double>("c"); }), HasSubstr("bad.yaml:3:4:"));
}

TEST(ConfigNode, IntegerOutOfRangeIsAnError) {
  const ConfigNode root = ConfigNode::LoadString("n: 99999999999\n", "big.yaml");
  EXPECT_THAT(ErrorOf([&] { root.Get<int>("n"); }),
              HasSubstr("big.yaml:1:4: n: integer out of range"));
  EXPECT_EQ(root.Get<std::int64_t>("n"), 99999999999LL);
}

TEST(ConfigNode, UnknownKeyIsAnErrorAtItsOwnLine) {
  const ConfigNode root = ConfigNode::LoadString(kGood, "good.yaml");
  const std::string msg = ErrorOf([&] { root["noise"].ExpectKeys({"sigma_px"}); });
  EXPECT_THAT(msg, HasSubstr("good.yaml:5:3: noise: unknown key 'enabled'"));
  EXPECT_THAT(msg, HasSubstr("expected one of: sigma_px"));
}

TEST(ConfigNode, SyntaxErrorCarriesTheLine) {
  const std::string msg =
      ErrorOf([] { ConfigNode::LoadString("a: 1\nb: [1, 2\nc: 3\n", "syntax.yaml"); });
  EXPECT_THAT(msg, HasSubstr("syntax.yaml:"));
  EXPECT_THAT(msg, HasSubstr("YAML syntax error"));
}

TEST(ConfigNode, SequenceAccessChecksShapeAndRange) {
  const ConfigNode root = ConfigNode::LoadString("list: [1, 2]\nmap: {a: 1}\n", "seq.yaml");
  EXPECT_EQ(root["list"].size(), 2u);
  EXPECT_EQ(root["list"].at(1).As<int>(), 2);
  EXPECT_EQ(root["list"].at(1).Path(), "list[1]");
  EXPECT_THAT(ErrorOf([&] { root["list"].at(2); }), HasSubstr("index 2 out of range"));
  EXPECT_THAT(ErrorOf([&] { root["map"].size(); }),
              HasSubstr("seq.yaml:2:6: map: expected a sequence"));
}

TEST(ConfigNode, MissingOrEmptyFileIsAClearError) {
  EXPECT_THAT(ErrorOf([] { ConfigNode::LoadFile("/nonexistent/dir/x.yaml"); }),
              HasSubstr("/nonexistent/dir/x.yaml: cannot open file"));
  const auto path = std::filesystem::temp_directory_path() / "camnet_empty_config.yaml";
  std::ofstream(path) << "";
  EXPECT_THAT(ErrorOf([&] { ConfigNode::LoadFile(path); }), HasSubstr("empty document"));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace camnet
