// The paper's user studies with people (Section III), served by `stylecost study RUN_DIR`:
// the pages each participant sees, checks of their answers, and the export of the answers to
// the CSV files tools/cli/report.py analyses like the simulated study's.
//
// Study 1 (task between subjects: participant n sees task (n - 1) mod #tasks): one page per
// style and held-out instance with the motions of every learned cost and SSD; for each motion
// a free response ("What style or emotion would you attribute to this robot?") and a 7-point
// rating of every style; then the forced choice of the most [style] motion. Study 2 (all
// within): one page per held-out instance and learned cost with that cost's motion of every
// style plus SSD, ranked from most to least [style] for each style. Page order is shuffled per
// participant; the motions' positions rotate with the participant and page (a Latin square),
// so each cost appears equally often in each position.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace stylecost {

struct StudyDesign {
  std::string run_dir, name;
  uint64_t seed = 1;
  double clip_seconds = 0;  // each stimulus's motion duration (the run's duration), s
  std::vector<std::string> styles, learned_costs, tasks;
  struct Item {
    std::string task, instance, style, cost, video;  // style "" for SSD; video relative
  };
  std::vector<Item> motions;
  std::set<std::string> videos;  // the stimuli's videos, relative to the run directory
  // Participants see each video under an opaque name ("stimuli/3f2a....mp4") that does not tell
  // which cost made it; Resolve maps it back ("" when it names no stimulus).
  std::string PublicName(const std::string& video) const;
  std::string Resolve(const std::string& public_name) const;
  const Item* Find(const std::string& task, const std::string& instance, const std::string& style,
                   const std::string& cost) const;
};

// Reads RUN_DIR/manifest.json and metrics.json. Throws InputError when the run is not complete
// or has no videos (run it with --video study).
StudyDesign LoadStudyDesign(const std::string& run_dir);

// The pages of participant `number` (1, 2, ...) of study 1 or 2, as JSON: an array of pages,
// each {kind, task, instance, style (study 1), set_cost (study 2), motions: [{video, style,
// cost}]}. Deterministic in (design seed, study, number).
nlohmann::json StudyPlan(const StudyDesign& d, int study, int number);

// What the browser sees of a page: videos and questions, not which cost made which motion.
nlohmann::json PublicPage(const StudyDesign& d, const nlohmann::json& page);

// Checks a page's answer; returns "" or what is wrong ("ratings[1].sad: expected 1..7").
// Catch pages: learn/people/online_study.h CheckCatchAnswer.
//   study 1: {"free": [text per motion], "ratings": [{style: 1..7} per motion], "choice": i}
//   study 2: {"ranks": {style: [motion indices, most to least]}}
std::string CheckPageAnswer(const StudyDesign& d, const nlohmann::json& page,
                            const nlohmann::json& answer);

// Writes RUN_DIR/human/{participants, study1_ratings, study1_choices, study1_free,
// study2_ranks}.csv from the database (finished participants in the analysis files, everyone in
// participants.csv). Returns the files written, relative to the run directory.
// Online studies (learn/people/online_study.h) add human/checks.csv (each catch trial),
// human/viewing.csv (time, plays and placement of every page) and human/retest.csv (each repeated
// page beside its first showing); participants who failed `exclude_after_failed` catch trials
// are left out of the analysis files (participants.csv says who and why). Catch and repeated
// pages never enter the analysis files.
struct ExportSummary {
  std::vector<std::string> files;
  int study1_finished = 0, study2_finished = 0, unfinished = 0, excluded = 0;
  // {participants, finished, excluded, screened_out, checks: {answered, failed},
  //  comprehension_tries: [per participant who tried], retest: {pairs, same_choice, rating_mad}}
  nlohmann::json crowd;
};
struct OnlineStudyConfig;
ExportSummary ExportStudies(const StudyDesign& d, const std::string& db_path,
                            const OnlineStudyConfig& online);

}  // namespace stylecost
