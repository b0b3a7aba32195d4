// A configuration visitor behind a virtual interface, for option structs that are chosen at run
// time (a cost kind's options, learn/cost_kind.h): their Visit takes a FieldVisitor, and Erased
// lets any concrete visitor (YAML in, JSON out, CLI flags, Python keywords) visit them, as it
// visits a struct whose Visit is a template (core/config_rule.h).
#pragma once

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/config_rule.h"

namespace stylecost {

class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void Field(const char* key, double& v, Rule rule) = 0;
  virtual void Field(const char* key, int& v, Rule rule) = 0;
  virtual void Field(const char* key, uint64_t& v) = 0;
  virtual void Field(const char* key, bool& v) = 0;
  virtual void Field(const char* key, std::string& v) = 0;
  virtual void Field(const char* key, std::vector<int>& v, Rule rule) = 0;
  virtual void Field(const char* key, std::vector<std::string>& v) = 0;
  virtual void Choice(const char* key, std::string& v, const std::vector<std::string>& allowed) = 0;
  virtual void Nested(const char* key, const std::function<void(FieldVisitor&)>& visit) = 0;

  // What an option struct's Visit calls, as on the template visitors.
  void operator()(const char* key, double& v, Rule rule = {}) { Field(key, v, rule); }
  void operator()(const char* key, int& v, Rule rule = {}) { Field(key, v, rule); }
  void operator()(const char* key, uint64_t& v) { Field(key, v); }
  void operator()(const char* key, bool& v) { Field(key, v); }
  void operator()(const char* key, std::string& v) { Field(key, v); }
  void operator()(const char* key, std::vector<int>& v, Rule rule = {}) { Field(key, v, rule); }
  void operator()(const char* key, std::vector<std::string>& v) { Field(key, v); }
  void OneOf(const char* key, std::string& v, std::initializer_list<const char*> allowed) {
    Choice(key, v, std::vector<std::string>(allowed.begin(), allowed.end()));
  }
  void OneOf(const char* key, std::string& v, const std::vector<std::string>& allowed) {
    Choice(key, v, allowed);
  }
  template <class T>
  void Map(const char* key, T& sub) {
    Nested(key, [&sub](FieldVisitor& v) { sub.Visit(v); });
  }
};

// A concrete visitor V seen as a FieldVisitor.
template <class V>
class VisitorAdapter final : public FieldVisitor {
 public:
  explicit VisitorAdapter(V& v) : v_(v) {}
  void Field(const char* key, double& x, Rule rule) override { v_(key, x, rule); }
  void Field(const char* key, int& x, Rule rule) override { v_(key, x, rule); }
  void Field(const char* key, uint64_t& x) override { v_(key, x); }
  void Field(const char* key, bool& x) override { v_(key, x); }
  void Field(const char* key, std::string& x) override { v_(key, x); }
  void Field(const char* key, std::vector<int>& x, Rule rule) override { v_(key, x, rule); }
  void Field(const char* key, std::vector<std::string>& x) override { v_(key, x); }
  void Choice(const char* key, std::string& x, const std::vector<std::string>& allowed) override {
    v_.OneOf(key, x, allowed);
  }
  void Nested(const char* key, const std::function<void(FieldVisitor&)>& visit) override;

 private:
  V& v_;
};

// A struct whose Visit takes a FieldVisitor, visitable by any concrete visitor.
struct Erased {
  std::function<void(FieldVisitor&)> visit;
  template <class W>
  void Visit(W& w) {
    VisitorAdapter<W> a(w);
    visit(a);
  }
};

template <class V>
void VisitorAdapter<V>::Nested(const char* key, const std::function<void(FieldVisitor&)>& visit) {
  Erased sub{visit};
  v_.Map(key, sub);
}

}  // namespace stylecost
