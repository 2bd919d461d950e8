// Specification of the g2o reader/writer: the four supported elements with their field
// layouts, symmetric information from the upper triangle, vertex-less files, exact round
// trips, and a "file:line:col: what is wrong" ConfigError for every malformed input.

#include "camnet/io/g2o.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "camnet/config/config_node.h"
#include "camnet/geometry/pose2.h"
#include "test_support.h"

namespace camnet {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

PoseGraph Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseG2o(in, "graph.g2o");
}

// The ConfigError message of parsing `text` (empty if it parsed).
std::string ParseError(const std::string& text) {
  try {
    Parse(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(G2oTest, ReadsSe2VerticesAndEdges) {
  const PoseGraph graph = Parse(
      "VERTEX_SE2 0 0 0 0\n"
      "VERTEX_SE2 1 1.5 -0.5 0.25\n"
      "# a comment, then a blank line\n"
      "\n"
      "EDGE_SE2 0 1 1.4 -0.6 0.3 100 1 2 200 3 300\n");
  ASSERT_TRUE(std::holds_alternative<PoseGraph2d>(graph));
  const PoseGraph2d& g = std::get<PoseGraph2d>(graph);
  EXPECT_TRUE(g.has_vertex_estimates);
  ASSERT_EQ(g.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(g.poses.at(1).x, 1.5);
  EXPECT_DOUBLE_EQ(g.poses.at(1).y, -0.5);
  EXPECT_DOUBLE_EQ(g.poses.at(1).theta, 0.25);
  ASSERT_EQ(g.edges.size(), 1u);
  const PoseGraph2dEdge& e = g.edges[0];
  EXPECT_EQ(e.from, 0);
  EXPECT_EQ(e.to, 1);
  EXPECT_EQ(e.line, 5);
  EXPECT_DOUBLE_EQ(e.T_from_to.x, 1.4);
  EXPECT_DOUBLE_EQ(e.T_from_to.theta, 0.3);
  Mat3 expected;
  expected << 100, 1, 2,  //
      1, 200, 3,          //
      2, 3, 300;
  EXPECT_EQ(e.information, expected);
}

TEST(G2oTest, ReadsSe3VerticesAndEdgesWithTheUpperTriangleRowByRow) {
  std::ostringstream text;
  text << "VERTEX_SE3:QUAT 3 1 2 3 0 0 0 1\n"
       << "VERTEX_SE3:QUAT 7 0 0 0 0 0 0.70710678118654752 0.70710678118654752\n"
       << "EDGE_SE3:QUAT 3 7 0.5 0 0 0 0 0.38268343236508977 0.92387953251128676";
  // Upper triangle row by row: entry (r, c) = 10 r + c + 1 off the diagonal, 100 + r on it.
  for (int r = 0; r < 6; ++r)
    for (int c = r; c < 6; ++c) text << ' ' << (r == c ? 100 + r : 10 * r + c + 1);
  text << "\n";
  const PoseGraph graph = Parse(text.str());
  ASSERT_TRUE(std::holds_alternative<PoseGraph3d>(graph));
  const PoseGraph3d& g = std::get<PoseGraph3d>(graph);
  ASSERT_EQ(g.poses.size(), 2u);
  EXPECT_LT((g.poses.at(3).translation() - Vec3(1, 2, 3)).norm(), 1e-15);
  EXPECT_LT((g.poses.at(7).linear() -
             Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()).toRotationMatrix())
                .norm(),
            1e-15);
  ASSERT_EQ(g.edges.size(), 1u);
  const PoseGraph3dEdge& e = g.edges[0];
  EXPECT_LT((e.T_from_to.linear() -
             Eigen::AngleAxisd(std::numbers::pi / 4, Vec3::UnitZ()).toRotationMatrix())
                .norm(),
            1e-15);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      const int lo = std::min(r, c), hi = std::max(r, c);
      EXPECT_EQ(e.information(r, c), lo == hi ? 100 + lo : 10 * lo + hi + 1) << r << "," << c;
    }
  }
}

TEST(G2oTest, FileWithoutVerticesTakesThemFromTheEdges) {
  // manhattan.g2o and CSAIL.g2o have EDGE lines only.
  const PoseGraph graph = Parse(
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n"
      "EDGE_SE2 1 2 1 0 0 1 0 0 1 0 1\n"
      "EDGE_SE2 2 0 -2 0 0 1 0 0 1 0 1\n");
  const PoseGraph2d& g = std::get<PoseGraph2d>(graph);
  EXPECT_FALSE(g.has_vertex_estimates);
  ASSERT_EQ(g.poses.size(), 3u);
  for (const auto& [id, p] : g.poses) {
    EXPECT_EQ(p.x, 0.0) << id;
    EXPECT_EQ(p.theta, 0.0) << id;
  }
}

TEST(G2oTest, ReadsFixLines) {
  const PoseGraph graph = Parse(
      "VERTEX_SE2 0 0 0 0\n"
      "VERTEX_SE2 1 1 0 0\n"
      "FIX 1 0\n"
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n");
  EXPECT_EQ(std::get<PoseGraph2d>(graph).fixed, (std::set<int>{0, 1}));
}

TEST(G2oTest, RoundTripsSe2Exactly) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  PoseGraph2d g;
  for (int id = 0; id < 20; ++id) g.poses[id] = Pose2{u(rng), u(rng), WrapAngle(u(rng))};
  for (int id = 0; id + 1 < 20; ++id) {
    PoseGraph2dEdge e;
    e.from = id;
    e.to = id + 1;
    e.T_from_to = Between(g.poses[id], g.poses[id + 1]);
    Mat3 A = Mat3::Random();
    e.information = A * A.transpose() + Mat3::Identity();
    g.edges.push_back(e);
  }
  g.fixed = {0};
  std::ostringstream out;
  WriteG2o(g, out);
  const PoseGraph2d back = std::get<PoseGraph2d>(Parse(out.str()));
  ASSERT_EQ(back.poses.size(), g.poses.size());
  for (const auto& [id, p] : g.poses) {
    EXPECT_EQ(back.poses.at(id).x, p.x);
    EXPECT_EQ(back.poses.at(id).y, p.y);
    EXPECT_EQ(back.poses.at(id).theta, p.theta);
  }
  ASSERT_EQ(back.edges.size(), g.edges.size());
  for (std::size_t k = 0; k < g.edges.size(); ++k) {
    EXPECT_EQ(back.edges[k].from, g.edges[k].from);
    EXPECT_EQ(back.edges[k].to, g.edges[k].to);
    EXPECT_EQ(back.edges[k].T_from_to.x, g.edges[k].T_from_to.x);
    EXPECT_EQ(back.edges[k].T_from_to.theta, g.edges[k].T_from_to.theta);
    // The file holds the upper triangle; the matrix was symmetric to rounding.
    EXPECT_LT((back.edges[k].information - g.edges[k].information).cwiseAbs().maxCoeff(), 1e-14);
  }
  EXPECT_EQ(back.fixed, g.fixed);
}

TEST(G2oTest, RoundTripsSe3ToRoundingOfTheQuaternion) {
  std::mt19937_64 rng(8);
  std::normal_distribution<double> n(0.0, 1.0);
  PoseGraph3d g;
  for (int id = 0; id < 20; ++id) {
    Pose3 T = Pose3::Identity();
    T.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().matrix();
    T.translation() = Vec3(n(rng), n(rng), n(rng)) * 10.0;
    g.poses[id] = T;
  }
  for (int id = 0; id + 1 < 20; ++id) {
    PoseGraph3dEdge e;
    e.from = id;
    e.to = id + 1;
    e.T_from_to = g.poses[id].inverse() * g.poses[id + 1];
    Mat6 A = Mat6::Random();
    e.information = A * A.transpose() + Mat6::Identity();
    g.edges.push_back(e);
  }
  std::ostringstream out;
  WriteG2o(g, out);
  const PoseGraph3d back = std::get<PoseGraph3d>(Parse(out.str()));
  ASSERT_EQ(back.poses.size(), g.poses.size());
  for (const auto& [id, T] : g.poses) {
    // Matrix -> quaternion -> matrix costs a few ulps; the text itself carries 17 digits.
    EXPECT_LT((back.poses.at(id).matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  }
  ASSERT_EQ(back.edges.size(), g.edges.size());
  for (std::size_t k = 0; k < g.edges.size(); ++k) {
    EXPECT_LT(
        (back.edges[k].T_from_to.matrix() - g.edges[k].T_from_to.matrix()).cwiseAbs().maxCoeff(),
        1e-14);
    EXPECT_LT((back.edges[k].information - g.edges[k].information).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(G2oTest, MalformedLinesNameFileLineAndColumn) {
  const std::string v0 = "VERTEX_SE2 0 0 0 0\n";
  const std::string v1 = "VERTEX_SE2 1 1 0 0\n";
  EXPECT_THAT(ParseError(v0 + "VERTEX_XY 1 2 3\n"),
              StartsWith("graph.g2o:2:1: unsupported g2o element 'VERTEX_XY'"));
  EXPECT_THAT(ParseError(v0 + "VERTEX_SE2 1 2 3\n"),
              StartsWith("graph.g2o:2:1: VERTEX_SE2 needs 4 values after the tag, got 3"));
  EXPECT_THAT(ParseError(v0 + "VERTEX_SE2 1 2 abc 0\n"),
              StartsWith("graph.g2o:2:16: expected a number, got 'abc'"));
  EXPECT_THAT(ParseError(v0 + "VERTEX_SE2 1 2 nan 0\n"),
              StartsWith("graph.g2o:2:16: non-finite number 'nan'"));
  EXPECT_THAT(ParseError(v0 + "VERTEX_SE2 -1 2 3 0\n"),
              StartsWith("graph.g2o:2:12: expected a vertex id (integer >= 0), got '-1'"));
  EXPECT_THAT(ParseError(v0 + "VERTEX_SE2 1.5 2 3 0\n"), HasSubstr("expected a vertex id"));
  EXPECT_THAT(ParseError(v0 + "VERTEX_SE2 0 2 3 0\n"),
              StartsWith("graph.g2o:2:12: vertex 0 already defined on line 1"));
  EXPECT_THAT(ParseError(v0 + v1 + "EDGE_SE2 0 0 1 0 0 1 0 0 1 0 1\n"),
              StartsWith("graph.g2o:3:12: edge from vertex 0 to itself"));
  EXPECT_THAT(ParseError(v0 + v1 + "EDGE_SE2 0 1 1 0 0 1 0 0 1 0\n"),
              StartsWith("graph.g2o:3:1: EDGE_SE2 needs 11 values after the tag, got 10"));
  EXPECT_THAT(ParseError(v0 + v1 + "EDGE_SE2 0 1 1 0 0 1 0 0 -1 0 1\n"),
              StartsWith("graph.g2o:3:20: information matrix is not positive definite"));
  EXPECT_THAT(ParseError(v0 + v1 + "EDGE_SE2 0 5 1 0 0 1 0 0 1 0 1\n"),
              StartsWith("graph.g2o:3:12: vertex 5 has no VERTEX line"));
  EXPECT_THAT(ParseError(v0 + "FIX 9\n"), StartsWith("graph.g2o:2:5: vertex 9 has no VERTEX line"));
  EXPECT_THAT(ParseError(v0 + "VERTEX_SE3:QUAT 1 0 0 0 0 0 0 1\n"),
              StartsWith("graph.g2o:2:1: SE(2) and SE(3) elements mixed in one file"));
  EXPECT_THAT(ParseError("VERTEX_SE3:QUAT 1 0 0 0 0 0 0.5 0.5\n"),
              StartsWith("graph.g2o:1:25: quaternion (qx qy qz qw) has norm 0.707"));
  EXPECT_THAT(ParseError("# nothing but a comment\n"),
              StartsWith("graph.g2o:1:1: no VERTEX or EDGE line"));
}

TEST(G2oTest, RepairReplacesOnlyTheMatricesThatAreNotPositiveDefinite) {
  // Edge 0-1 is positive definite, edge 1-2 has information diag(1, -1, 1) (eigenvalue -1),
  // edge 2-3 a rank-deficient [[1, 1], [1, 1]] translation block.
  const std::string text =
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 2 0 0\nVERTEX_SE2 3 3 0 0\n"
      "EDGE_SE2 0 1 1 0 0 4 1 0 3 0 2\n"
      "EDGE_SE2 1 2 1 0 0 1 0 0 -1 0 1\n"
      "EDGE_SE2 2 3 1 0 0 1 1 0 1 0 1\n";
  EXPECT_THAT(ParseError(text), HasSubstr("--repair-information"));
  G2oReadOptions options;
  options.repair_information = true;
  std::vector<G2oInformationRepair> repairs;
  std::istringstream in(text);
  const auto graph = std::get<PoseGraph2d>(ParseG2o(in, "graph.g2o", options, &repairs));
  ASSERT_EQ(repairs.size(), 2u);
  EXPECT_EQ(repairs[0].line, 6);
  EXPECT_EQ(repairs[1].line, 7);
  EXPECT_NEAR(repairs[0].min_eigenvalue, -1.0, 1e-12);
  EXPECT_NEAR(repairs[1].min_eigenvalue, 0.0, 1e-12);
  // The positive-definite edge is as the file gives it.
  Eigen::Matrix3d first;
  first << 4, 1, 0, 1, 3, 0, 0, 0, 2;
  EXPECT_TRUE(graph.edges[0].information == first);
  // diag(1, -1, 1) -> diag(1, 1e-6, 1): the floor is 1e-6 x the largest eigenvalue (1).
  Eigen::Matrix3d second = Eigen::Vector3d(1, 1e-6, 1).asDiagonal();
  EXPECT_LT((graph.edges[1].information - second).norm(), 1e-12);
  EXPECT_NEAR(repairs[0].frobenius_change, 1.0 + 1e-6, 1e-12);
  EXPECT_NEAR(repairs[0].relative_change, (1.0 + 1e-6) / std::sqrt(3.0), 1e-12);
  for (const PoseGraph2dEdge& e : graph.edges) {
    EXPECT_EQ(Eigen::LLT<Eigen::Matrix3d>(e.information).info(), Eigen::Success);
    EXPECT_TRUE(e.information == e.information.transpose());
  }
  // A matrix with no positive eigenvalue has nothing to repair towards.
  std::istringstream zero(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n"
      "EDGE_SE2 0 1 1 0 0 -1 0 0 -1 0 -1\n");
  try {
    ParseG2o(zero, "graph.g2o", options, &repairs);
    ADD_FAILURE() << "a negative definite matrix was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), StartsWith("graph.g2o:3:20: information matrix cannot be repaired"));
  }
}

TEST(G2oTest, RepairLeavesAPositiveDefiniteFileUnchanged) {
  const std::string text =
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
      "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 10 0.5 0 0 0 0 20 0 0 0 0 30 0 0 0 40 0 0 50 0 60\n";
  G2oReadOptions options;
  options.repair_information = true;
  std::vector<G2oInformationRepair> repairs;
  std::istringstream in(text);
  const auto repaired = std::get<PoseGraph3d>(ParseG2o(in, "graph.g2o", options, &repairs));
  const auto plain = std::get<PoseGraph3d>(Parse(text));
  EXPECT_TRUE(repairs.empty());
  EXPECT_TRUE(repaired.edges[0].information == plain.edges[0].information);
}

TEST(G2oTest, MissingFileIsAConfigError) {
  EXPECT_THROW(ReadG2o("/nonexistent/graph.g2o"), ConfigError);
}

TEST(G2oTest, WritesToAFileAndReadsItBack) {
  PoseGraph2d g;
  g.poses[0] = Pose2{0, 0, 0};
  g.poses[1] = Pose2{1, 2, 0.5};
  PoseGraph2dEdge e;
  e.from = 0;
  e.to = 1;
  e.T_from_to = Between(g.poses[0], g.poses[1]);
  g.edges.push_back(e);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "camnet_g2o_test_roundtrip.g2o";
  WriteG2o(PoseGraph(g), path);
  const PoseGraph2d back = std::get<PoseGraph2d>(ReadG2o(path));
  std::filesystem::remove(path);
  EXPECT_EQ(back.poses.at(1).y, 2.0);
  EXPECT_EQ(back.edges.size(), 1u);
  EXPECT_THROW(WriteG2o(g, std::filesystem::path("/nonexistent/dir/out.g2o")), std::runtime_error);
}

// The public benchmarks: element counts as listed in data/posegraph/README.txt.
TEST(G2oTest, ReadsThePublicBenchmarks) {
  CAMNET_REQUIRE_SHARED_DATA("posegraph");
  const std::filesystem::path dir = shared_data_dir / "posegraph";
  struct Expected {
    const char* file;
    bool three_d;
    std::size_t vertices, edges;
    bool has_vertices;
  };
  const Expected expected[] = {
      {"intel.g2o", false, 1728, 2512, true},    {"manhattan.g2o", false, 3500, 5453, false},
      {"CSAIL.g2o", false, 1045, 1172, false},   {"parking-garage.g2o", true, 1661, 6275, true},
      {"smallGrid3D.g2o", true, 125, 297, true}, {"tinyGrid3D.g2o", true, 9, 11, true},
  };
  for (const Expected& x : expected) {
    SCOPED_TRACE(x.file);
    const PoseGraph graph = ReadG2o(dir / x.file);
    ASSERT_EQ(std::holds_alternative<PoseGraph3d>(graph), x.three_d);
    std::visit(
        [&](const auto& g) {
          EXPECT_EQ(g.poses.size(), x.vertices);
          EXPECT_EQ(g.edges.size(), x.edges);
          EXPECT_EQ(g.has_vertex_estimates, x.has_vertices);
        },
        graph);
  }
}

}  // namespace
}  // namespace camnet
