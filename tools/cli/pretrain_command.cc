// `stylecost pretrain`: learns a neural body (shared hidden layers, one output layer per style)
// from the label logs of other styles' runs, for a new style's neural cost to start from
// (neural.pretrained; learn/pretrain.h). Its --neural-* flags are NeuralTrainOptions' fields.
#include <cstdio>
#include <memory>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/pretrain.h"
#include "tools/cli/cli_flags.h"
#include "tools/cli/subcommand.h"

namespace stylecost {
namespace {

struct PretrainArgs {
  std::vector<std::string> logs;
  std::vector<std::string> styles;  // empty: every style in the logs
  NeuralTrainOptions neural;
  uint64_t seed = 1;
  std::string out;
};

int RunPretrain(const PretrainArgs& a) {
  NeuralTrainOptions o = a.neural;
  o.seed = a.seed;
  std::printf("pretraining a %s-input body from %zu label logs\n", o.inputs.c_str(), a.logs.size());
  const PretrainResult r =
      PretrainFromLogs(a.logs, a.styles, o, a.out, [](const std::string& log, size_t n) {
        std::printf("  %s: %zu answered pairs\n", log.c_str(), n);
        std::fflush(stdout);
      });
  if (r.skipped)
    std::printf("  skipped %d answers without motions (logs from before motions were logged)\n",
                r.skipped);
  std::printf("styles:");
  for (size_t k = 0; k < r.body.styles.size(); ++k)
    std::printf(" %s (%d pairs)", r.body.styles[k].c_str(), r.body.pairs[k]);
  std::printf("\n%s\nwrote %s (hidden layers", r.fit.Describe().c_str(), a.out.c_str());
  for (size_t l = 1; l + 1 < r.body.net.sizes().size(); ++l)
    std::printf(" %d", r.body.net.sizes()[l]);
  std::printf("; use it as neural.pretrained)\n");
  return 0;
}

}  // namespace

Subcommand AddPretrain(CLI::App* app) {
  auto pa = std::make_shared<PretrainArgs>();
  auto* c = app->add_subcommand(
      "pretrain",
      "Learn a neural body (hidden layers shared by styles, one output layer each) from other "
      "styles' label logs, for a new style's neural cost to start from (neural.pretrained)");
  c->add_option("logs", pa->logs, "Label logs (RUN/labels/*.jsonl)")->required();
  c->add_option("--styles", pa->styles, "Styles to learn from (default: every style in the logs)")
      ->delimiter(',');
  c->add_option("--seed", pa->seed, "Random seed");
  c->add_option("-o,--out", pa->out, "Output body file (.json)")->required();
  static const CliFlags::Names names{{}, {}, {}};
  CliFlags flags(c, &names);
  flags.Map("neural", pa->neural);
  return {c, [pa] { return RunPretrain(*pa); }};
}

}  // namespace stylecost
