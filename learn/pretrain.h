// Pretrained neural bodies (issue 25, item 3): hidden layers learned from other styles' labels
// (PretrainNeural, one output layer per style), saved as a body file that a new style's neural
// cost starts from (neural.pretrained), so that its few labels fit only the output layer.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "learn/preferences.h"

namespace stylecost {

// Writes the body file (JSON, atomically). `about` goes into its "training" field (where the
// labels came from, the options).
void WriteNeuralBody(const NeuralBody& body, const std::string& path, const nlohmann::json& about);

// Reads a body file; InputError "PATH: FIELD: what was expected" for a bad one.
NeuralBody ReadNeuralBody(const std::string& path);

// The answered queries of label logs (learn/label_log.h; a run's RUN/labels/*.jsonl), grouped by
// the lines' style in order of first appearance, each motion executed in MuJoCo on its task's
// scene (the logs hold waypoints; the network reads tracked states). `styles`: keep only these
// (empty: all). Lines without motions are skipped and counted. A log that is being written is read
// as it stands (never repaired). Throws InputError "LOG:LINE: ..." for a line whose task,
// duration or motions do not fit, and for a style in `styles` that no line has.
struct LoggedPairs {
  std::vector<std::pair<std::string, std::vector<LabeledPair>>> styles;
  std::shared_ptr<const RobotModel> robot;  // the tasks' arm (one for all)
  int skipped = 0;                          // answers without motions
};
LoggedPairs LoggedStylePairs(
    const std::vector<std::string>& logs, const std::vector<std::string>& styles,
    const std::function<void(const std::string& log, size_t pairs)>& progress = nullptr);

// What `stylecost pretrain` and Python's pretrain() do: the logs' pairs (LoggedStylePairs), a
// body learned from them with options o (PretrainNeural), written to `out`. InputError when the
// logs hold no answered query with its motions, or o names a body of its own.
struct PretrainResult {
  NeuralBody body;
  FitReport fit;
  int skipped = 0;  // answers without motions
};
PretrainResult PretrainFromLogs(
    const std::vector<std::string>& logs, const std::vector<std::string>& styles,
    const NeuralTrainOptions& o, const std::string& out,
    const std::function<void(const std::string& log, size_t pairs)>& progress = nullptr);

}  // namespace stylecost
