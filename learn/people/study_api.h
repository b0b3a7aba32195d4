// What the study pages' requests do (learn/people/label_server.h maps the routes here), apart
// from HTTP so that the tests drive it directly:
//   GET  /api/study/config?s=1|2              -> Config: texts, id parameters, comprehension
//                                                questions (not their answers), min_plays
//   POST /api/study/start {study, entry}      -> Start: a participant, or the same one again
//                                                for a known platform id (resumed: true)
//   GET  /api/study/state?participant=ID      -> State: {stage, page_index, pages, page,
//                                                code, outcome, redirect}
//   POST /api/study/comprehension {participant, answers: [i...]} -> {passed, wrong, tries}
//   POST /api/study/answer {participant, page, answer, viewing}
// stage: "comprehension" until it is passed, "pages", then "done". The code exists only once
// the last answer is committed (the same transaction); a participant who fails
// exclude_after_failed catch trials is screened out there and then when screen_out is set.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "learn/people/human_study.h"
#include "learn/people/label_db.h"
#include "learn/people/online_study.h"

namespace stylecost {

// bytes random bytes (/dev/urandom) as hex.
std::string RandomHex(int bytes);

struct ApiReply {
  int status = 200;
  nlohmann::json body;  // {"error": "..."} when status >= 400
};

class StudyApi {
 public:
  // The texts are read now (InputError naming a missing file).
  StudyApi(const StudyDesign& d, OnlineStudyConfig c, LabelDb* db);
  ApiReply Config(int study) const;
  ApiReply Start(const nlohmann::json& body);
  ApiReply State(const std::string& participant);
  ApiReply Comprehension(const nlohmann::json& body);
  ApiReply Answer(const nlohmann::json& body);
  // The operator's view: per study started / finished / complete / screened out / failing
  // checks, and every participant (platform id, pages, checks, outcome, code, times).
  ApiReply Dashboard();
  const OnlineStudyConfig& config() const { return c_; }
  // The page must be open this long before its answer counts, s.
  double MinPageSeconds() const;

 private:
  nlohmann::json StateOf(const LabelDb::Participant& p);
  std::string NewCode(bool screened_out) const;
  const StudyDesign& d_;
  OnlineStudyConfig c_;
  LabelDb* db_;
  std::string consent_html_, instructions_html_;
};

}  // namespace stylecost
