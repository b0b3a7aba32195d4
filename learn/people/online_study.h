// Studies with crowd participants online (issue 28): how a participant enters (the platform's
// ids from the entry link), the checks every crowd study needs (a comprehension check after the
// instructions, catch trials, repeated pages for test-retest, forced viewing) and how they leave
// (the platform's completion URL with the completion code, or the screen-out code).
//
// Configured in the experiment file's `online:` section (learn/runner/online_config.h reads it;
// experiments/README.md lists the keys) or `stylecost study RUN_DIR --online FILE`. Defaults
// follow the platforms' guidance: Prolific's attention-check policy (instructed-response and
// factual checks only, a participant may be rejected after failing two; comprehension checks
// are never grounds for rejection, retries allowed) and MTurk's ExternalQuestion conventions.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config_rule.h"

namespace stylecost {

struct StudyDesign;

struct ComprehensionItem {
  std::string question;
  std::vector<std::string> choices;
  int answer = 0;  // index into choices
};

// A catch trial (an attention check) inserted into every participant's pages.
//   identical:  the same clip twice, "Do these two robots move the same way?" (correct: yes)
//   instructed: two clips and "To show that you read the questions, choose Robot K"
// Both are fair checks in Prolific's sense: a clear instruction or a factual question.
struct CatchTrial {
  std::string kind = "identical";  // identical | instructed
  std::string style;               // the clip: this style's motion ("" for SSD's) ...
  std::string cost = "ssd";        // ... of this cost, on the participant's task
  int choose = 2;                  // instructed: the robot to choose (1-based)
};

struct OnlineStudyConfig {
  std::string platform = "none";  // none | prolific | mturk: the presets below
  // The entry link's parameters that are stored with the participant; the first is the
  // participant's id (one attempt per id and study: a second entry resumes). Preset: prolific
  // PROLIFIC_PID, STUDY_ID, SESSION_ID; mturk workerId, assignmentId, hitId, turkSubmitTo.
  std::vector<std::string> id_params;
  bool require_id = false;  // refuse entry without the id (preset: true for prolific, mturk)
  // Where the finish page sends the participant; {code} and {PARAM} (an entry parameter) are
  // substituted. Preset: prolific https://app.prolific.com/submissions/complete?cc={code};
  // mturk {turkSubmitTo}/mturk/externalSubmit?assignmentId={assignmentId}&code={code}.
  std::string completion_url, screenout_url;
  // The platform's codes (Prolific gives each study one); empty: a random code per participant.
  std::string completion_code, screenout_code;
  // Texts the researcher edits: HTML fragments, paths relative to the experiment file (the
  // manifest records them absolute). Empty: the built-in texts.
  std::string consent_file, instructions_file;
  std::vector<ComprehensionItem> comprehension;
  std::vector<CatchTrial> catch_trials;
  int exclude_after_failed = 2;  // failed catch trials that exclude a participant at export
  bool screen_out = true;        // end the study with the screen-out code once excluded
  int repeats = 0;               // Study 1 pages shown again at the end (test-retest)
  int min_plays = 1;             // each clip plays this often before answers are accepted
  // The labeling page (stylecost label): a crowd labeler is done after this many answers and
  // gets the completion code and URL (0: no quota, no code; they label until the run is done).
  int labels_per_person = 0;
  int seconds_per_clip = 0;  // > 0: the page must be open this long per play (default: the
                             // motion's duration, less 0.5 s for the browser's start-up)

  // The scalar fields (the lists are read by learn/runner/online_config.cc).
  template <class V>
  void Visit(V& v) {
    v.OneOf("platform", platform, {"none", "prolific", "mturk"});
    v("id_params", id_params);
    v("require_id", require_id);
    v("completion_url", completion_url);
    v("screenout_url", screenout_url);
    v("completion_code", completion_code);
    v("screenout_code", screenout_code);
    v("consent_file", consent_file);
    v("instructions_file", instructions_file);
    v("exclude_after_failed", exclude_after_failed, Rule::AtLeast(1));
    v("screen_out", screen_out);
    v("repeats", repeats, Rule::AtLeast(0));
    v("min_plays", min_plays, Rule::AtLeast(0));
    v("seconds_per_clip", seconds_per_clip, Rule::AtLeast(0));
    v("labels_per_person", labels_per_person, Rule::AtLeast(0));
  }
};

// Fills what the platform preset gives and the researcher left empty (id_params, require_id,
// completion_url, screenout_url). Returns "" or "field: what is wrong" (a platform that
// needs a field left empty, a URL placeholder naming no entry parameter).
std::string ApplyPlatformPreset(OnlineStudyConfig* c, bool require_id_given);

// "" or "catch_trials[i].style: ..." when a catch trial names no motion of the run's design.
std::string CheckCatchTrials(const OnlineStudyConfig& c, const std::vector<std::string>& styles,
                             const std::vector<std::string>& costs);

// The completion (or screen-out) URL with {code} and the entry's parameters substituted (each
// URL-encoded); "" when none is configured.
std::string ExitUrl(const std::string& pattern, const std::string& code,
                    const nlohmann::json& entry);

// The participant's pages with the checks added: catch trials at spread positions (never
// first), `repeats` Study 1 pages again at the end (another placement; "repeat_of" names the
// first showing). Deterministic in (design seed, study, number).
nlohmann::json AddCheckPages(const StudyDesign& d, const OnlineStudyConfig& c, int study,
                             int number, nlohmann::json pages);

// A catch page's answer: "" or what is wrong; *passed says whether it passed the check.
//   identical: {"same": true | false}; instructed: {"choice": i}
std::string CheckCatchAnswer(const nlohmann::json& page, const nlohmann::json& answer,
                             bool* passed);

// The viewing record every page's answer carries: {"plays": [n per clip], "replays": n,
// "ms": time on the page}. "" or what is wrong ("viewing.plays[1]: the clip must play ...").
std::string CheckViewing(const OnlineStudyConfig& c, const nlohmann::json& page,
                         const nlohmann::json& viewing);

// Comprehension answers ([choice index per item]): the indices of the wrong ones, or the
// error in *bad.
std::vector<int> GradeComprehension(const OnlineStudyConfig& c, const nlohmann::json& answers,
                                    std::string* bad);

}  // namespace stylecost
