// Strict YAML reading: every error is "file:line: key: what was expected".
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <initializer_list>
#include <string>
#include <utility>

namespace stylecost {

// At most this many values in a document, counting each use of an alias: a sweep's grid of
// 100,000 points fits ten times, a 1 KB alias bomb (10^9 values) is refused within a second
// (0.2 to 0.5 s, 1.0 to 1.5 s under AddressSanitizer, on 2 busy cores: inside the fuzzers'
// 10 s).
constexpr long kMaxYamlValues = 1000000;

class YamlReader {
 public:
  // Parses the file; throws InputError for a missing file or a YAML syntax error (with line).
  // Every document is checked whole first: map keys must be text (a key that is a list or a
  // mapping is an error, not a yaml-cpp conversion failure), no key may repeat in a mapping
  // (yaml-cpp would silently keep the first), nesting stops at 64 levels, and the document
  // may hold at most kMaxYamlValues values.
  explicit YamlReader(const std::string& path);
  // A document built in memory (a sweep's point): errors and relative paths name `path`.
  YamlReader(std::string path, YAML::Node root);
  const YAML::Node& root() const { return root_; }
  const std::string& path() const { return path_; }

  // Throws InputError at `node`: "file:line: key: message".
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& message) const;
  // Requires a map whose keys are all in `allowed`.
  void ExpectMap(const YAML::Node& node, const std::string& key,
                 std::initializer_list<const char*> allowed) const;
  bool Has(const YAML::Node& map, const char* key) const { return map[key].IsDefined(); }
  YAML::Node Required(const YAML::Node& map, const std::string& parent, const char* key) const;
  std::string String(const YAML::Node& node, const std::string& key) const;
  double Number(const YAML::Node& node, const std::string& key) const;
  int Integer(const YAML::Node& node, const std::string& key) const;
  // A list of numbers, of length `size` unless size < 0.
  Eigen::VectorXd Vector(const YAML::Node& node, const std::string& key, int size = -1) const;

 private:
  void CheckKeys(const YAML::Node& n, const void* at, int depth) const;  // at: a YamlPath
  mutable long visited_ = 0;
  std::string path_;
  YAML::Node root_;
};

}  // namespace stylecost
