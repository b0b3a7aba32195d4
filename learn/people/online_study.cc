#include "learn/people/online_study.h"

#include <algorithm>
#include <cstdio>
#include <random>

#include "core/fnv.h"
#include "learn/people/human_study.h"

namespace stylecost {
using nlohmann::json;

namespace {

// The {NAME} placeholders of a URL pattern.
std::vector<std::string> Placeholders(const std::string& p) {
  std::vector<std::string> out;
  for (size_t a = p.find('{'); a != std::string::npos; a = p.find('{', a + 1)) {
    const size_t b = p.find('}', a);
    if (b == std::string::npos) break;
    out.push_back(p.substr(a + 1, b - a - 1));
  }
  return out;
}

std::string UrlEncode(const std::string& s) {
  std::string o;
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      o += static_cast<char>(c);
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      o += buf;
    }
  }
  return o;
}

}  // namespace

std::string ApplyPlatformPreset(OnlineStudyConfig* c, bool require_id_given) {
  if (c->platform == "prolific") {
    if (c->id_params.empty()) c->id_params = {"PROLIFIC_PID", "STUDY_ID", "SESSION_ID"};
    if (c->completion_url.empty())
      c->completion_url = "https://app.prolific.com/submissions/complete?cc={code}";
    if (c->screenout_url.empty() && !c->screenout_code.empty())
      c->screenout_url = "https://app.prolific.com/submissions/complete?cc={code}";
    if (c->completion_code.empty())
      return "completion_code: Prolific gives each study its completion code (Study > "
             "Completion paths); copy it here";
    if (!require_id_given) c->require_id = true;
  } else if (c->platform == "mturk") {
    if (c->id_params.empty()) c->id_params = {"workerId", "assignmentId", "hitId", "turkSubmitTo"};
    if (c->completion_url.empty())
      c->completion_url =
          "{turkSubmitTo}/mturk/externalSubmit?assignmentId={assignmentId}&code={code}";
    if (c->screenout_url.empty()) c->screenout_url = c->completion_url;
    if (!require_id_given) c->require_id = true;
  }
  if (c->require_id && c->id_params.empty())
    return "require_id: needs id_params (the entry link's parameter with the participant's id)";
  for (const std::string& p : c->id_params)
    if (p.empty() || p.size() > 64 ||
        !std::all_of(p.begin(), p.end(), [](char ch) { return std::isalnum(ch) || ch == '_'; }) ||
        p == "s" || p == "token" || p == "participant")
      return "id_params: '" + p +
             "' is not a usable parameter name (letters, digits, _; not s, token or participant)";
  for (const auto* f : {&c->completion_url, &c->screenout_url})
    for (const std::string& name : Placeholders(*f))
      if (name != "code" &&
          std::find(c->id_params.begin(), c->id_params.end(), name) == c->id_params.end())
        return std::string(f == &c->completion_url ? "completion_url" : "screenout_url") + ": {" +
               name + "} is neither {code} nor one of id_params";
  if (!c->screenout_code.empty() && c->screenout_code == c->completion_code)
    return "screenout_code: must differ from completion_code (the platform tells them apart)";
  for (size_t i = 0; i < c->comprehension.size(); ++i) {
    const auto& q = c->comprehension[i];
    const std::string w = "comprehension[" + std::to_string(i) + "]";
    if (q.question.empty()) return w + ".question: expected a question";
    if (q.choices.size() < 2) return w + ".choices: expected at least 2 choices";
    if (q.answer < 0 || q.answer >= static_cast<int>(q.choices.size()))
      return w + ".answer: expected a choice index 0.." + std::to_string(q.choices.size() - 1);
  }
  return "";
}

