#include "learn/people/human_study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <random>

#include "core/error.h"
#include "core/file_util.h"
#include "core/fnv.h"
#include "learn/people/label_db.h"
#include "learn/people/online_study.h"
#include "learn/styles.h"

namespace stylecost {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string Csv(const std::string& s) {  // RFC 4180 quoting when needed
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

// Rotates v by r positions.
json Rotate(const json& v, size_t r) {
  json o = json::array();
  for (size_t i = 0; i < v.size(); ++i) o.push_back(v[(i + r) % v.size()]);
  return o;
}

}  // namespace

const StudyDesign::Item* StudyDesign::Find(const std::string& task, const std::string& instance,
                                           const std::string& style,
                                           const std::string& cost) const {
  for (const Item& m : motions)
    if (m.task == task && m.instance == instance && m.style == style && m.cost == cost) return &m;
  return nullptr;
}

std::string StudyDesign::PublicName(const std::string& video) const {
  char buf[40];
  std::snprintf(buf, sizeof buf, "stimuli/%016llx.mp4",
                static_cast<unsigned long long>(Fnv1a(seed ^ 0x5bd1e995ULL, video)));
  return buf;
}

std::string StudyDesign::Resolve(const std::string& public_name) const {
  for (const std::string& v : videos)
    if (PublicName(v) == public_name) return v;
  return "";
}

StudyDesign LoadStudyDesign(const std::string& run_dir) {
  StudyDesign d;
  d.run_dir = run_dir;
  const std::string mf = run_dir + "/manifest.json";
  if (!PathExists(mf))
    throw InputError(run_dir + ": not a stylecost run directory (no manifest.json)");
  const json m = ReadJsonFile(mf, "the run's manifest");
  const std::string status = JsonTextOr(m, "status", "?");
  if (status != "complete")
    throw InputError(mf + ": status: the run is '" + status +
                     "', expected complete: finish it with stylecost run first");
  const json metrics = ReadJsonFile(run_dir + "/metrics.json", "the run's metrics");
  try {
    const json& cfg = m.at("config");
    d.name = cfg.at("name").get<std::string>();
    d.seed = cfg.at("seed").get<uint64_t>();
    d.clip_seconds = cfg.value("duration", 0.0);
    for (const auto& s : cfg.at("styles")) d.styles.push_back(s.at("name").get<std::string>());
    for (const auto& c : cfg.at("costs"))
      if (c.get<std::string>() != "ssd") d.learned_costs.push_back(c.get<std::string>());
    for (const auto& x : metrics.at("motions")) {
      StudyDesign::Item it;
      it.task = x.at("task").get<std::string>();
      it.instance = x.at("instance").get<std::string>();
      it.style = x.at("style").is_null() ? "" : x.at("style").get<std::string>();
      it.cost = x.at("cost").get<std::string>();
      it.video = x.value("video", "");
      if (std::find(d.tasks.begin(), d.tasks.end(), it.task) == d.tasks.end())
        d.tasks.push_back(it.task);
      d.motions.push_back(it);
    }
  } catch (const json::exception& e) {
    throw InputError(run_dir + ": manifest.json or metrics.json: " + e.what());
  }
  for (const auto& it : d.motions) {
    if (it.video.empty() || !PathExists(run_dir + "/" + it.video))
      throw InputError(run_dir + ": motion " + it.task + "/" + it.instance + " " +
                       (it.style.empty() ? "ssd" : it.style + "_" + it.cost) +
                       " has no video: the study shows videos; run the experiment again with "
                       "--video study (learning is reused)");
    d.videos.insert(it.video);
  }
  if (d.learned_costs.empty() || d.styles.empty() || d.motions.empty())
    throw InputError(run_dir + ": the run has no learned costs to study");
  return d;
}

json StudyPlan(const StudyDesign& d, int study, int number) {
  std::mt19937_64 rng(
      Fnv1a(d.seed, "human-study/" + std::to_string(study) + "/" + std::to_string(number)));
  json pages = json::array();
  auto motion = [&](const StudyDesign::Item* it) {
    return json{{"video", it->video}, {"style", it->style}, {"cost", it->cost}};
  };
  // Instances per task, in the run's order.
  std::map<std::string, std::vector<std::string>> inst;
  for (const auto& m : d.motions) {
    auto& v = inst[m.task];
    if (std::find(v.begin(), v.end(), m.instance) == v.end()) v.push_back(m.instance);
  }
  if (study == 1) {
    const std::string task = d.tasks[(number - 1) % d.tasks.size()];
    for (const std::string& s : d.styles)
      for (const std::string& i : inst[task]) {
        json ms = json::array();
        for (const std::string& c : d.learned_costs)
          if (const auto* it = d.Find(task, i, s, c)) ms.push_back(motion(it));
        if (const auto* it = d.Find(task, i, "", "ssd")) ms.push_back(motion(it));
        pages.push_back(
            {{"kind", "study1"}, {"task", task}, {"instance", i}, {"style", s}, {"motions", ms}});
      }
  } else {
    for (const std::string& task : d.tasks)
      for (const std::string& i : inst[task])
        for (const std::string& c : d.learned_costs) {
          json ms = json::array();
          for (const std::string& s : d.styles)
            if (const auto* it = d.Find(task, i, s, c)) ms.push_back(motion(it));
          if (const auto* it = d.Find(task, i, "", "ssd")) ms.push_back(motion(it));
          pages.push_back({{"kind", "study2"},
                           {"task", task},
                           {"instance", i},
                           {"set_cost", c},
                           {"motions", ms}});
        }
  }
  std::vector<size_t> order(pages.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::shuffle(order.begin(), order.end(), rng);
  json out = json::array();
  for (size_t k = 0; k < order.size(); ++k) {
    json p = pages[order[k]];
    p["motions"] =
        Rotate(p["motions"], (number - 1 + k) % std::max<size_t>(1, p["motions"].size()));
    out.push_back(p);
  }
  return out;
}

json PublicPage(const StudyDesign& d, const json& page) {
  json videos = json::array();
  for (const auto& m : page["motions"]) videos.push_back(d.PublicName(m["video"]));
  json nouns = json::object();  // what people rate: "the happiness of robot 1"
  for (const std::string& s : d.styles) nouns[s] = StyleNoun(s);
  json p = {{"kind", page["kind"]}, {"videos", videos}, {"styles", d.styles}, {"nouns", nouns}};
  if (page["kind"] == "study1") {
    p["style"] = page["style"];
    p["free_question"] = "What style or emotion would you attribute to this robot?";
  } else if (page["kind"] == "catch_identical") {
    p["question"] = "Do these two robots move the same way?";
  } else if (page["kind"] == "catch_instructed") {
    p["question"] = "To show that you read the questions, choose Robot " +
                    std::to_string(page["choose"].get<int>() + 1) + ".";
  }
  return p;
}

std::string CheckPageAnswer(const StudyDesign& d, const json& page, const json& a) {
  if (!a.is_object()) return "answer: expected a JSON object";
  const size_t n = page["motions"].size();
  if (page["kind"] == "study1") {
    for (const auto& [k, v] : a.items())
      if (k != "free" && k != "ratings" && k != "choice")
        return "answer." + k + ": unknown field (expected free, ratings, choice)";
    if (!a.contains("free") || !a["free"].is_array() || a["free"].size() != n)
      return "answer.free: expected " + std::to_string(n) + " texts";
    for (size_t i = 0; i < n; ++i)
      if (!a["free"][i].is_string() || a["free"][i].get<std::string>().size() > 2000)
        return "answer.free[" + std::to_string(i) + "]: expected a text of at most 2000 bytes";
    if (!a.contains("ratings") || !a["ratings"].is_array() || a["ratings"].size() != n)
      return "answer.ratings: expected " + std::to_string(n) + " objects";
    for (size_t i = 0; i < n; ++i) {
      const json& r = a["ratings"][i];
      const std::string w = "answer.ratings[" + std::to_string(i) + "]";
      if (!r.is_object() || r.size() != d.styles.size())
        return w + ": expected a rating of each of " + std::to_string(d.styles.size()) + " styles";
      for (const std::string& s : d.styles)
        if (!r.contains(s) || !r[s].is_number_integer() || r[s].get<long long>() < 1 ||
            r[s].get<long long>() > 7)  // long long: 2^32 + 4 is not 4
          return w + "." + s + ": expected an integer 1..7";
    }
    if (!a.contains("choice") || !a["choice"].is_number_integer() ||
        a["choice"].get<long long>() < 0 ||
        a["choice"].get<long long>() >= static_cast<long long>(n))
      return "answer.choice: expected a motion index 0.." + std::to_string(n - 1);
    return "";
  }
  for (const auto& [k, v] : a.items())
    if (k != "ranks") return "answer." + k + ": unknown field (expected ranks)";
  if (!a.contains("ranks") || !a["ranks"].is_object() || a["ranks"].size() != d.styles.size())
    return "answer.ranks: expected a ranking for each of " + std::to_string(d.styles.size()) +
           " styles";
  for (const std::string& s : d.styles) {
    const std::string w = "answer.ranks." + s;
    if (!a["ranks"].contains(s) || !a["ranks"][s].is_array() || a["ranks"][s].size() != n)
      return w + ": expected " + std::to_string(n) + " motion indices";
    std::vector<int> seen(n, 0);
    for (const auto& v : a["ranks"][s]) {
      if (!v.is_number_integer() || v.get<long long>() < 0 ||
          v.get<long long>() >= static_cast<long long>(n) || seen[v.get<int>()]++)
        return w + ": expected each motion index 0.." + std::to_string(n - 1) + " once";
    }
  }
  return "";
}

namespace {

// ISO 8601 UTC ("2026-12-22T08:11:04.123Z") as Unix s; 0 when malformed.
double UnixOf(const std::string& iso) {
  std::tm tm{};
  const char* rest = strptime(iso.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
  if (!rest) return 0;
  double frac = 0;
  if (*rest == '.') frac = std::atof(rest);
  return static_cast<double>(timegm(&tm)) + frac;
}

std::string Fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

ExportSummary ExportStudies(const StudyDesign& d, const std::string& db_path,
                            const OnlineStudyConfig& online) {
  LabelDb db(db_path);
  ExportSummary out;
  const auto parts = db.Participants();
  const auto answers = db.PageAnswers();
  std::map<std::string, std::vector<const LabelDb::PageAnswer*>> by;
  for (const auto& a : answers) by[a.participant].push_back(&a);
  std::string pcsv =
      "study,participant,id,external_id,entry,started,finished,outcome,code,comprehension_tries,"
      "checks_passed,checks_failed,excluded,pages_answered,pages\n";
  std::string r1 =
      "participant,task,instance,group_style,cost,motion_style,rated_style,rating,position\n";
  std::string c1 = "participant,task,instance,style,chosen_cost\n";
  std::string f1 = "participant,task,instance,group_style,cost,motion_style,position,response\n";
  std::string r2 =
      "participant,task,instance,set_cost,ranked_style,motion_cost,motion_style,position,score\n";
  std::string checks = "study,participant,page,kind,task,instance,passed,answer\n";
  std::string viewing =
      "study,participant,page,kind,repeat_of,seconds_open,page_ms,min_plays,replays,placement\n";
  std::string retest =
      "participant,task,instance,style,first_page,repeat_page,first_choice,repeat_choice,"
      "same_choice,rating_mean_abs_diff\n";
  int screened = 0, checks_answered = 0, checks_failed = 0, retest_pairs = 0, retest_same = 0;
  double retest_mad = 0;
  json tries = json::array();
  for (const auto& p : parts) {
    const json plan = json::parse(p.plan);
    const auto& ans = by[p.id];
    if (p.comprehension_tries > 0) tries.push_back(p.comprehension_tries);
    screened += p.outcome == "screened_out";
    int passed = 0, failed = 0;
    for (const auto* a : ans) {
      if (a->passed == 1) ++passed;
      if (a->passed == 0) ++failed;
    }
    checks_answered += passed + failed;
    checks_failed += failed;
    const bool excluded = !online.catch_trials.empty() && failed >= online.exclude_after_failed;
    const std::string pn = std::to_string(p.number), sn = std::to_string(p.study);
    pcsv += sn + "," + pn + "," + Csv(p.id) + "," + Csv(p.external_id) + "," + Csv(p.entry) + "," +
            p.started + "," + p.finished + "," + p.outcome + "," + Csv(p.code) + "," +
            std::to_string(p.comprehension_tries) + "," + std::to_string(passed) + "," +
            std::to_string(failed) + "," + (excluded ? "1" : "0") + "," +
            std::to_string(ans.size()) + "," + std::to_string(plan.size()) + "\n";
    for (const auto* a : ans) {
      const json& page = plan.at(a->page);
      const json v = json::parse(a->viewing, nullptr, false);
      int min_plays = 0;
      if (v.is_object() && v.contains("plays") && v["plays"].is_array() && !v["plays"].empty()) {
        min_plays = 1 << 30;
        for (const auto& x : v["plays"]) min_plays = std::min(min_plays, x.get<int>());
      }
      std::string placement;
      for (const auto& m : page["motions"])
        placement += (placement.empty() ? "" : ";") +
                     (m["style"].get<std::string>().empty()
                          ? std::string("ssd")
                          : m["style"].get<std::string>() + "_" + m["cost"].get<std::string>());
      const double open = a->served > 0 ? UnixOf(a->time) - a->served : -1;
      viewing +=
          sn + "," + pn + "," + std::to_string(a->page) + "," + page["kind"].get<std::string>() +
          "," + (page.contains("repeat_of") ? std::to_string(page["repeat_of"].get<int>()) : "") +
          "," + (open >= 0 ? Fixed(open, 3) : "") + "," +
          (v.is_object() && v.contains("ms") ? std::to_string(v["ms"].get<long long>()) : "") +
          "," + (v.is_object() && v.contains("plays") ? std::to_string(min_plays) : "") + "," +
          (v.is_object() && v.contains("replays") ? std::to_string(v["replays"].get<long long>())
                                                  : "") +
          "," + placement + "\n";
      if (a->passed >= 0)
        checks += sn + "," + pn + "," + std::to_string(a->page) + "," +
                  page["kind"].get<std::string>() + "," + page["task"].get<std::string>() + "," +
                  page["instance"].get<std::string>() + "," + std::to_string(a->passed) + "," +
                  Csv(a->json) + "\n";
    }
    if (p.finished.empty()) {
      ++out.unfinished;
      continue;
    }
    if (excluded) {
      ++out.excluded;
      continue;
    }
    (p.study == 1 ? out.study1_finished : out.study2_finished)++;
    std::map<int, json> first_answers;  // page -> answer, for the repeats
    for (const auto* a : ans) {
      const json& page = plan.at(a->page);
      const std::string kind = page["kind"];
      const json ja = json::parse(a->json);
      if (kind.rfind("catch_", 0) == 0) continue;
      const json& ms = page["motions"];
      const std::string task = page["task"], instance = page["instance"];
      if (page.contains("repeat_of")) {
        const int f = page["repeat_of"];
        if (!first_answers.count(f)) continue;
        const json& fa = first_answers[f];
        const json& fms = plan.at(f)["motions"];
        // The same motions in another placement: compare by video.
        auto cost_of = [](const json& m) { return m["video"].get<std::string>(); };
        const std::string c0 = cost_of(fms[fa["choice"].get<int>()]);
        const std::string c1r = cost_of(ms[ja["choice"].get<int>()]);
        double diff = 0;
        int n = 0;
        for (size_t i = 0; i < ms.size(); ++i)
          for (size_t k = 0; k < fms.size(); ++k)
            if (cost_of(ms[i]) == cost_of(fms[k]))
              for (const std::string& s : d.styles) {
                diff += std::abs(ja["ratings"][i][s].get<int>() - fa["ratings"][k][s].get<int>());
                ++n;
              }
        auto name = [](const json& m) {
          return m["style"].get<std::string>().empty() ? std::string("ssd")
                                                       : m["cost"].get<std::string>();
        };
        retest += pn + "," + task + "," + instance + "," + page["style"].get<std::string>() + "," +
                  std::to_string(f) + "," + std::to_string(a->page) + "," +
                  name(fms[fa["choice"].get<int>()]) + "," + name(ms[ja["choice"].get<int>()]) +
                  "," + (c0 == c1r ? "1" : "0") + "," + Fixed(n ? diff / n : 0, 4) + "\n";
        ++retest_pairs;
        retest_same += c0 == c1r;
        retest_mad += n ? diff / n : 0;
        continue;
      }
      first_answers[a->page] = ja;
      if (p.study == 1) {
        const std::string gs = page["style"];
        for (size_t i = 0; i < ms.size(); ++i) {
          const std::string cost = ms[i]["cost"], mst = ms[i]["style"];
          for (const std::string& s : d.styles)
            r1 += pn + "," + task + "," + instance + "," + gs + "," + cost + "," + mst + "," + s +
                  "," + std::to_string(ja["ratings"][i][s].get<int>()) + "," +
                  std::to_string(i + 1) + "\n";
          f1 += pn + "," + task + "," + instance + "," + gs + "," + cost + "," + mst + "," +
                std::to_string(i + 1) + "," + Csv(ja["free"][i].get<std::string>()) + "\n";
        }
        c1 += pn + "," + task + "," + instance + "," + gs + "," +
              ms[ja["choice"].get<int>()]["cost"].get<std::string>() + "\n";
      } else {
        const std::string sc = page["set_cost"];
        const int n = static_cast<int>(ms.size());
        for (const std::string& s : d.styles) {
          const json& order = ja["ranks"][s];
          for (int pos = 0; pos < n; ++pos) {
            const json& m = ms[order[pos].get<int>()];
            r2 += pn + "," + task + "," + instance + "," + sc + "," + s + "," +
                  m["cost"].get<std::string>() + "," + m["style"].get<std::string>() + "," +
                  std::to_string(pos + 1) + "," + std::to_string(n - pos) + "\n";
          }
        }
      }
    }
  }
  out.crowd = {
      {"participants", parts.size()},
      {"finished", out.study1_finished + out.study2_finished + out.excluded},
      {"excluded", out.excluded},
      {"exclusion_rule",
       "failed at least " + std::to_string(online.exclude_after_failed) + " of the catch trials"},
      {"screened_out", screened},
      {"checks", {{"answered", checks_answered}, {"failed", checks_failed}}},
      {"comprehension_tries", tries},
      {"retest",
       {{"pairs", retest_pairs},
        {"same_choice", retest_pairs ? json(double(retest_same) / retest_pairs) : json()},
        {"rating_mean_abs_diff", retest_pairs ? json(retest_mad / retest_pairs) : json()}}}};
  MakeDirectories(d.run_dir + "/human");
  const std::pair<const char*, std::string*> files[] = {
      {"human/participants.csv", &pcsv}, {"human/study1_ratings.csv", &r1},
      {"human/study1_choices.csv", &c1}, {"human/study1_free.csv", &f1},
      {"human/study2_ranks.csv", &r2},   {"human/checks.csv", &checks},
      {"human/viewing.csv", &viewing},   {"human/retest.csv", &retest}};
  for (const auto& [rel, text] : files) {
    WriteFileAtomic(d.run_dir + "/" + rel, *text);
    out.files.push_back(rel);
  }
  return out;
}

}  // namespace stylecost
