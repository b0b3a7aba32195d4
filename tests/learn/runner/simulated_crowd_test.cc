// learn/runner/simulated_study: the simulated crowd's careless participants (issue 28), caught by
// the catch trials and excluded; without them the studies are as before, draw for draw.
#include <catch2/catch.hpp>

#include "learn/runner/simulated_study.h"
#include "learn/runner/study_stats.h"

using namespace stylecost;

namespace {

std::vector<Stimulus> Stimuli() {
  std::vector<Stimulus> s;
  for (const char* inst : {"i1", "i2"}) {
    s.push_back({"carry", inst, "", "ssd", {1.0}});
    s.push_back({"carry", inst, "happy", "featurized", {-1.0}});
  }
  return s;
}

double ChosenFraction(const StudyResult& r) {
  int k = 0;
  for (const auto& c : r.choices) k += c.chosen_cost == "featurized";
  return r.choices.empty() ? 0 : static_cast<double>(k) / r.choices.size();
}

}  // namespace

TEST_CASE("simulated crowd: careless participants fail the catch trials and are excluded") {
  ParticipantConfig pc;
  pc.random_fraction = 0.3;
  const StudyResult r =
      RunStudies({"happy"}, {"featurized"}, {"carry"}, Stimuli(), 400, 10, pc, 7, 4, 2);
  int careless = 0, caught = 0, attentive_out = 0;
  for (const auto& p : r.study1_participants) {
    careless += p.careless;
    caught += p.careless && p.excluded;
    attentive_out += !p.careless && p.excluded;
    if (p.careless) CHECK(p.lapse == 1);
  }
  // ~120 careless; each fails a check with 1/2, so >= 2 of 4 with 11/16; an attentive one
  // (lapse 0.05) fails with 0.025 a check, >= 2 of 4 with 0.0036.
  CHECK(careless > 90);
  CHECK(careless < 150);
  CHECK(caught > 0.55 * careless);
  CHECK(caught < 0.82 * careless);
  CHECK(attentive_out <= 5);
  // The exclusions restore what the attentive participants see: the learned motion is chosen
  // more often among the included than among everyone.
  const StudyResult kept = Included(r);
  CHECK(kept.choices.size() < r.choices.size());
  CHECK(ChosenFraction(kept) > ChosenFraction(r) + 0.03);
  for (const auto& c : kept.choices)
    for (const auto& p : r.study1_participants)
      if (p.id == c.participant) CHECK_FALSE(p.excluded);
  // Attentive participants who miss the checks' instructions: excluded as often as the
  // careless (the rule's cost), their answers as good as anyone's.
  ParticipantConfig miss;
  miss.check_fail_fraction = 0.5;
  const StudyResult m =
      RunStudies({"happy"}, {"featurized"}, {"carry"}, Stimuli(), 400, 10, miss, 7, 4, 2);
  int missing = 0, missing_out = 0;
  for (const auto& p : m.study1_participants) {
    CHECK_FALSE(p.careless);
    missing += p.misses_checks;
    missing_out += p.misses_checks && p.excluded;
  }
  CHECK(missing > 160);
  CHECK(missing_out > 0.55 * missing);
  CHECK(missing_out < 0.82 * missing);
}

TEST_CASE("simulated crowd: without careless participants or checks the studies are unchanged") {
  const ParticipantConfig pc;  // random_fraction 0
  const StudyResult a = RunStudies({"happy"}, {"featurized"}, {"carry"}, Stimuli(), 30, 10, pc, 7);
  const StudyResult b =
      RunStudies({"happy"}, {"featurized"}, {"carry"}, Stimuli(), 30, 10, pc, 7, 3, 2);
  REQUIRE(a.ratings.size() == b.ratings.size());
  for (size_t i = 0; i < a.ratings.size(); ++i) CHECK(a.ratings[i].rating == b.ratings[i].rating);
  for (size_t i = 0; i < a.choices.size(); ++i)
    CHECK(a.choices[i].chosen_cost == b.choices[i].chosen_cost);
  for (size_t i = 0; i < a.ranks.size(); ++i) CHECK(a.ranks[i].position == b.ranks[i].position);
  for (const auto& p : a.study1_participants) CHECK_FALSE(p.careless);
}