std::string CheckCatchTrials(const OnlineStudyConfig& c, const std::vector<std::string>& styles,
                             const std::vector<std::string>& costs) {
  for (size_t i = 0; i < c.catch_trials.size(); ++i) {
    const CatchTrial& t = c.catch_trials[i];
    const std::string w = "catch_trials[" + std::to_string(i) + "]";
    if (t.kind != "identical" && t.kind != "instructed")
      return w + ".kind: expected identical or instructed, got '" + t.kind + "'";
    const bool ssd = t.cost == "ssd";
    if (!ssd && std::find(costs.begin(), costs.end(), t.cost) == costs.end())
      return w + ".cost: '" + t.cost + "' is not one of the run's costs";
    if (ssd && !t.style.empty())
      return w + ".style: SSD's motion has no style (leave style out or name a learned cost)";
    if (!ssd && std::find(styles.begin(), styles.end(), t.style) == styles.end())
      return w + ".style: '" + t.style + "' names no style of the run (a learned cost's motion " +
             "needs one)";
    if (t.kind == "instructed" && (t.choose < 1 || t.choose > 2))
      return w + ".choose: expected robot 1 or 2";
  }
  return "";
}

std::string ExitUrl(const std::string& pattern, const std::string& code, const json& entry) {
  std::string out;
  for (size_t i = 0; i < pattern.size();) {
    const size_t b = pattern[i] == '{' ? pattern.find('}', i) : std::string::npos;
    if (b == std::string::npos) {
      out += pattern[i++];
      continue;
    }
    const std::string name = pattern.substr(i + 1, b - i - 1);
    if (name == "code") {
      out += UrlEncode(code);
    } else if (entry.contains(name) && entry[name].is_string()) {
      const std::string v = entry[name];
      // turkSubmitTo is the URL's own start (https://www.mturk.com): kept as given.
      out += name == "turkSubmitTo" ? v : UrlEncode(v);
    }
    i = b + 1;
  }
  return out;
}

