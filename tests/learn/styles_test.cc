// learn/styles: the one table of built-in styles, and what reads it.
#include "learn/styles.h"

#include <catch2/catch.hpp>

#include "core/error.h"

using namespace stylecost;

TEST_CASE("The built-in styles: names, nouns, traits and default features from one table") {
  CHECK(BuiltinStyleNames() == std::vector<std::string>{"happy", "sad", "hesitant", "nervous"});
  for (const BuiltinStyle& s : BuiltinStyles()) {
    CHECK(HasBuiltinRater(s.name));
    CHECK(StyleNoun(s.name) == s.noun);
    CHECK(DefaultFeatures(s.name) == s.features);
    for (size_t i = 0; i < TraitWeights::Names().size(); ++i)
      CHECK(BuiltinTraitWeights(s.name)[i] == s.traits[i]);
  }
  // Happy and sad are opposite in every trait they weigh; hesitant weighs the motion's pace.
  const TraitWeights h = BuiltinTraitWeights("happy"), s = BuiltinTraitWeights("sad");
  for (size_t i = 0; i < TraitWeights::Names().size(); ++i) CHECK(h[i] == -s[i]);
  CHECK(BuiltinTraitWeights("hesitant").pause_fraction > 0);
  CHECK(DefaultFeatures("hesitant").back() == "velocity");
  // Nervous weighs only what no feature measures: surges and jerk.
  const TraitWeights n = BuiltinTraitWeights("nervous");
  CHECK((n.lift == 0 && n.pointing_up == 0 && n.peak_speed == 0 && n.pause_fraction == 0));
  CHECK((n.speed_peaks > 0 && n.jerk > 0));
  // A style of your own: its name for people, all four features, no built-in rater.
  CHECK(StyleNoun("elated") == "elated");
  CHECK(DefaultFeatures("elated").size() == 4);
  CHECK_FALSE(HasBuiltinRater("elated"));
  CHECK_THROWS_WITH(BuiltinTraitWeights("elated"),
                    Catch::Contains("simulated raters know happy, sad, hesitant, nervous"));
  CHECK(StyleNouns() == nlohmann::json{{"happy", "happiness"},
                                       {"sad", "sadness"},
                                       {"hesitant", "hesitation"},
                                       {"nervous", "nervousness"}});
}
