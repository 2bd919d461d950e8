// g2o pose-graph reader: one pass over the lines, then the cross-line checks (edges and FIX
// naming vertices) once every VERTEX line is known, since g2o does not require vertices first.

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "camnet/config/config_node.h"
#include "camnet/io/g2o.h"
#include "camnet/io/nearest_positive_definite.h"

namespace camnet {
namespace {

constexpr const char* kVertexSe2 = "VERTEX_SE2";
constexpr const char* kEdgeSe2 = "EDGE_SE2";
constexpr const char* kVertexSe3 = "VERTEX_SE3:QUAT";
constexpr const char* kEdgeSe3 = "EDGE_SE3:QUAT";
constexpr const char* kFix = "FIX";

// Quaternions in the benchmark files carry ~7 digits; a norm further than this from 1 means a
// garbled line (e.g. a missing column shifting the rest), not rounding.
constexpr double kQuaternionNormTolerance = 1e-2;

struct Token {
  std::string_view text;
  int column = 1;  // 1-based
};

std::vector<Token> Tokenize(std::string_view line) {
  std::vector<Token> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) tokens.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
  }
  return tokens;
}

class LineParser {
 public:
  LineParser(const std::string& source, int line, const G2oReadOptions& options,
             std::vector<G2oInformationRepair>* repairs)
      : source_(source), line_(line), options_(options), repairs_(repairs) {}

  [[noreturn]] void Fail(int column, const std::string& message) const {
    throw ConfigError(source_ + ":" + std::to_string(line_) + ":" + std::to_string(column) + ": " +
                      message);
  }

  void ExpectCount(const std::vector<Token>& tokens, std::size_t values) const {
    if (tokens.size() != values + 1) {
      Fail(tokens.front().column, std::string(tokens.front().text) + " needs " +
                                      std::to_string(values) + " values after the tag, got " +
                                      std::to_string(tokens.size() - 1));
    }
  }

  double Number(const Token& t) const {
    double value = 0.0;
    const char* end = t.text.data() + t.text.size();
    const auto [ptr, ec] = std::from_chars(t.text.data(), end, value);
    if (ec != std::errc() || ptr != end) {
      Fail(t.column, "expected a number, got '" + std::string(t.text) + "'");
    }
    if (!std::isfinite(value)) Fail(t.column, "non-finite number '" + std::string(t.text) + "'");
    return value;
  }

  int Id(const Token& t) const {
    int value = 0;
    const char* end = t.text.data() + t.text.size();
    const auto [ptr, ec] = std::from_chars(t.text.data(), end, value);
    if (ec != std::errc() || ptr != end || value < 0) {
      Fail(t.column, "expected a vertex id (integer >= 0), got '" + std::string(t.text) + "'");
    }
    return value;
  }

  // qx qy qz qw starting at tokens[first], normalized.
  Eigen::Quaterniond Quaternion(const std::vector<Token>& tokens, std::size_t first) const {
    Eigen::Quaterniond q(Number(tokens[first + 3]), Number(tokens[first]),
                         Number(tokens[first + 1]), Number(tokens[first + 2]));
    const double norm = q.norm();
    if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance)) {
      std::ostringstream msg;
      msg << "quaternion (qx qy qz qw) has norm " << norm << ", expected 1";
      Fail(tokens[first].column, msg.str());
    }
    q.coeffs() /= norm;
    return q;
  }

  // The n(n+1)/2 upper-triangular entries starting at tokens[first], row by row.
  template <int N>
  Eigen::Matrix<double, N, N> Information(const std::vector<Token>& tokens,
                                          std::size_t first) const {
    Eigen::Matrix<double, N, N> m;
    std::size_t k = first;
    for (int r = 0; r < N; ++r) {
      for (int c = r; c < N; ++c) {
        m(r, c) = m(c, r) = Number(tokens[k++]);
      }
    }
    if (Eigen::LLT<Eigen::Matrix<double, N, N>>(m).info() == Eigen::Success) return m;
    if (!options_.repair_information) {
      Fail(tokens[first].column,
           "information matrix is not positive definite (camnet posegraph "
           "--repair-information replaces it by its nearest positive-definite matrix)");
    }
    PositiveDefiniteRepair r;
    try {
      r = NearestPositiveDefinite(m, options_.repair_relative_floor);
    } catch (const std::invalid_argument& e) {
      Fail(tokens[first].column, std::string("information matrix cannot be repaired: ") + e.what());
    }
    if (repairs_) {
      repairs_->push_back(
          {line_, r.min_eigenvalue, r.frobenius_change, r.frobenius_change / m.norm()});
    }
    return r.matrix;
  }

 private:
  const std::string& source_;
  int line_;
  const G2oReadOptions& options_;
  std::vector<G2oInformationRepair>* repairs_;
};

enum class Kind { kNone, kSe2, kSe3 };

struct Reference {
  int id;
  int line;
  int column;
};

}  // namespace

