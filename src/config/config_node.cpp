#include "camnet/config/config_node.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace camnet {

struct ConfigNode::Node {
  YAML::Node yaml;
};

namespace {

std::string FormatMark(const std::string& source, const YAML::Mark& mark) {
  std::ostringstream out;
  out << source;
  if (mark.line >= 0) out << ":" << mark.line + 1 << ":" << mark.column + 1;
  return out.str();
}

template <typename T>
const char* TypeName();
template <>
const char* TypeName<bool>() {
  return "a boolean (true/false)";
}
template <>
const char* TypeName<int>() {
  return "an integer";
}
template <>
const char* TypeName<std::int64_t>() {
  return "an integer";
}
template <>
const char* TypeName<double>() {
  return "a number";
}
template <>
const char* TypeName<std::string>() {
  return "a string";
}

// YAML 1.2's core schema booleans plus the 1.1 spellings yaml-cpp accepts.
bool ParseBool(const std::string& text, bool* value) {
  YAML::Node scalar(text);
  return YAML::convert<bool>::decode(scalar, *value);
}

template <typename T>
T ConvertScalar(const ConfigNode& node) {
  if (!node.IsScalar()) node.Fail(std::string("expected ") + TypeName<T>());
  const std::string text = node.Scalar();
  if constexpr (std::is_same_v<T, std::string>) {
    return text;
  } else if constexpr (std::is_same_v<T, bool>) {
    bool value = false;
    if (!ParseBool(text, &value)) node.Fail("expected a boolean (true/false), got '" + text + "'");
    return value;
  } else if constexpr (std::is_floating_point_v<T>) {
    // yaml-cpp accepts things like "1.5abc" in some versions; parse strictly.
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    double value = 0.0;
    in >> value;
    if (in.fail() || !in.eof()) node.Fail("expected a number, got '" + text + "'");
    if (!std::isfinite(value)) node.Fail("expected a finite number, got '" + text + "'");
    return static_cast<T>(value);
  } else {
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    long long value = 0;
    in >> value;
    if (in.fail() || !in.eof()) node.Fail("expected an integer, got '" + text + "'");
    if (value < static_cast<long long>(std::numeric_limits<T>::min()) ||
        value > static_cast<long long>(std::numeric_limits<T>::max()))
      node.Fail("integer out of range: '" + text + "'");
    return static_cast<T>(value);
  }
}

}  // namespace

ConfigNode ConfigNode::LoadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return LoadString(buffer.str(), path.string());
}

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& source_name) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull()) {
      throw ConfigError(source_name + ": empty document (expected a mapping)");
    }
    return ConfigNode(std::make_shared<const Node>(Node{root}), source_name, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(FormatMark(source_name, e.mark) + ": YAML syntax error: " + e.msg);
  }
}

ConfigNode::ConfigNode(std::shared_ptr<const Node> node, std::string source, std::string path)
    : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

bool ConfigNode::IsMap() const { return node_->yaml.IsMap(); }
bool ConfigNode::IsSequence() const { return node_->yaml.IsSequence(); }
bool ConfigNode::IsScalar() const { return node_->yaml.IsScalar(); }

std::string ConfigNode::Scalar() const {
  if (!IsScalar()) Fail("expected a scalar value");
  return node_->yaml.Scalar();
}

std::string ConfigNode::Where() const { return FormatMark(source_, node_->yaml.Mark()); }

std::string ConfigNode::Describe() const { return path_.empty() ? "document" : "'" + path_ + "'"; }

void ConfigNode::Fail(const std::string& message) const {
  throw ConfigError(Where() + ": " + (path_.empty() ? "" : path_ + ": ") + message);
}

void ConfigNode::ExpectMap() const {
  if (!IsMap()) Fail("expected a mapping (key: value)");
}

bool ConfigNode::Has(const std::string& key) const {
  if (!IsMap()) return false;
  return static_cast<bool>(node_->yaml[key]);
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  ExpectMap();
  YAML::Node child = node_->yaml[key];
  if (!child) Fail("missing key '" + key + "'");
  return ConfigNode(std::make_shared<const Node>(Node{child}), source_,
                    path_.empty() ? key : path_ + "." + key);
}

std::optional<ConfigNode> ConfigNode::Optional(const std::string& key) const {
  if (!Has(key)) {
    ExpectMap();
    return std::nullopt;
  }
  return (*this)[key];
}

std::size_t ConfigNode::size() const {
  if (!IsSequence()) Fail("expected a sequence (list)");
  return node_->yaml.size();
}

ConfigNode ConfigNode::at(std::size_t index) const {
  if (!IsSequence()) Fail("expected a sequence (list)");
  if (index >= node_->yaml.size()) Fail("index " + std::to_string(index) + " out of range");
  return ConfigNode(std::make_shared<const Node>(Node{node_->yaml[index]}), source_,
                    path_ + "[" + std::to_string(index) + "]");
}

std::vector<double> ConfigNode::GetNumbers(const std::string& key, std::size_t n) const {
  const ConfigNode child = (*this)[key];
  const auto values = child.As<std::vector<double>>();
  if (values.size() != n) {
    child.Fail("expected " + std::to_string(n) + " numbers, got " + std::to_string(values.size()));
  }
  return values;
}

void ConfigNode::ExpectKeys(const std::vector<std::string>& allowed) const {
  ExpectMap();
  for (auto it = node_->yaml.begin(); it != node_->yaml.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    bool known = false;
    for (const auto& a : allowed) known = known || a == key;
    if (!known) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(FormatMark(source_, it->first.Mark()) + ": " +
                        (path_.empty() ? "" : path_ + ": ") + "unknown key '" + key +
                        "' (expected one of: " + list + ")");
    }
  }
}

void ConfigNode::ExpectKeys(std::initializer_list<const char*> allowed) const {
  ExpectKeys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

template <typename T>
T ConfigNode::As() const {
  if constexpr (std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<int>> ||
                std::is_same_v<T, std::vector<std::string>> ||
                std::is_same_v<T, std::vector<std::int64_t>>) {
    using E = typename T::value_type;
    T out;
    for (std::size_t i = 0; i < size(); ++i) out.push_back(at(i).As<E>());
    return out;
  } else {
    return ConvertScalar<T>(*this);
  }
}

template bool ConfigNode::As<bool>() const;
template int ConfigNode::As<int>() const;
template std::int64_t ConfigNode::As<std::int64_t>() const;
template double ConfigNode::As<double>() const;
template std::string ConfigNode::As<std::string>() const;
template std::vector<double> ConfigNode::As<std::vector<double>>() const;
template std::vector<int> ConfigNode::As<std::vector<int>>() const;
template std::vector<std::int64_t> ConfigNode::As<std::vector<std::int64_t>>() const;
template std::vector<std::string> ConfigNode::As<std::vector<std::string>>() const;

}  // namespace camnet
