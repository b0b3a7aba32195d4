// Command-line flags made from a configuration's Visit (core/config_rule.h): one flag per field,
// --key at the top level and --map-key inside a nested struct (underscores become dashes), with
// the field's Rule as the check, so that the CLI accepts exactly what an experiment file does.
// `names` renames or adds aliases by dotted key ({"neural.steps", "--steps,--neural-steps"});
// `help` gives a flag's text (default: what its rule expects).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config_rule.h"
#include "tasks/yaml_util.h"

namespace stylecost {

// A CLI11 check from a configuration rule: "--beta: expected a finite number >= 0, got inf"
// (for the flags written by hand too, so that they refuse what the files refuse).
inline CLI::Validator RuleCheck(Rule rule, bool integer = false) {
  return CLI::Validator(
      [rule, integer](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0' || !std::isfinite(v) ||
            (integer && v != std::floor(v)) || !rule.Accepts(v))
          return "expected " + rule.Describe(integer) + ", got " + s;
        return "";
      },
      "");
}

class CliFlags {
 public:
  struct Names {
    std::map<std::string, std::string> flags;  // dotted key -> CLI11 names ("--cost")
    std::map<std::string, std::string> help;   // dotted key -> help text
    std::vector<std::string> required;         // dotted keys that must be given
  };
  CliFlags(CLI::App* app, const Names* names, std::string prefix = "")
      : app_(app), names_(names), prefix_(std::move(prefix)) {}

  void operator()(const char* key, double& v, Rule rule = {}) { Number(key, v, rule, false); }
  void operator()(const char* key, int& v, Rule rule = {}) { Number(key, v, rule, true); }
  void operator()(const char* key, uint64_t& v) {
    Done(app_->add_option(Flag(key), v, Help(key, "an integer >= 0")), key);
  }
  void operator()(const char* key, bool& v) {
    Done(app_->add_flag(Flag(key), v, Help(key, "on when given")), key);
  }
  void operator()(const char* key, std::string& v) {
    Done(app_->add_option(Flag(key), v, Help(key, "a string")), key);
  }
  void operator()(const char* key, std::vector<std::string>& v) {
    Done(app_->add_option(Flag(key), v, Help(key, "names, comma-separated"))->delimiter(','), key);
  }
  void operator()(const char* key, std::vector<int>& v, Rule rule = {}) {
    Done(app_->add_option(Flag(key), v, Help(key, "integers, comma-separated"))
             ->delimiter(',')
             ->check(Check(rule, true)),
         key);
  }
  void OneOf(const char* key, std::string& v, std::initializer_list<const char*> allowed) {
    OneOf(key, v, std::vector<std::string>(allowed.begin(), allowed.end()));
  }
  void OneOf(const char* key, std::string& v, const std::vector<std::string>& allowed) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    const std::string dotted = Dotted(key);
    Done(app_->add_option(Flag(key), v, Help(key, "one of " + list))
             ->check(CLI::Validator(
                 [allowed, list, dotted](std::string& s) -> std::string {
                   for (const auto& a : allowed)
                     if (s == a) return "";
                   return "expected one of " + list + ", got '" + s + "'";
                 },
                 "", dotted)),
         key);
  }
  template <class T>
  void Map(const char* key, T& sub) {
    CliFlags in(app_, names_, Dotted(key));
    sub.Visit(in);
  }
  // Fields a file reads by hand have no flag.
  void Custom(const char*,
              const std::function<void(const YamlReader&, const YAML::Node&, const std::string&)>&,
              const std::function<nlohmann::json()>& = nullptr) {}
  void Require(const char*) const {}

  // "--labels" for "labels", "--steps" for "neural.steps" (the first name of the flag).
  static std::string FlagOf(const Names& names, const std::string& dotted) {
    const auto it = names.flags.find(dotted);
    std::string f = it != names.flags.end() ? it->second : DefaultFlag(dotted);
    return f.substr(0, f.find(','));
  }
  // An error "key: what" (TrainConfig::Validate's, `features[2]: ...`) with the flag's name.
  static std::string Rename(const Names& names, const std::string& error) {
    const size_t colon = error.find(':');
    std::string key = error.substr(0, colon);
    std::string index;
    if (const size_t b = key.find('['); b != std::string::npos) {
      index = key.substr(b);
      key = key.substr(0, b);
    }
    return FlagOf(names, key) + index + error.substr(colon);
  }

 private:
  static std::string DefaultFlag(const std::string& dotted) {
    std::string f = "--" + dotted;
    for (char& c : f)
      if (c == '_' || c == '.') c = '-';
    return f;
  }
  std::string Dotted(const char* key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + key;
  }
  std::string Flag(const char* key) const {
    const auto it = names_->flags.find(Dotted(key));
    return it != names_->flags.end() ? it->second : DefaultFlag(Dotted(key));
  }
  std::string Help(const char* key, const std::string& expects) const {
    const auto it = names_->help.find(Dotted(key));
    return (it != names_->help.end() ? it->second + ": " : std::string()) + expects;
  }
  void Done(CLI::Option* o, const char* key) {
    for (const auto& r : names_->required)
      if (r == Dotted(key)) o->required();
  }
  static CLI::Validator Check(Rule rule, bool integer) { return RuleCheck(rule, integer); }
  template <class T>
  void Number(const char* key, T& v, Rule rule, bool integer) {
    Done(app_->add_option(Flag(key), v, Help(key, rule.Describe(integer)))
             ->check(Check(rule, integer)),
         key);
  }

  CLI::App* app_;
  const Names* names_;
  std::string prefix_;
};

}  // namespace stylecost
