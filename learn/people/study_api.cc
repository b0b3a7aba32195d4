#include "learn/people/study_api.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <random>

#include "core/error.h"
#include "core/file_util.h"

namespace stylecost {
using nlohmann::json;

std::string RandomHex(int bytes) {
  std::random_device rd;  // /dev/urandom
  std::string s;
  char buf[4];
  for (int i = 0; i < bytes; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", static_cast<unsigned>(rd() & 0xff));
    s += buf;
  }
  return s;
}

namespace {

ApiReply Err(int status, const std::string& msg) { return {status, {{"error", msg}}}; }

double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A stored entry parameter: printable ASCII, at most 200 bytes (platform ids are hex or
// alphanumeric; turkSubmitTo is a URL).
bool GoodEntryValue(const std::string& v) {
  if (v.empty() || v.size() > 200) return false;
  for (unsigned char c : v)
    if (c < 0x21 || c > 0x7e || c == '"' || c == '<' || c == '>' || c == '\\') return false;
  return true;
}

}  // namespace

StudyApi::StudyApi(const StudyDesign& d, OnlineStudyConfig c, LabelDb* db)
    : d_(d), c_(std::move(c)), db_(db) {
  const std::string texts = std::string(STYLECOST_SOURCE_DIR) + "/assets/web/texts/";
  consent_html_ = ReadFile(c_.consent_file.empty() ? texts + "consent.html" : c_.consent_file);
  instructions_html_ =
      ReadFile(c_.instructions_file.empty() ? texts + "instructions.html" : c_.instructions_file);
}

double StudyApi::MinPageSeconds() const {
  const double clip =
      c_.seconds_per_clip > 0 ? c_.seconds_per_clip : std::max(0.0, d_.clip_seconds - 0.5);
  return c_.min_plays * clip;
}

std::string StudyApi::NewCode(bool screened_out) const {
  const std::string& fixed = screened_out ? c_.screenout_code : c_.completion_code;
  if (!fixed.empty()) return fixed;
  return (screened_out ? "SO-" : "") + RandomHex(4);
}

ApiReply StudyApi::Config(int study) const {
  json q = json::array();
  for (const auto& item : c_.comprehension)
    q.push_back({{"question", item.question}, {"choices", item.choices}});
  return {200,
          {{"study", study},
           {"platform", c_.platform},
           {"id_params", c_.id_params},
           {"require_id", c_.require_id},
           {"consent_html", consent_html_},
           {"instructions_html", instructions_html_},
           {"comprehension", q},
           {"min_plays", c_.min_plays},
           {"min_page_seconds", MinPageSeconds()}}};
}

json StudyApi::StateOf(const LabelDb::Participant& p) {
  const json plan = json::parse(p.plan);
  const int k = db_->PagesAnswered(p.id);
  const bool finished = !p.finished.empty();
  const bool comprehension = !c_.comprehension.empty() && p.comprehension_passed.empty();
  json s = {{"participant", p.id},
            {"study", p.study},
            {"stage", finished        ? "done"
                      : comprehension ? "comprehension"
                                      : "pages"},
            {"page_index", k},
            {"pages", plan.size()},
            {"page", nullptr},
            {"code", finished ? json(p.code) : json(nullptr)},
            {"outcome", finished ? json(p.outcome) : json(nullptr)},
            {"redirect", nullptr},
            {"resumed", p.resumed}};
  if (!finished && !comprehension && k < static_cast<int>(plan.size())) {
    s["page"] = PublicPage(d_, plan[k]);
    db_->PageServed(p.id, k);  // the first showing starts the page's viewing time
  }
  if (finished) {
    const std::string& url = p.outcome == "screened_out" && !c_.screenout_url.empty()
                                 ? c_.screenout_url
                                 : c_.completion_url;
    const json entry = json::parse(p.entry, nullptr, false);
    if (!url.empty()) s["redirect"] = ExitUrl(url, p.code, entry.is_object() ? entry : json());
  }
  return s;
}

ApiReply StudyApi::Start(const json& b) {
  if (!b.contains("study") || !b["study"].is_number_integer() ||
      (b["study"] != 1 && b["study"] != 2))
    return Err(400, "study: expected 1 or 2");
  const int study = b["study"];
  json entry = json::object();
  if (b.contains("entry")) {
    if (!b["entry"].is_object()) return Err(400, "entry: expected an object of link parameters");
    for (const auto& [k, v] : b["entry"].items()) {
      if (std::find(c_.id_params.begin(), c_.id_params.end(), k) == c_.id_params.end())
        continue;  // other parameters of the link are not stored
      if (!v.is_string() || !GoodEntryValue(v.get<std::string>()))
        return Err(400, "entry." + k + ": expected 1-200 printable characters");
      entry[k] = v;
    }
  }
  std::string external;
  if (!c_.id_params.empty() && entry.contains(c_.id_params[0]))
    external = entry[c_.id_params[0]].get<std::string>();
  if (c_.require_id && external.empty())
    return Err(400, "entry." + (c_.id_params.empty() ? std::string("id") : c_.id_params[0]) +
                        ": this study's link must carry your " + c_.platform +
                        " id; open the study from the platform's page");
  if (c_.platform == "mturk" && entry.value("assignmentId", "") == "ASSIGNMENT_ID_NOT_AVAILABLE")
    return Err(409, "assignmentId: this is the HIT's preview; accept the HIT to start");
  const auto p = db_->NewParticipant(
      study, RandomHex(8),
      [&](int n) { return AddCheckPages(d_, c_, study, n, StudyPlan(d_, study, n)).dump(); },
      external, entry.dump());
  return {200, StateOf(p)};
}

ApiReply StudyApi::State(const std::string& participant) {
  const auto p = db_->FindParticipant(participant);
  if (!p) return Err(404, "participant: no such participant");
  return {200, StateOf(*p)};
}

ApiReply StudyApi::Comprehension(const json& b) {
  if (!b.contains("participant") || !b["participant"].is_string())
    return Err(400, "participant: expected a participant id (text)");
  const auto p = db_->FindParticipant(b["participant"]);
  if (!p) return Err(404, "participant: no such participant");
  if (c_.comprehension.empty()) return Err(409, "this study has no comprehension check");
  std::string bad;
  const std::vector<int> wrong = GradeComprehension(c_, b.value("answers", json()), &bad);
  if (!bad.empty()) return Err(400, bad);
  const int tries = db_->RecordComprehension(p->id, b["answers"].dump(), wrong.empty());
  json s = StateOf(*db_->FindParticipant(p->id));
  s["comprehension"] = {{"passed", wrong.empty()}, {"wrong", wrong}, {"tries", tries}};
  return {200, s};
}

ApiReply StudyApi::Answer(const json& b) {
  if (!b.contains("participant") || !b["participant"].is_string())
    return Err(400, "participant: expected a participant id (text)");
  const auto p = db_->FindParticipant(b["participant"]);
  if (!p) return Err(404, "participant: no such participant");
  if (!p->finished.empty()) return Err(409, "participant: already finished");
  if (!c_.comprehension.empty() && p->comprehension_passed.empty())
    return Err(409, "comprehension: answer the comprehension questions first");
  if (!b.contains("page") || !b["page"].is_number_integer())
    return Err(400, "page: expected a page index");
  const json plan = json::parse(p->plan);
  const long long page = b["page"].get<long long>();  // not an int: 2^40 is not page 0
  if (page < 0 || page >= static_cast<long long>(plan.size()))
    return Err(404, "page: no page " + std::to_string(page));
  const int k = static_cast<int>(page);
  const json& pg = plan[k];
  const std::string kind = pg["kind"];
  const json answer = b.value("answer", json());
  bool passed = true;
  const bool check = kind.rfind("catch_", 0) == 0;
  const std::string bad =
      check ? CheckCatchAnswer(pg, answer, &passed) : CheckPageAnswer(d_, pg, answer);
  if (!bad.empty()) return Err(400, bad);
  json viewing = b.value("viewing", json());
  if (c_.min_plays > 0 || !viewing.is_null()) {
    if (const std::string v = CheckViewing(c_, pg, viewing); !v.empty()) return Err(400, v);
  } else {
    viewing = json::object();
  }
  const int answered = db_->PagesAnswered(p->id);
  if (k == answered && c_.min_plays > 0) {
    const double open = Now() - db_->PageServed(p->id, k);
    if (open + 1e-3 < MinPageSeconds()) {
      char msg[160];
      std::snprintf(msg, sizeof msg,
                    "viewing: the page was open %.1f s; watch each clip to its end (%.1f s) "
                    "before you answer",
                    open, MinPageSeconds());
      return Err(400, msg);
    }
  }
  // Finishing: the last page, or the check that excludes the participant (screen_out).
  const int failed = db_->FailedChecks(p->id) + (check && !passed ? 1 : 0);
  const bool screened = c_.screen_out && !c_.catch_trials.empty() &&
                        failed >= c_.exclude_after_failed && check && !passed;
  const bool last = k + 1 == static_cast<int>(plan.size());
  const std::string code = screened || last ? NewCode(screened) : "";
  switch (db_->AnswerPage(p->id, k, answer.dump(), viewing.dump(), check ? (passed ? 1 : 0) : -1,
                          code, screened ? "screened_out" : "complete")) {
    case AnswerStatus::kOk:
      break;
    case AnswerStatus::kAlreadyAnswered:
      return Err(409, "page " + std::to_string(k) + ": already answered");
    default:
      return Err(409, "page " + std::to_string(k) + ": answer the pages in order");
  }
  return {200, StateOf(*db_->FindParticipant(p->id))};
}

ApiReply StudyApi::Dashboard() {
  std::map<std::string, int> failed;
  std::map<std::string, int> answered;
  for (const auto& a : db_->PageAnswers()) {
    ++answered[a.participant];
    failed[a.participant] += a.passed == 0;
  }
  json studies = json::object(), people = json::array();
  for (const auto& p : db_->Participants()) {
    json& s = studies[std::to_string(p.study)];
    if (s.is_null())
      s = {{"started", 0},      {"finished", 0},    {"complete", 0},
           {"screened_out", 0}, {"in_progress", 0}, {"failing_checks", 0}};
    s["started"] = s["started"].get<int>() + 1;
    const bool done = !p.finished.empty();
    s[done ? "finished" : "in_progress"] = s[done ? "finished" : "in_progress"].get<int>() + 1;
    if (done)
      s[p.outcome == "screened_out" ? "screened_out" : "complete"] =
          s[p.outcome == "screened_out" ? "screened_out" : "complete"].get<int>() + 1;
    const bool failing = !c_.catch_trials.empty() && failed[p.id] >= c_.exclude_after_failed;
    if (failing) s["failing_checks"] = s["failing_checks"].get<int>() + 1;
    people.push_back({{"study", p.study},
                      {"number", p.number},
                      {"external_id", p.external_id},
                      {"pages_answered", answered[p.id]},
                      {"pages", json::parse(p.plan).size()},
                      {"checks_failed", failed[p.id]},
                      {"excluded", failing},
                      {"comprehension_tries", p.comprehension_tries},
                      {"outcome", p.outcome.empty() ? "in progress" : p.outcome},
                      {"code", p.code},
                      {"started", p.started},
                      {"finished", p.finished}});
  }
  return {200, {{"studies", studies}, {"participants", people}}};
}

}  // namespace stylecost
