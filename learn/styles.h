// The built-in styles, in one table: the name, the noun people are asked to rate ("rate the
// happiness of robot 1"), the simulated rater's trait weights and the featurized cost's default
// features. The raters, the default features, the CLI's lists, the report and the study page
// (served as JSON) all read it. A style of your own gives its traits in the experiment file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learn/raters.h"

namespace stylecost {

struct BuiltinStyle {
  std::string name;                   // "happy"
  std::string noun;                   // "happiness"
  TraitWeights traits;                // the simulated rater's (learn/raters.h)
  std::vector<std::string> features;  // the featurized cost's defaults
};

const std::vector<BuiltinStyle>& BuiltinStyles();  // happy, sad, hesitant, nervous
const BuiltinStyle* FindBuiltinStyle(const std::string& name);  // nullptr: not built in
std::vector<std::string> BuiltinStyleNames();
// Default features of a style: the table's, and all four for a style of your own.
std::vector<std::string> DefaultFeatures(const std::string& style);
// The noun of a style for people ("happiness"); a style of your own: its name.
std::string StyleNoun(const std::string& style);
// {"happy": "happiness", ...}: what the study page shows.
nlohmann::json StyleNouns();

}  // namespace stylecost
