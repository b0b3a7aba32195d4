// The subcommands around experiment runs: run (a file, or one point of a sweep), label (a person
// as every rater), study (the study pages of a run), sweep and sweep-report.
#include <memory>

#include "core/error.h"
#include "tools/cli/commands.h"
#include "tools/cli/subcommand.h"
#include "tools/cli/sweep_commands.h"

namespace stylecost {
namespace {

// What run and label share: output, jobs, videos, resuming, the labeling server.
void AddRunOptions(CLI::App* c, RunArgs* a) {
  c->add_option("-o,--out", a->options.out, "Output directory (default: the file's output.dir)");
  c->add_option("-j,--jobs", a->options.jobs, "Parallel learning jobs (0: one per core)")
      ->check(CLI::Range(0, 256));
  c->add_option("--video", a->video, "Override the file's video: off, fast, study")
      ->check(CLI::IsMember({"off", "fast", "study"}));
  c->add_option("--robot", a->robot,
                "Replace the file's robot: a shipped robot (jaco7, panda, ur5e) or a robot file "
                "(.yaml); give -o too, the run is another run");
  c->add_flag("--fresh", a->options.fresh,
              "Replace an earlier run in the output directory instead of resuming it");
  c->add_flag("-q,--quiet", a->options.quiet, "No progress lines");
  AddServerOptions(c, &a->options.server);
  c->add_option("--undo-window", a->options.undo_window_s,
                "Seconds a complete batch of human labels waits for an undo")
      ->check(CLI::Range(0.0, 600.0));
}

}  // namespace

Subcommand AddRun(CLI::App* app) {
  auto run = std::make_shared<RunArgs>();
  auto point = std::make_shared<SweepPointArgs>();
  auto* c = app->add_subcommand(
      "run", "Run an experiment file: learn, plan held-out instances, studies, plots, report");
  c->add_option("experiment", run->file, "Experiment YAML (experiments/quickstart.yaml)");
  c->add_option("--sweep", point->dir, "Run one point of this sweep directory (with --index)");
  c->add_option("--index", point->index, "The sweep point to run (0-based; $SLURM_ARRAY_TASK_ID)")
      ->check(RuleCheck(Rule::NonNegative()));
  AddRunOptions(c, run.get());
  c->add_flag("--check", run->check_only, "Only validate the experiment file");
  return {c, [run, point] {
            if (!point->dir.empty()) {
              if (!run->file.empty())
                throw InputError("run: give an experiment file or --sweep, not both");
              if (point->index < 0) throw InputError("run --sweep: --index is required");
              if (run->options.fresh || run->check_only || !run->video.empty())
                throw InputError(
                    "run --sweep: --fresh, --check and --video do not apply to a sweep point "
                    "(its configuration is DIR/points/NNNN.yaml; expand another sweep to change "
                    "it)");
              point->jobs = run->options.jobs;
              point->quiet = run->options.quiet;
              return RunSweepPointCommand(*point);
            }
            if (point->index >= 0) throw InputError("run: --index needs --sweep DIR");
            if (run->file.empty())
              throw InputError("run: the experiment file is required (or --sweep DIR --index I)");
            return RunExperimentCommand(*run);
          }};
}

Subcommand AddLabel(CLI::App* app) {
  auto label = std::make_shared<RunArgs>();
  label->options.human_all = true;
  auto* c = app->add_subcommand(
      "label",
      "Run an experiment with a person as every style's rater: serves the labeling page, "
      "learns from its answers (stored in RUN_DIR/people.sqlite), then evaluates as run does");
  c->add_option("experiment", label->file, "Experiment YAML")->required();
  AddRunOptions(c, label.get());
  return {c, [label] { return RunExperimentCommand(*label); }};
}

Subcommand AddStudy(CLI::App* app) {
  auto study = std::make_shared<StudyArgs>();
  auto* c = app->add_subcommand(
      "study", "Serve the user-study pages of a complete run (its videos), or export the answers");
  c->add_option("run_dir", study->run_dir, "A complete run directory (with videos)")->required();
  c->add_flag("--export", study->export_only,
              "Write RUN_DIR/human/*.csv from the database and rebuild the report; no server");
  c->add_option("--online", study->online,
                "A YAML file of the experiment file's online: keys (platform, checks, texts); "
                "default: the run's own")
      ->check(CLI::ExistingFile);
  AddServerOptions(c, &study->server);
  return {c, [study] { return RunStudyCommand(*study); }};
}

Subcommand AddSweep(CLI::App* app) {
  auto sweep = std::make_shared<SweepArgs>();
  auto* c = app->add_subcommand(
      "sweep",
      "Expand a sweep file (a base experiment and overrides by dotted path) into one experiment "
      "per point in DIR, then run them locally or as a Slurm array");
  c->add_option("sweep_file", sweep->file, "Sweep YAML (experiments/sweeps/paper_seeds.yaml)")
      ->required();
  c->add_option("-o,--out", sweep->out, "Sweep directory (points/, runs/, sweep.json)")->required();
  c->add_flag("--local", sweep->local, "Run the unfinished points here, then aggregate");
  c->add_option("-j,--parallel", sweep->parallel, "--local: points at once")
      ->check(CLI::Range(1, 256));
  c->add_flag("--slurm", sweep->slurm,
              "Write DIR/sweep.sbatch (an array, a point per task) and DIR/aggregate.sbatch");
  c->add_flag("--submit", sweep->submit, "--slurm: submit both with sbatch, print the job ids");
  c->add_option("--partition", sweep->partition, "--slurm: the partition");
  c->add_option("--time", sweep->time, "--slurm: time limit per point (Slurm format, 2:00:00)");
  c->add_option("--cpus-per-task", sweep->cpus_per_task, "--slurm: cores per point")
      ->check(CLI::Range(1, 1024));
  c->add_option("--mem", sweep->mem, "--slurm: memory per point (Slurm format, 4G)");
  c->add_option("--max-parallel", sweep->max_parallel, "--slurm: array tasks at once (0: any)")
      ->check(CLI::Range(0, 100000));
  c->add_option("--program", sweep->program,
                "The stylecost executable the points run (default: this one)");
  c->add_flag("-q,--quiet", sweep->quiet, "No progress lines");
  return {c, [sweep] { return RunSweepCommand(*sweep); }};
}

Subcommand AddSweepReport(CLI::App* app) {
  auto dir = std::make_shared<std::string>();
  auto* c = app->add_subcommand(
      "sweep-report", "Aggregate a sweep: sweep_metrics.csv, plots over seeds, sweep.html");
  c->add_option("sweep_dir", *dir, "A sweep directory")->required();
  return {c, [dir] { return RunSweepReportCommand(*dir); }};
}

}  // namespace stylecost
