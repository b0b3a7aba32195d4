#include "learn/label_log.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <optional>

#include "core/error.h"
#include "core/file_util.h"
#include "tasks/robot_file.h"

namespace stylecost {
namespace {

nlohmann::json Waypoints(const Eigen::MatrixXd& x) {
  nlohmann::json out = nlohmann::json::array();
  for (int t = 0; t < x.cols(); ++t)
    out.push_back(std::vector<double>(x.col(t).data(), x.col(t).data() + x.rows()));
  return out;
}

double MaxDiff(const nlohmann::json& logged, const Eigen::MatrixXd& x) {
  if (!logged.is_array() || static_cast<int>(logged.size()) != x.cols()) return INFINITY;
  double d = 0;
  for (int t = 0; t < x.cols(); ++t) {
    const auto& col = logged[t];
    if (!col.is_array() || static_cast<int>(col.size()) != x.rows()) return INFINITY;
    for (int j = 0; j < x.rows(); ++j) {
      if (!col[j].is_number()) return INFINITY;
      d = std::max(d, std::abs(col[j].get<double>() - x(j, t)));
    }
  }
  return d;
}

Choice ParseChoice(const std::string& s, const std::string& where) {
  if (const auto c = ChoiceFromString(s)) return *c;
  throw InputError(where + ": choice: expected A, B or tie, got '" + s + "'");
}

// A logged answer to query q, checked against the query this setup asks now.
Choice Replayed(const AnswerSetup& o, const RaterQuery& q, const nlohmann::json& e) {
  const std::string where = o.log_path +
                            (e.contains("log_line") ? ":" + e["log_line"].dump() : std::string()) +
                            ": query " + std::to_string(q.id);
  const std::string strategy = e.value("strategy", "random");
  if (strategy != o.strategy)
    throw InputError(where + ": the log's queries were chosen by '" + strategy +
                     "', this setup chooses by '" + o.strategy +
                     "'; start a fresh run (strategies are not mixed)");
  if (e.value("style", "") != o.style || e.value("task", "") != q.task ||
      e.value("instance", "") != q.instance ||
      MaxDiff(e.value("a_waypoints_rad", nlohmann::json()), *q.waypoints_a) > 1e-9 ||
      MaxDiff(e.value("b_waypoints_rad", nlohmann::json()), *q.waypoints_b) > 1e-9)
    throw InputError(where +
                     ": the logged query differs from the one this setup asks (the "
                     "configuration or the code changed); start a fresh run");
  return ParseChoice(e.value("choice", ""), where);
}

}  // namespace

LabelLog::LabelLog(const std::string& path) : path_(path) {
  if (path.empty()) return;
  f_ = std::fopen(path.c_str(), "a");
  if (!f_) throw InputError(path + ": cannot open the label log for writing");
}

LabelLog::~LabelLog() {
  if (f_) std::fclose(f_);
}

void LabelLog::Append(const nlohmann::json& j) {
  if (!f_) return;
  const std::string line = j.dump() + "\n";
  if (std::fwrite(line.data(), 1, line.size(), f_) != line.size() || std::fflush(f_) != 0 ||
      fsync(fileno(f_)) != 0)
    throw InputError(path_ + ": writing the label log failed");
}

std::map<int, nlohmann::json> ReadLabelLog(const std::string& path, bool repair) {
  std::map<int, nlohmann::json> out;
  if (!PathExists(path)) return out;
  const std::string text = ReadFile(path);
  size_t pos = 0;
  int line = 0;
  while (pos < text.size()) {
    ++line;
    const size_t nl = text.find('\n', pos);
    const std::string where = path + ":" + std::to_string(line);
    if (nl == std::string::npos && !repair) break;
    if (nl == std::string::npos) {
      // Only a write that a crash cut short ends without a newline: that answer was never
      // committed, so its query is asked again.
      if (truncate(path.c_str(), static_cast<off_t>(pos)) != 0)
        throw InputError(where + ": cannot cut off the unfinished last line");
      std::fprintf(stderr,
                   "warning: %s: cut off an unfinished last line (%zu bytes without a newline, "
                   "from a run that was killed while writing it); its query is asked again\n",
                   where.c_str(), text.size() - pos);
      break;
    }
    const std::string s = text.substr(pos, nl - pos);
    pos = nl + 1;
    const std::optional<nlohmann::json> parsed = TryParseJson(s, nullptr);
    const bool ok = parsed && parsed->is_object() && parsed->contains("query") &&
                    (*parsed)["query"].is_number_integer() && parsed->contains("choice") &&
                    (*parsed)["choice"].is_string();
    if (!ok) throw InputError(where + ": expected one JSON answer object with query and choice");
    const nlohmann::json& j = *parsed;
    for (const char* key : {"strategy", "style", "task", "instance"})
      if (j.contains(key) && !j[key].is_string())
        throw InputError(where + ": " + key + ": expected text, got " + j[key].type_name());
    for (const char* key : {"a_waypoints_rad", "b_waypoints_rad"})
      if (j.contains(key) && !j[key].is_array())
        throw InputError(where + ": " + key + ": expected a list of waypoints");
    const int q = j["query"].get<int>();
    const auto seen = out.find(q);
    if (seen != out.end()) {
      nlohmann::json first = seen->second;
      const int first_line = first["log_line"].get<int>();
      first.erase("log_line");
      if (first == j) continue;  // the same answer twice: nothing conflicts
      throw InputError(where + ": query " + std::to_string(q) + " answered again ('" +
                       j["choice"].get<std::string>() + "'; line " + std::to_string(first_line) +
                       " has '" + first["choice"].get<std::string>() +
                       "' or other motions); a query has one answer: keep one of the two lines");
    }
    out[q] = j;
    out[q]["log_line"] = line;
  }
  return out;
}

std::vector<Choice> AnswerQueries(const AnswerSetup& o, const std::vector<RaterQuery>& qs,
                                  Rater* rater, LabelLog* log, BatchLog* bl) {
  std::vector<std::optional<Choice>> choices(qs.size());
  std::vector<size_t> ask;  // indices of the queries put to the rater
  std::vector<RaterQuery> asked;
  for (size_t k = 0; k < qs.size(); ++k) {
    const nlohmann::json* logged = nullptr;
    if (o.replay) {
      const auto it = o.replay->find(qs[k].id);
      if (it != o.replay->end()) logged = &it->second;
    }
    if (!logged) {
      ask.push_back(k);
      asked.push_back(qs[k]);
      continue;
    }
    choices[k] = Replayed(o, qs[k], *logged);
    ++bl->replayed;
  }
  if (!asked.empty())
    rater->AnswerBatch(asked, [&](size_t i, Choice c) {
      const RaterQuery& q = qs[ask.at(i)];
      if (choices[ask[i]]) throw std::logic_error("a rater answered a query twice");
      choices[ask[i]] = c;
      ++bl->asked;
      nlohmann::json line = {{"query", q.id},
                             {"batch", q.batch},
                             {"style", o.style},
                             {"task", q.task},
                             {"instance", q.instance},
                             {"rater", rater->Describe()},
                             {"choice", ToString(c)},
                             {"duration_s", o.duration},
                             {"a_waypoints_rad", Waypoints(*q.waypoints_a)},
                             {"b_waypoints_rad", Waypoints(*q.waypoints_b)}};
      // The paper's queries have no strategy field: logs written before strategies existed
      // read as random.
      if (o.strategy != "random") line["strategy"] = o.strategy;
      // The arm the motions ran on (logs without it are the default robot's, jaco7).
      if (q.model && !q.model->robot_spec().name.empty())
        line["robot"] = RobotReference(q.model->robot_spec(), "/");
      log->Append(line);
    });
  std::vector<Choice> out;
  for (const auto& c : choices) {
    if (!c) throw RaterError(rater->Describe() + ": gave no answer to a query");
    out.push_back(*c);
  }
  return out;
}

}  // namespace stylecost
