// The two visitors of the configuration structs' Visit(v) (core/config_rule.h): YamlIn reads a
// YAML mapping into a struct (strict: unknown keys, wrong types and values outside a field's
// rule are "file:line: key: what was expected"); JsonOut writes a struct as JSON (the manifest's
// resolved configuration). A struct's fields are thus listed once, for reading, checking and
// writing.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <type_traits>
#include <vector>

#include "core/config_rule.h"
#include "tasks/yaml_util.h"

namespace stylecost {

class YamlIn {
 public:
  // node must be a mapping (else "key: expected a mapping"); prefix names it ("planner").
  YamlIn(const YamlReader& r, const YAML::Node& node, std::string prefix);

  void operator()(const char* key, double& v, Rule rule = {});
  void operator()(const char* key, int& v, Rule rule = {});
  void operator()(const char* key, uint64_t& v);
  void operator()(const char* key, bool& v);
  void operator()(const char* key, std::string& v);
  void operator()(const char* key, std::vector<int>& v, Rule rule = {});
  void operator()(const char* key, std::vector<std::string>& v);  // a list of strings
  void OneOf(const char* key, std::string& v, std::initializer_list<const char*> allowed);
  void OneOf(const char* key, std::string& v, const std::vector<std::string>& allowed);
  template <class E, class = std::enable_if_t<std::is_enum_v<E>>>
  void operator()(const char* key, E& v) {
    std::vector<const char*> names;
    for (E e : EnumValues(E{})) names.push_back(ToString(e));
    std::string s;
    if (!Scalar(key, &s)) return;
    for (E e : EnumValues(E{}))
      if (s == ToString(e)) {
        v = e;
        return;
      }
    FailOneOf(key, s, names);
  }
  // A nested struct with its own Visit.
  template <class T>
  void Map(const char* key, T& sub) {
    if (!Declare(key)) return;
    YamlIn in(r_, node_[key], Key(key));
    sub.Visit(in);
    in.Finish();
  }
  // A key the caller reads itself: read(node, full key) when present.
  using CustomRead = std::function<void(const YamlReader&, const YAML::Node&, const std::string&)>;
  void Custom(const char* key, const CustomRead& read,
              const std::function<nlohmann::json()>& /*write*/ = nullptr);
  void Require(const char* key) const;  // "key: required key is missing"

  // Unknown keys: "file:line: prefix.key: unknown key (expected one of: ...)".
  void Finish() const;
  bool Has(const char* key) const { return node_[key].IsDefined(); }
  std::string Key(const std::string& k) const { return prefix_.empty() ? k : prefix_ + "." + k; }
  [[noreturn]] void Fail(const char* key, const std::string& message) const;

 private:
  bool Declare(const char* key);  // records the key; true when present
  bool Scalar(const char* key, std::string* s);
  [[noreturn]] void FailOneOf(const char* key, const std::string& got,
                              const std::vector<const char*>& names) const;
  double Checked(const char* key, double v, Rule rule, bool integer) const;
  const YamlReader& r_;
  YAML::Node node_;
  std::string prefix_;
  std::vector<std::string> known_;
};

class JsonOut {
 public:
  template <class T, class... Rest>
  void operator()(const char* key, const T& v, Rest&&...) {
    if constexpr (std::is_enum_v<T>)
      j_[key] = ToString(v);
    else
      j_[key] = v;
  }
  void OneOf(const char* key, const std::string& v, std::initializer_list<const char*>) {
    j_[key] = v;
  }
  void OneOf(const char* key, const std::string& v, const std::vector<std::string>&) {
    j_[key] = v;
  }
  template <class T>
  void Map(const char* key, T& sub) {
    JsonOut o;
    sub.Visit(o);
    j_[key] = o.json();
  }
  void Custom(const char* key, const YamlIn::CustomRead&,
              const std::function<nlohmann::json()>& write = nullptr) {
    if (write) j_[key] = write();
  }
  void Require(const char*) const {}
  const nlohmann::json& json() const { return j_; }

 private:
  nlohmann::json j_ = nlohmann::json::object();
};

// Reads a struct from YAML (its Visit), strict; throws InputError.
template <class T>
void ReadYaml(const YamlReader& r, const YAML::Node& node, const std::string& prefix, T* out) {
  YamlIn in(r, node, prefix);
  out->Visit(in);
  in.Finish();
}

template <class T>
nlohmann::json WriteJson(T c) {
  JsonOut o;
  c.Visit(o);
  return o.json();
}

}  // namespace stylecost
