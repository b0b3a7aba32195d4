#include "learn/styles.h"

namespace stylecost {
namespace {

TraitWeights Traits(double lift, double pointing_up, double peak_speed, double pause_fraction,
                    double speed_peaks, double jerk) {
  TraitWeights w;
  w.lift = lift;
  w.pointing_up = pointing_up;
  w.peak_speed = peak_speed;
  w.pause_fraction = pause_fraction;
  w.speed_peaks = speed_peaks;
  w.jerk = jerk;
  return w;
}

}  // namespace

const std::vector<BuiltinStyle>& BuiltinStyles() {
  // Trait weights: per m of lift, per unit of pointing up, per m/s of peak speed, per unit of
  // pause fraction, per speed peak, per m/s^3 of jerk (learn/raters.h).
  static const std::vector<BuiltinStyle> styles{
      {"happy",
       "happiness",
       Traits(1 / 0.05, 1 / 0.5, 1 / 0.8, 0, 0, 0),
       {"radius", "height", "orientation"}},
      {"sad",
       "sadness",
       Traits(-1 / 0.05, -1 / 0.5, -1 / 0.8, 0, 0, 0),
       {"radius", "height", "orientation"}},
      {"hesitant",
       "hesitation",
       Traits(0, 0, 0, 1 / 0.15, 1, 1.0 / 40),
       {"radius", "height", "orientation", "velocity"}},
      // A style no feature of the featurized cost describes (issue 25): surges of speed and
      // jerk (m/s^3) are what people see as nervous, and radius, height, orientation and
      // per-step joint speed measure neither (a surge can come at any step; jerk is a third
      // difference of the hand's path).
      {"nervous",
       "nervousness",
       Traits(0, 0, 0, 0, 1, 1.0 / 20),
       {"radius", "height", "orientation", "velocity"}},
  };
  return styles;
}

const BuiltinStyle* FindBuiltinStyle(const std::string& name) {
  for (const BuiltinStyle& s : BuiltinStyles())
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<std::string> BuiltinStyleNames() {
  std::vector<std::string> out;
  for (const BuiltinStyle& s : BuiltinStyles()) out.push_back(s.name);
  return out;
}

std::vector<std::string> DefaultFeatures(const std::string& style) {
  if (const BuiltinStyle* s = FindBuiltinStyle(style)) return s->features;
  return {"radius", "height", "orientation", "velocity"};
}

std::string StyleNoun(const std::string& style) {
  const BuiltinStyle* s = FindBuiltinStyle(style);
  return s ? s->noun : style;
}

nlohmann::json StyleNouns() {
  nlohmann::json j = nlohmann::json::object();
  for (const BuiltinStyle& s : BuiltinStyles()) j[s.name] = s.noun;
  return j;
}

}  // namespace stylecost
