#pragma once
// A YAML node that knows where it came from, so every configuration error can
// say `file:line:column: what is wrong`. Loaders walk a ConfigNode, read values
// with Get/As (which check the type) and finish each mapping with ExpectKeys
// (which rejects keys nobody asked for, so a typo is an error, not a default).

#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camnet/config/config_error.h"

namespace camnet {

class ConfigNode {
 public:
  // Parses a YAML file; a missing file or a syntax error throws ConfigError.
  static ConfigNode LoadFile(const std::filesystem::path& path);
  // Parses YAML text; `source_name` stands in for the file name in messages.
  static ConfigNode LoadString(const std::string& text, const std::string& source_name);

  // The child at `key`; throws "missing key 'key'" at this node if absent.
  ConfigNode operator[](const std::string& key) const;
  // The child at `key` if present.
  std::optional<ConfigNode> Optional(const std::string& key) const;
  bool Has(const std::string& key) const;

  // Sequence access; throws unless this node is a sequence.
  std::size_t size() const;
  ConfigNode at(std::size_t index) const;

  bool IsMap() const;
  bool IsSequence() const;
  bool IsScalar() const;
  // The scalar's text as written; throws "expected a scalar value" otherwise.
  std::string Scalar() const;

  // The value converted to T (bool, int, int64_t, double, std::string, or
  // std::vector of those); throws "expected <type>" at this node otherwise.
  template <typename T>
  T As() const;
  template <typename T>
  T Get(const std::string& key) const {
    return (*this)[key].As<T>();
  }
  template <typename T>
  T Get(const std::string& key, const T& fallback) const {
    const auto child = Optional(key);
    return child ? child->As<T>() : fallback;
  }
  // A sequence of exactly n numbers.
  std::vector<double> GetNumbers(const std::string& key, std::size_t n) const;

  // Throws "unknown key 'x' (expected one of: ...)" at the first key not in `allowed`.
  void ExpectKeys(std::initializer_list<const char*> allowed) const;
  void ExpectKeys(const std::vector<std::string>& allowed) const;
  // Throws "expected a mapping" unless this is a mapping.
  void ExpectMap() const;

  // Throws ConfigError with this node's position.
  [[noreturn]] void Fail(const std::string& message) const;
  // Fails with `message` unless `condition` holds.
  void Check(bool condition, const std::string& message) const {
    if (!condition) Fail(message);
  }

  // "file:line:column" of this node.
  std::string Where() const;
  // The dotted key path from the document root, e.g. "panels[2].tags".
  const std::string& Path() const { return path_; }
  const std::string& SourceName() const { return source_; }

 private:
  // The parsed YAML node (yaml-cpp stays out of this header). Shared: copies of a ConfigNode
  // refer to the same node, as yaml-cpp's own handles do.
  struct Node;
  ConfigNode(std::shared_ptr<const Node> node, std::string source, std::string path);
  std::string Describe() const;

  std::shared_ptr<const Node> node_;
  std::string source_;
  std::string path_;
};

}  // namespace camnet
