// What a configuration field accepts. Option structs list their fields once, in a member
//   template <class V> void Visit(V& v) { v("key", field, Rule::Positive()); ... }
// (as Drake's Serialize does), and visitors read them from YAML with file:line errors, validate
// them by their rules and write them to JSON (learn/runner/config_io.h). No dependency here.
#pragma once

#include <string>

namespace stylecost {

struct Rule {
  enum Kind {
    kAny,
    kPositive,
    kNonNegative,
    kProbability,
    kAtLeast,
    kUnitOpen,
    kRange,
    kPositiveAtMost
  } kind = kAny;
  double lo = 0;  // kAtLeast, kRange
  double hi = 0;  // kRange, kPositiveAtMost
  static Rule Any() { return {}; }
  static Rule Positive() { return {kPositive}; }
  static Rule NonNegative() { return {kNonNegative}; }
  static Rule Probability() { return {kProbability}; }  // [0, 1]
  static Rule UnitOpen() { return {kUnitOpen}; }        // [0, 1)
  static Rule AtLeast(double lo) { return {kAtLeast, lo}; }
  static Rule Range(double lo, double hi) { return {kRange, lo, hi}; }        // [lo, hi]
  static Rule PositiveAtMost(double hi) { return {kPositiveAtMost, 0, hi}; }  // (0, hi]

  // Every rule wants a finite number (inf and NaN are never a setting).
  bool Accepts(double v) const {
    if (!(v - v == 0)) return false;  // NaN or inf (no <cmath> here)
    switch (kind) {
      case kAny:
        return true;
      case kPositive:
        return v > 0;
      case kNonNegative:
        return v >= 0;
      case kProbability:
        return v >= 0 && v <= 1;
      case kAtLeast:
        return v >= lo;
      case kUnitOpen:
        return v >= 0 && v < 1;
      case kRange:
        return v >= lo && v <= hi;
      case kPositiveAtMost:
        return v > 0 && v <= hi;
    }
    return false;
  }
  // "a positive number", "an integer >= 3", ...
  std::string Describe(bool integer) const {
    const std::string n = integer ? "an integer" : "a number";
    const std::string finite = integer ? "an integer" : "a finite number";  // unbounded rules
    switch (kind) {
      case kAny:
        return finite;
      case kPositive:
        return integer ? "a positive integer" : "a finite positive number";
      case kNonNegative:
        return finite + " >= 0";
      case kProbability:
        return n + " in [0, 1]";
      case kAtLeast:
        return finite + " >= " + Number(lo);
      case kUnitOpen:
        return n + " in [0, 1)";
      case kRange:
        return n + " in [" + Number(lo) + ", " + Number(hi) + "]";
      case kPositiveAtMost:
        return (integer ? "a positive integer" : "a positive number") + std::string(" <= ") +
               Number(hi);
    }
    return n;
  }
  static std::string Number(double v) {
    std::string s = std::to_string(v);
    s.erase(s.find_last_not_of('0') + 1);
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
};

}  // namespace stylecost
