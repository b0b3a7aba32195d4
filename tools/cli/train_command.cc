// `stylecost train`: learns one style cost from a simulated or external rater. Its training
// flags are made from TrainConfig::Visit (learn/train_config.h), so they take exactly what an
// experiment file takes.
#include <cstdio>
#include <memory>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/people/rater_factory.h"
#include "tools/cli/commands.h"
#include "tools/cli/subcommand.h"

namespace stylecost {

const CliFlags::Names& TrainFlagNames() {
  static const CliFlags::Names names{
      {{"kind", "--cost"},
       {"strategy", "--queries"},
       {"neural.steps", "--steps,--neural-steps"},
       {"neural.rotations", "--rotations,--neural-rotations"},
       {"queries.candidates", "--candidates,--queries-candidates"}},
      {{"style", "Style (happy, sad, hesitant, or your own)"},
       {"kind", "Learned cost kind (nn: neural)"},
       {"features", "Featurized: features (radius, height, orientation, velocity)"},
       {"labels", "Label budget"},
       {"strategy", "Query strategy (default: the kind's)"},
       {"seed", "Random seed"},
       {"batch", "Queries per batch"},
       {"lambda", "Weight of SSD"},
       {"T", "Waypoints"},
       {"duration", "Seconds"},
       {"ensemble", "Neural: networks per update"},
       {"neural.steps", "Neural: Adam steps per update"},
       {"neural.rotations", "Neural: augmented copies per pair"},
       {"queries.candidates", "Active strategies: executed motions in each batch's pool"}},
      {"style"}};
  return names;
}

int RunTrain(const TrainArgs& a) {
  TrainOptions o;
  o.config = a.config;
  if (const LearnedCostKind* k = FindCostKind(o.config.kind)) o.config.kind = k->name();
  if (const std::string err = o.config.Validate(); !err.empty())
    throw InputError(CliFlags::Rename(TrainFlagNames(), err));
  const TrainConfig& c = o.config;
  o.label_log = a.label_log;
  if (o.label_log.empty() && !a.out.empty()) o.label_log = a.out + ".labels.jsonl";
  if (!o.label_log.empty() && PathExists(o.label_log))
    throw InputError(o.label_log + ": the label log exists; move it away or give --label-log");
  if (a.out.empty()) throw InputError("-o: give the output cost file (.json)");
  RaterConfig rc;
  const auto kind = RaterKindFromString(a.rater);
  if (!kind || *kind == RaterKind::kHuman)
    throw InputError("--rater: expected simulated or external, got '" + a.rater +
                     "' (people label in an experiment run: stylecost label)");
  rc.kind = *kind;
  rc.beta = a.beta;
  rc.lapse = a.lapse;
  rc.command = a.command;
  rc.protocol = a.protocol;
  RaterSetup rs;
  rs.style = c.style;
  rs.seed = c.seed;
  if (rc.kind == RaterKind::kSimulated) rs.traits = BuiltinTraitWeights(c.style);
  const std::vector<TrainingScene> scenes =
      LoadTrainingScenes(a.tasks, {}, a.planner, "--tasks", a.robot);
  std::unique_ptr<Rater> rater = MakeRater(rc, rs, "--rater");
  std::printf("training a %s cost for '%s': %d labels in batches of %d, rater: %s\n",
              c.kind.c_str(), c.style.c_str(), c.labels, c.batch, rater->Describe().c_str());
  const TrainResult r = TrainStyleCost(o, scenes, rater.get(), [&](const BatchLog& b) {
    std::printf(
        "  batch %2d: %3d/%d labels  %-9s %-26s plan %7.1f ms (%s)  execute %6.1f ms  "
        "fit %s\n",
        b.batch, b.labels, c.labels, b.task.c_str(), b.instance.c_str(), b.plan_ms,
        b.plan_status.c_str(), b.execute_ms, b.fit.Describe().c_str());
    std::fflush(stdout);
  });
  SaveStyleCost(a.out, r.cost, scenes.front().model->world().robot.joint_names);
  if (const auto w = r.cost.model->Weights()) {
    std::printf("w_%s:", c.style.c_str());
    for (size_t i = 0; i < w->labels.size(); ++i)
      std::printf(" %s %.3g%s", w->labels[i].c_str(), w->values[i],
                  i + 1 < w->labels.size() ? "," : "");
    std::printf("\n");
  }
  std::printf("wrote %s (%zu labels, %.1f s); labels in %s\n", a.out.c_str(), r.pairs.size(),
              r.seconds, o.label_log.c_str());
  return 0;
}

Subcommand AddTrain(CLI::App* app) {
  auto tr = std::make_shared<TrainArgs>();
  auto* t = app->add_subcommand(
      "train", "Learn a style cost from pairwise preferences of a (simulated or external) rater");
  CliFlags flags(t, &TrainFlagNames());
  tr->config.Visit(flags);
  t->add_option("--tasks", tr->tasks, "Tasks whose train instances are used")->delimiter(',');
  t->add_option("--robot", tr->robot,
                "Robot: a shipped robot (jaco7, panda, ur5e) or a robot file (.yaml); default "
                "jaco7");
  t->add_option("--rater", tr->rater, "simulated or external")
      ->check(CLI::IsMember({"simulated", "external"}));
  t->add_option("--rater-command", tr->command, "External rater program (run by /bin/sh)");
  t->add_option("--rater-protocol", tr->protocol,
                "External rater protocol: 2 (answers echo the query id) or 1 (no ids)")
      ->check(CLI::Range(1, 2));
  t->add_option("--beta", tr->beta, "Simulated rater rationality")
      ->check(RuleCheck(Rule::NonNegative()));
  t->add_option("--lapse", tr->lapse, "Simulated rater lapse rate")->check(CLI::Range(0.0, 1.0));
  t->add_option("--label-log", tr->label_log, "Label log (default: OUT.labels.jsonl)");
  t->add_option("-o,--out", tr->out, "Output cost file (.json)")->required();
  AddPlannerOptions(t, &tr->planner);
  return {t, [tr] { return RunTrain(*tr); }};
}

}  // namespace stylecost
