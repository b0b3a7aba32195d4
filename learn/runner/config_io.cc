#include "learn/runner/config_io.h"

#include <cmath>
#include <sstream>

#include "core/error.h"

namespace stylecost {

YamlIn::YamlIn(const YamlReader& r, const YAML::Node& node, std::string prefix)
    : r_(r), node_(node), prefix_(std::move(prefix)) {
  if (!node_.IsMap()) r_.Fail(node_, prefix_, "expected a mapping");
}

void YamlIn::Fail(const char* key, const std::string& message) const {
  r_.Fail(node_[key].IsDefined() ? node_[key] : node_, Key(key), message);
}

bool YamlIn::Declare(const char* key) {
  known_.push_back(key);
  return node_[key].IsDefined();
}

void YamlIn::Require(const char* key) const {
  if (!node_[key].IsDefined()) r_.Fail(node_, Key(key), "required key is missing");
}

bool YamlIn::Scalar(const char* key, std::string* s) {
  if (!Declare(key)) return false;
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) Fail(key, "expected a string");
  *s = n.as<std::string>();
  return true;
}

void YamlIn::FailOneOf(const char* key, const std::string& got,
                       const std::vector<const char*>& names) const {
  std::string list;
  for (const char* a : names) list += std::string(list.empty() ? "" : ", ") + a;
  Fail(key, "expected one of " + list + ", got '" + Excerpt(got) + "'");
}

double YamlIn::Checked(const char* key, double v, Rule rule, bool integer) const {
  if (!rule.Accepts(v)) {
    std::ostringstream got;
    got << node_[key].as<std::string>();
    Fail(key, "expected " + rule.Describe(integer) + ", got " + got.str());
  }
  return v;
}

void YamlIn::operator()(const char* key, double& v, Rule rule) {
  if (!Declare(key)) return;
  v = Checked(key, r_.Number(node_[key], Key(key)), rule, false);
}

void YamlIn::operator()(const char* key, int& v, Rule rule) {
  if (!Declare(key)) return;
  v = static_cast<int>(Checked(key, r_.Integer(node_[key], Key(key)), rule, true));
}

void YamlIn::operator()(const char* key, uint64_t& v) {
  if (!Declare(key)) return;
  const YAML::Node n = node_[key];
  const std::string s = n.IsScalar() ? n.as<std::string>() : "";
  size_t used = 0;
  unsigned long long x = 0;
  bool ok = !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
  if (ok) {
    try {
      x = std::stoull(s, &used);
    } catch (const std::exception&) {
      ok = false;
    }
  }
  if (!ok || used != s.size())
    Fail(key,
         "expected an integer in [0, 2^64 - 1], got '" + (n.IsScalar() ? Excerpt(s) : "?") + "'");
  v = x;
}

void YamlIn::operator()(const char* key, bool& v) {
  if (!Declare(key)) return;
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) Fail(key, "expected true or false");
  try {
    v = n.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected true or false, got '" + Excerpt(n.Scalar()) + "'");
  }
}

void YamlIn::operator()(const char* key, std::string& v) {
  if (!Declare(key)) return;
  v = r_.String(node_[key], Key(key));
}

void YamlIn::operator()(const char* key, std::vector<int>& v, Rule rule) {
  if (!Declare(key)) return;
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() == 0) Fail(key, "expected a non-empty list of integers");
  v.clear();
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string k = Key(key) + "[" + std::to_string(i) + "]";
    const int x = r_.Integer(n[i], k);
    if (!rule.Accepts(x))
      r_.Fail(n[i], k, "expected " + rule.Describe(true) + ", got " + n[i].as<std::string>());
    v.push_back(x);
  }
}

void YamlIn::OneOf(const char* key, std::string& v, std::initializer_list<const char*> allowed) {
  std::string s;
  if (!Scalar(key, &s)) return;
  for (const char* a : allowed)
    if (s == a) {
      v = s;
      return;
    }
  FailOneOf(key, s, std::vector<const char*>(allowed));
}

void YamlIn::OneOf(const char* key, std::string& v, const std::vector<std::string>& allowed) {
  std::string s;
  if (!Scalar(key, &s)) return;
  for (const std::string& a : allowed)
    if (s == a) {
      v = s;
      return;
    }
  std::vector<const char*> names;
  for (const std::string& a : allowed) names.push_back(a.c_str());
  FailOneOf(key, s, names);
}

void YamlIn::operator()(const char* key, std::vector<std::string>& v) {
  if (!Declare(key)) return;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) Fail(key, "expected a list of strings");
  v.clear();
  for (size_t i = 0; i < n.size(); ++i)
    v.push_back(r_.String(n[i], Key(key) + "[" + std::to_string(i) + "]"));
}

void YamlIn::Custom(const char* key, const CustomRead& read,
                    const std::function<nlohmann::json()>&) {
  if (Declare(key)) read(r_, node_[key], Key(key));
}

void YamlIn::Finish() const {
  for (const auto& kv : node_) {
    const std::string k = kv.first.IsScalar() ? kv.first.as<std::string>() : "?";
    if (!kv.first.IsScalar())
      r_.Fail(kv.first, prefix_.empty() ? "(key)" : prefix_,
              "expected a plain key, not a list or map");
    if (std::find(known_.begin(), known_.end(), k) != known_.end()) continue;
    std::string list;
    for (const auto& a : known_) list += (list.empty() ? "" : ", ") + a;
    r_.Fail(kv.first, Key(Excerpt(k)), "unknown key (expected one of: " + list + ")");
  }
}

}  // namespace stylecost