PoseGraph ParseG2o(std::istream& in, const std::string& source_name, const G2oReadOptions& options,
                   std::vector<G2oInformationRepair>* repairs) {
  if (options.repair_information &&
      !(options.repair_relative_floor > 0.0 && options.repair_relative_floor < 1.0)) {
    throw std::invalid_argument("G2oReadOptions: repair_relative_floor must be in (0, 1)");
  }
  PoseGraph2d graph2d;
  PoseGraph3d graph3d;
  Kind kind = Kind::kNone;
  bool any_vertex = false;
  std::vector<Reference> references;  // vertex ids named by edges and FIX lines
  std::map<int, int> vertex_lines;

  std::string text;
  int line_number = 0;
  while (std::getline(in, text)) {
    ++line_number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const std::vector<Token> tokens = Tokenize(text);
    if (tokens.empty() || tokens.front().text.front() == '#') continue;
    const LineParser p(source_name, line_number, options, repairs);
    const std::string_view tag = tokens.front().text;

    const auto set_kind = [&](Kind k) {
      if (kind != Kind::kNone && kind != k) {
        p.Fail(tokens.front().column,
               "SE(2) and SE(3) elements mixed in one file ('" + std::string(tag) + "')");
      }
      kind = k;
    };
    const auto add_vertex = [&](int id, const Token& t) {
      if (!vertex_lines.emplace(id, line_number).second) {
        p.Fail(t.column, "vertex " + std::to_string(id) + " already defined on line " +
                             std::to_string(vertex_lines[id]));
      }
      any_vertex = true;
    };
    const auto edge_ends = [&](int* from, int* to) {
      *from = p.Id(tokens[1]);
      *to = p.Id(tokens[2]);
      if (*from == *to)
        p.Fail(tokens[2].column, "edge from vertex " + std::to_string(*from) + " to itself");
      references.push_back({*from, line_number, tokens[1].column});
      references.push_back({*to, line_number, tokens[2].column});
    };

    if (tag == kVertexSe2) {
      set_kind(Kind::kSe2);
      p.ExpectCount(tokens, 4);
      const int id = p.Id(tokens[1]);
      add_vertex(id, tokens[1]);
      graph2d.poses[id] =
          Pose2{p.Number(tokens[2]), p.Number(tokens[3]), WrapAngle(p.Number(tokens[4]))};
    } else if (tag == kEdgeSe2) {
      set_kind(Kind::kSe2);
      p.ExpectCount(tokens, 11);
      PoseGraph2dEdge edge;
      edge_ends(&edge.from, &edge.to);
      edge.T_from_to =
          Pose2{p.Number(tokens[3]), p.Number(tokens[4]), WrapAngle(p.Number(tokens[5]))};
      edge.information = p.Information<3>(tokens, 6);
      edge.line = line_number;
      graph2d.edges.push_back(edge);
    } else if (tag == kVertexSe3) {
      set_kind(Kind::kSe3);
      p.ExpectCount(tokens, 8);
      const int id = p.Id(tokens[1]);
      add_vertex(id, tokens[1]);
      Pose3 T = Pose3::Identity();
      T.translation() = Vec3(p.Number(tokens[2]), p.Number(tokens[3]), p.Number(tokens[4]));
      T.linear() = p.Quaternion(tokens, 5).toRotationMatrix();
      graph3d.poses[id] = T;
    } else if (tag == kEdgeSe3) {
      set_kind(Kind::kSe3);
      p.ExpectCount(tokens, 30);
      PoseGraph3dEdge edge;
      edge_ends(&edge.from, &edge.to);
      edge.T_from_to.setIdentity();
      edge.T_from_to.translation() =
          Vec3(p.Number(tokens[3]), p.Number(tokens[4]), p.Number(tokens[5]));
      edge.T_from_to.linear() = p.Quaternion(tokens, 6).toRotationMatrix();
      edge.information = p.Information<6>(tokens, 10);
      edge.line = line_number;
      graph3d.edges.push_back(edge);
    } else if (tag == kFix) {
      if (tokens.size() < 2) p.Fail(tokens.front().column, "FIX needs at least one vertex id");
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        const int id = p.Id(tokens[k]);
        graph2d.fixed.insert(id);
        graph3d.fixed.insert(id);
        references.push_back({id, line_number, tokens[k].column});
      }
    } else {
      p.Fail(tokens.front().column, "unsupported g2o element '" + std::string(tag) +
                                        "' (supported: VERTEX_SE2, EDGE_SE2, VERTEX_SE3:QUAT, "
                                        "EDGE_SE3:QUAT, FIX)");
    }
  }
  if (in.bad()) throw ConfigError(source_name + ": read error");
  if (kind == Kind::kNone) {
    throw ConfigError(source_name + ":1:1: no VERTEX or EDGE line: not a g2o pose graph");
  }

  // Without any VERTEX line the edges define the vertex set (identity placeholders); with
  // VERTEX lines, naming an undefined vertex is an error.
  for (const Reference& ref : references) {
    if (vertex_lines.count(ref.id)) continue;
    if (any_vertex) {
      throw ConfigError(source_name + ":" + std::to_string(ref.line) + ":" +
                        std::to_string(ref.column) + ": vertex " + std::to_string(ref.id) +
                        " has no VERTEX line");
    }
    if (kind == Kind::kSe2) {
      graph2d.poses.emplace(ref.id, Pose2{});
    } else {
      graph3d.poses.emplace(ref.id, Pose3::Identity());
    }
  }
  if (kind == Kind::kSe2) {
    graph2d.has_vertex_estimates = any_vertex;
    return graph2d;
  }
  graph3d.has_vertex_estimates = any_vertex;
  return graph3d;
}

PoseGraph ReadG2o(const std::filesystem::path& path, const G2oReadOptions& options,
                  std::vector<G2oInformationRepair>* repairs) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open g2o file");
  return ParseG2o(in, path.string(), options, repairs);
}

}  // namespace camnet
