// The orchestrator: sequences the runner's steps, handing each its inputs and results.
#include "learn/runner/experiment.h"

#include "core/fnv.h"
#include "learn/runner/evaluation.h"
#include "learn/runner/heldout_pool.h"
#include "learn/runner/learning_jobs.h"
#include "learn/runner/manifest.h"
#include "learn/runner/report.h"
#include "learn/runner/scenes.h"
#include "learn/runner/server_process.h"
#include "learn/runner/simulated_study.h"

namespace stylecost {
namespace {

// Study 1 and 2 with simulated participants on the evaluated motions.
StudyResult SimulateStudies(const ExperimentConfig& c, const RunScenes& scenes,
                            const Evaluation& ev, std::vector<Stimulus>* stimuli) {
  std::vector<std::string> styles, tasks;
  for (const auto& s : c.styles) styles.push_back(s.name);
  for (const auto& s : scenes.scenes) tasks.push_back(s.task.name);
  for (const Motion& m : ev.motions) {
    Stimulus st{m.task, m.instance, m.style, m.cost, {}};
    for (size_t k = 0; k < styles.size(); ++k) st.score.push_back(StyleScoreOf(c, k, m.traits));
    stimuli->push_back(st);
  }
  if (!c.SimulatedStudiesOff().empty()) return {};  // a style only people judge
  return RunStudies(styles, c.LearnedCosts(), tasks, *stimuli, c.evaluation.study1_participants,
                    c.evaluation.study2_participants, c.evaluation.participants,
                    Fnv1a(c.seed, "studies"), static_cast<int>(c.online.catch_trials.size()),
                    c.online.exclude_after_failed);
}

RunSummary Run(const ExperimentConfig& c, const RunOptions& o) {
  const Progress progress(o.quiet);
  bool resumed = false;
  RunDir run =
      RunDir::Open(o.out.empty() ? c.output.dir : o.out, Fingerprint(c), o.fresh, &resumed);
  if (resumed) progress("resuming the run in %s", run.dir().c_str());
  ManifestState ms;
  ms.status = "running";
  ms.started = Iso8601Now();
  WriteManifest(run, c, ms);
  progress("experiment %s: %zu styles x %zu learned costs, %zu tasks, output %s", c.name.c_str(),
           c.styles.size(), c.LearnedCosts().size(), c.tasks.size(), run.dir().c_str());
  const RunScenes scenes = LoadScenes(c);
  const HeldOutPool pool = BuildHeldOutPool(c, scenes);
  ms.timing["heldout_pool_s"] = pool.seconds;
  progress("held-out set: %zu SSD motions, %zu labelled pairs per style (%.1f s)", pool.ssd.size(),
           pool.pool_pairs, pool.seconds);
  ServerProcess server;  // the labeling page, while people label (stopped at the end)
  const LearnedCosts learned = LearnStyleCosts(c, o, scenes, pool, &run, progress, &server);
  ms.timing.update(learned.timing);
  if (!learned.label_url.empty()) ms.timing["label_url"] = learned.label_url;
  ms.summary.labels_asked = learned.labels_asked;
  ms.summary.labels_replayed = learned.labels_replayed;
  const Evaluation ev =
      EvaluateHeldOut(c, o.video.value_or(c.video), scenes, pool, learned.costs, &run, progress);
  ms.timing.update(ev.timing);
  ms.summary.plans = ev.plans;
  ms.summary.plans_failed = ev.plans_failed;
  ms.summary.warnings = ev.warnings;
  std::vector<Stimulus> stimuli;
  const StudyResult study = SimulateStudies(c, scenes, ev, &stimuli);
  WriteRunFiles(c, scenes, {&pool, &learned, &ev, &stimuli, &study, &ms.summary}, &run);
  server.Stop();
  ms.summary.out_dir = run.dir();
  ms.summary.lock = run.lock();
  ms.summary.seconds = progress.Elapsed();
  ms.timing["total_s"] = ms.summary.seconds;
  ms.status = "complete";
  WriteManifest(run, c, ms);
  return ms.summary;
}

}  // namespace

RunSummary RunExperiment(const ExperimentConfig& c, const RunOptions& o) {
  if (!o.human_all) return Run(c, o);
  ExperimentConfig h = c;
  for (StyleConfig& s : h.styles) {
    s.rater = RaterConfig();
    s.rater.kind = RaterKind::kHuman;
    s.rater.timeout_s = 0;
  }
  return Run(h, o);
}

}  // namespace stylecost
