// Keyword arguments read into a configuration through its Visit (core/config_rule.h): the same
// keys and bounds as an experiment file and the CLI. A nested struct is a dict (neural={"steps":
// 50}); a value of the wrong type is a TypeError, one outside its rule a ValueError naming the
// key; Finish() rejects keys no field has.
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/config_rule.h"
#include "tasks/yaml_util.h"

namespace stylecost::bindings {

namespace py = pybind11;

class PyKwargsIn {
 public:
  // aliases: another name a key may be given by ({"lam", "lambda"}: lambda is a keyword).
  PyKwargsIn(py::dict d, std::map<std::string, std::string> aliases = {}, std::string prefix = "")
      : d_(std::move(d)), aliases_(std::move(aliases)), prefix_(std::move(prefix)) {
    for (const auto& a : aliases_)
      if (d_.contains(a.first)) {
        if (d_.contains(a.second))
          throw py::type_error("give " + a.first + " or " + a.second + ", not both");
        d_[py::str(a.second)] = d_[py::str(a.first)];
        PyDict_DelItemString(d_.ptr(), a.first.c_str());
      }
  }

  void operator()(const char* key, double& v, Rule rule = {}) {
    if (!Take(key)) return;
    v = Cast<double>(key, "a number");
    Check(key, v, rule, false);
  }
  void operator()(const char* key, int& v, Rule rule = {}) {
    if (!Take(key)) return;
    const py::handle h = d_[key];
    if (py::isinstance<py::bool_>(h) || !py::isinstance<py::int_>(h))
      throw py::type_error(Name(key) + ": expected an integer");
    const double x = Cast<double>(key, "an integer");
    Check(key, x, rule, true);
    v = static_cast<int>(x);
  }
  void operator()(const char* key, uint64_t& v) {
    if (!Take(key)) return;
    const py::handle h = d_[key];
    if (py::isinstance<py::bool_>(h) || !py::isinstance<py::int_>(h) ||
        h.cast<py::int_>() < py::int_(0))
      throw py::type_error(Name(key) + ": expected an integer >= 0");
    v = h.cast<uint64_t>();
  }
  void operator()(const char* key, bool& v) {
    if (!Take(key)) return;
    if (!py::isinstance<py::bool_>(d_[key])) throw py::type_error(Name(key) + ": expected a bool");
    v = d_[key].cast<bool>();
  }
  void operator()(const char* key, std::string& v) {
    if (!Take(key)) return;
    v = Cast<std::string>(key, "a string");
  }
  void operator()(const char* key, std::vector<std::string>& v) {
    if (!Take(key)) return;
    if (py::isinstance<py::str>(d_[key]))
      throw py::type_error(Name(key) + ": expected a list of strings");
    v = Cast<std::vector<std::string>>(key, "a list of strings");
  }
  void operator()(const char* key, std::vector<int>& v, Rule rule = {}) {
    if (!Take(key)) return;
    v = Cast<std::vector<int>>(key, "a list of integers");
    if (v.empty()) throw py::value_error(Name(key) + ": expected a non-empty list of integers");
    for (int x : v) Check(key, x, rule, true);
  }
  void OneOf(const char* key, std::string& v, std::initializer_list<const char*> allowed) {
    OneOf(key, v, std::vector<std::string>(allowed.begin(), allowed.end()));
  }
  void OneOf(const char* key, std::string& v, const std::vector<std::string>& allowed) {
    if (!Take(key)) return;
    const std::string s = Cast<std::string>(key, "a string");
    std::string list;
    for (const auto& a : allowed) {
      if (s == a) {
        v = s;
        return;
      }
      list += (list.empty() ? "" : ", ") + a;
    }
    throw py::value_error(Name(key) + ": expected one of " + list + ", got '" + s + "'");
  }
  template <class T>
  void Map(const char* key, T& sub) {
    if (!Take(key)) return;
    if (!py::isinstance<py::dict>(d_[key]))
      throw py::type_error(Name(key) + ": expected a dict of " + Name(key) + " options");
    PyKwargsIn in(d_[key].cast<py::dict>(), {}, Name(key));
    sub.Visit(in);
    in.Finish();
  }
  void Custom(const char*,
              const std::function<void(const YamlReader&, const YAML::Node&, const std::string&)>&,
              const std::function<nlohmann::json()>& = nullptr) {}
  void Require(const char*) const {}

  // Keys no field took: TypeError naming them and what is known.
  void Finish() const {
    for (const auto& kv : d_) {
      const std::string k = py::str(kv.first);
      if (taken_.count(k)) continue;
      std::string list;
      for (const auto& t : known_) list += (list.empty() ? "" : ", ") + t;
      throw py::type_error((prefix_.empty() ? "" : prefix_ + ": ") + "unexpected argument '" + k +
                           "' (expected one of: " + list + ")");
    }
  }

 private:
  std::string Name(const char* key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + key;
  }
  bool Take(const char* key) {
    known_.push_back(key);
    if (!d_.contains(key)) return false;
    taken_.insert(key);
    return true;
  }
  template <class T>
  T Cast(const char* key, const char* what) const {
    try {
      return d_[key].cast<T>();
    } catch (const py::cast_error&) {
      throw py::type_error(Name(key) + ": expected " + what);
    }
  }
  void Check(const char* key, double v, Rule rule, bool integer) const {
    if (!std::isfinite(v) || !rule.Accepts(v)) {
      std::string got = py::str(d_[key]);
      throw py::value_error(Name(key) + ": expected " + rule.Describe(integer) + ", got " + got);
    }
  }

  py::dict d_;
  std::map<std::string, std::string> aliases_;
  std::string prefix_;
  std::vector<std::string> known_;
  std::set<std::string> taken_;
};

}  // namespace stylecost::bindings