json AddCheckPages(const StudyDesign& d, const OnlineStudyConfig& c, int study, int number,
                   json pages) {
  if (c.catch_trials.empty() && (c.repeats == 0 || study != 1)) return pages;
  std::mt19937_64 rng(
      Fnv1a(d.seed, "online-checks/" + std::to_string(study) + "/" + std::to_string(number)));
  const std::string task = pages.empty() ? d.tasks.front() : pages[0]["task"].get<std::string>();
  std::string instance = pages.empty() ? "" : pages[0]["instance"].get<std::string>();
  // Repeats: the first `repeats` Study 1 pages again, their motions in another placement.
  json repeats = json::array();
  if (study == 1)
    for (int k = 0; k < c.repeats && k < static_cast<int>(pages.size()); ++k) {
      json p = pages[k];
      p["repeat_of"] = k;
      json ms = p["motions"];
      for (size_t tries = 0; tries < 8 && ms.size() > 1; ++tries) {
        std::shuffle(ms.begin(), ms.end(), rng);
        if (ms != p["motions"]) break;
      }
      p["motions"] = ms;
      repeats.push_back(p);
    }
  // Catch pages, each at its own spread position among the pages (never the first).
  const int n = static_cast<int>(pages.size());
  std::vector<std::pair<int, json>> inserts;
  for (size_t i = 0; i < c.catch_trials.size(); ++i) {
    const CatchTrial& t = c.catch_trials[i];
    const StudyDesign::Item* it = d.Find(task, instance, t.style, t.cost);
    for (size_t m = 0; !it && m < d.motions.size(); ++m)  // the task's first instance with it
      if (d.motions[m].task == task && d.motions[m].style == t.style && d.motions[m].cost == t.cost)
        it = &d.motions[m];
    if (!it) continue;  // CheckCatchTrials refused the configuration already
    const json clip = {{"video", it->video}, {"style", it->style}, {"cost", it->cost}};
    json page = {
        {"kind", "catch_" + t.kind}, {"task", it->task}, {"instance", it->instance}, {"check", i}};
    if (t.kind == "identical") {
      page["motions"] = json::array({clip, clip});
    } else {
      // Another motion beside it (SSD's, or the first other one), placement at random.
      json other = clip;
      for (const auto& m : d.motions)
        if (m.task == it->task && m.instance == it->instance && m.video != it->video) {
          other = {{"video", m.video}, {"style", m.style}, {"cost", m.cost}};
          break;
        }
      page["motions"] = std::uniform_int_distribution<int>(0, 1)(rng) ? json::array({other, clip})
                                                                      : json::array({clip, other});
      page["choose"] = t.choose - 1;
    }
    const int slots = std::max(1, n);
    const int lo = 1 + static_cast<int>(i) * slots / static_cast<int>(c.catch_trials.size());
    const int hi =
        std::max(lo, (static_cast<int>(i) + 1) * slots / static_cast<int>(c.catch_trials.size()));
    inserts.push_back({std::uniform_int_distribution<int>(lo, hi)(rng), page});
  }
  json out = json::array();
  size_t next = 0;
  std::stable_sort(inserts.begin(), inserts.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (int k = 0; k <= n; ++k) {
    while (next < inserts.size() && inserts[next].first == k) out.push_back(inserts[next++].second);
    if (k < n) out.push_back(pages[k]);
  }
  for (; next < inserts.size(); ++next) out.push_back(inserts[next].second);
  for (auto& r : repeats) out.push_back(r);
  return out;
}

std::string CheckCatchAnswer(const json& page, const json& a, bool* passed) {
  if (!a.is_object()) return "answer: expected a JSON object";
  const std::string kind = page["kind"];
  const char* field = kind == "catch_identical" ? "same" : "choice";
  for (const auto& [k, v] : a.items())
    if (k != field) return "answer." + k + ": unknown field (expected " + field + ")";
  if (kind == "catch_identical") {
    if (!a.contains("same") || !a["same"].is_boolean())
      return "answer.same: expected true or false";
    *passed = a["same"].get<bool>();
    return "";
  }
  const int n = static_cast<int>(page["motions"].size());
  if (!a.contains("choice") || !a["choice"].is_number_integer() ||
      a["choice"].get<long long>() < 0 || a["choice"].get<long long>() >= n)
    return "answer.choice: expected a motion index 0.." + std::to_string(n - 1);
  *passed = a["choice"].get<int>() == page["choose"].get<int>();
  return "";
}

std::string CheckViewing(const OnlineStudyConfig& c, const json& page, const json& v) {
  if (!v.is_object()) return "viewing: expected {plays, replays, ms}";
  for (const auto& [k, x] : v.items())
    if (k != "plays" && k != "replays" && k != "ms")
      return "viewing." + k + ": unknown field (expected plays, replays, ms)";
  const size_t n = page["motions"].size();
  if (!v.contains("plays") || !v["plays"].is_array() || v["plays"].size() != n)
    return "viewing.plays: expected " + std::to_string(n) + " play counts";
  for (size_t i = 0; i < n; ++i) {
    const json& p = v["plays"][i];
    if (!p.is_number_integer() || p.get<long long>() < 0 || p.get<long long>() > 100000)
      return "viewing.plays[" + std::to_string(i) + "]: expected a count 0..100000";
    if (p.get<int>() < c.min_plays)
      return "viewing.plays[" + std::to_string(i) + "]: robot " + std::to_string(i + 1) +
             "'s clip must play to its end " + std::to_string(c.min_plays) +
             " time(s) before you answer";
  }
  for (const char* k : {"replays", "ms"})
    if (!v.contains(k) || !v[k].is_number_integer() || v[k].get<long long>() < 0 ||
        v[k].get<long long>() > 86400000LL)
      return std::string("viewing.") + k + ": expected a non-negative integer";
  return "";
}

std::vector<int> GradeComprehension(const OnlineStudyConfig& c, const json& a, std::string* bad) {
  std::vector<int> wrong;
  bad->clear();
  if (!a.is_array() || a.size() != c.comprehension.size()) {
    *bad = "answers: expected " + std::to_string(c.comprehension.size()) + " choice indices";
    return wrong;
  }
  for (size_t i = 0; i < a.size(); ++i) {
    const int n = static_cast<int>(c.comprehension[i].choices.size());
    if (!a[i].is_number_integer() || a[i].get<long long>() < 0 || a[i].get<long long>() >= n) {
      *bad =
          "answers[" + std::to_string(i) + "]: expected a choice index 0.." + std::to_string(n - 1);
      return {};
    }
    if (a[i].get<int>() != c.comprehension[i].answer) wrong.push_back(static_cast<int>(i));
  }
  return wrong;
}

}  // namespace stylecost
