// The label log: one JSON line per answer, flushed and synced as it arrives, so that a run
// killed at any moment loses no answer; and its replay, so that a resumed run asks no question
// twice (a logged answer stands in for the rater when its query is asked again).
#pragma once

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learn/query_pool.h"
#include "learn/raters.h"

namespace stylecost {

// Appends lines to a label log (nothing when the path is empty).
class LabelLog {
 public:
  explicit LabelLog(const std::string& path);  // InputError when it cannot be opened
  ~LabelLog();
  LabelLog(const LabelLog&) = delete;
  LabelLog& operator=(const LabelLog&) = delete;
  void Append(const nlohmann::json& line);  // written and synced; InputError on failure

 private:
  std::string path_;
  FILE* f_ = nullptr;
};

// Reads a label log: its lines by query id (each with "log_line", its line number, for
// messages). Only a last line without a newline (a write a crash cut short, never committed) is
// cut off the file, with a warning on stderr. Throws InputError "LOG:LINE: ..." for any other bad
// line, the last one included, and for a second, different answer to a query. With repair
// false (a reader of another run's log, which may be written at that moment) an unfinished last
// line is skipped and the file left as it is.
std::map<int, nlohmann::json> ReadLabelLog(const std::string& path, bool repair = true);

// Who asks: for the log's lines and for checking logged answers against this setup's queries.
struct AnswerSetup {
  std::string log_path;                         // for messages
  const std::map<int, nlohmann::json>* replay;  // logged answers by query id
  std::string style, strategy;
  double duration = 0;  // s
};

// The batch's answers: from the log where the query was answered before (its motions must be
// the ones asked now, else InputError: the setup changed), else from the rater, each answer
// logged as it becomes final. Counts asked and replayed queries in `bl`.
std::vector<Choice> AnswerQueries(const AnswerSetup& setup, const std::vector<RaterQuery>& qs,
                                  Rater* rater, LabelLog* log, BatchLog* bl);

}  // namespace stylecost
