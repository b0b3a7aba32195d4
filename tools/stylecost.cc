// stylecost: command-line entry point. Subcommands are in commands.cc.
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "core/error.h"
#include "core/trajectory_io.h"
#include "core/world_io.h"
#include "tasks/task.h"
#include "tools/commands.h"
#include "tools/sweep_commands.h"

using namespace stylecost;

namespace {

void AddPlannerOptions(CLI::App* c, PlannerOptions* p) {
  c->add_option("--margin", p->path.margin, "Required clearance to obstacles and links (m)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--samples", p->path.samples_per_segment, "Collision samples per segment")
      ->check(CLI::PositiveNumber);
  c->add_option("--max-iterations", p->max_iterations, "Ipopt iteration limit")
      ->check(CLI::PositiveNumber);
  c->add_option("--mu-init", p->mu_init, "Ipopt's initial barrier parameter")
      ->check(CLI::PositiveNumber);
  c->add_option("--ipopt-print-level", p->print_level, "Ipopt print level (0-12)")
      ->check(CLI::Range(0, 12));
  c->add_option("--linear-solver", p->linear_solver,
                "KKT solver: condensed (banded Cholesky) or mumps")
      ->check(CLI::IsMember({"condensed", "mumps"}));
}

void AddServerOptions(CLI::App* c, ServerOptions* o) {
  c->add_option("--bind", o->bind, "Address to listen on (non-loopback needs the token)");
  c->add_option("--port", o->port, "Port (0: any free port)")->check(CLI::Range(0, 65535));
  c->add_option("--token", o->token,
                "Access token (default: random when the address is not loopback)");
  c->add_flag("--log-requests", o->log_requests, "Print each request");
}

}  // namespace

namespace {

pid_t main_pid = 0;

// SIGINT and SIGTERM: say how to go on (runs resume from their files), then die of the signal;
// the forked jobs and scripts end with us (PR_SET_PDEATHSIG).
void OnInterrupt(int sig) {
  if (getpid() == main_pid) {
    const char msg[] = "\ninterrupted; run the same command again to resume\n";
    if (::write(2, msg, sizeof msg - 1) < 0) {
    }
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

}  // namespace

int main(int argc, char** argv) {
  main_pid = getpid();
  signal(SIGINT, OnInterrupt);
  signal(SIGTERM, OnInterrupt);
  CLI::App app{"stylecost: robot motion style as trajectory-optimization costs"};
  app.require_subcommand(1);

  PlanArgs plan;
  auto* p = app.add_subcommand("plan", "Plan task instances and write trajectories as JSON");
  p->add_option("task", plan.task, "Task name (carry, place, handover) or task file")->required();
  p->add_option("--instance", plan.instance, "Instance name (default: all)");
  p->add_option("--cost", plan.cost, "Cost to minimize: ssd, or a learned cost file (.json)");
  p->add_option("--lambda", plan.lambda, "Weight of SSD beside a style cost")
      ->check(CLI::NonNegativeNumber);
  p->add_option("--T", plan.T, "Waypoints (default: the task's)")->check(CLI::Range(3, 1000));
  p->add_option("--duration", plan.duration, "Seconds (default: the task's)")
      ->check(CLI::Range(1e-3, 600.0));
  p->add_option("-o,--out", plan.out, "Output .json (one instance) or directory");
  p->add_option("--seed", plan.seed, "Seed for inverse kinematics restarts");
  p->add_flag("-q,--quiet", plan.quiet, "Print only the summary table");
  AddPlannerOptions(p, &plan.planner);

  DemoArgs demo;
  auto* d = app.add_subcommand("demo",
                               "Plan every instance of every shipped task with the SSD cost, "
                               "execute each in MuJoCo and render the held-out ones");
  d->add_option("-o,--out", demo.out, "Output directory");
  d->add_option("--video", demo.video, "Which executions to render: none, held_out, all")
      ->check(CLI::IsMember({"none", "held_out", "all"}));
  AddPlannerOptions(d, &demo.planner);

  std::string gen_task, gen_out;
  int gen_count = 10;
  uint64_t gen_seed = 1;
  auto* g = app.add_subcommand("generate", "Generate random instances of a task into a task file");
  g->add_option("task", gen_task, "Task name or file")->required();
  g->add_option("-n,--count", gen_count, "Number of instances")->check(CLI::Range(1, 100000));
  g->add_option("--seed", gen_seed, "Random seed");
  g->add_option("-o,--out", gen_out, "Output task file (.yaml)")->required();

  BenchArgs bench;
  auto* b = app.add_subcommand(
      "bench-plan", "Benchmark planning: median solve time and success rate on random instances");
  b->add_option("--tasks", bench.tasks, "Tasks")->delimiter(',');
  b->add_option("--T", bench.T, "Waypoint counts")->delimiter(',')->check(CLI::Range(3, 1000));
  b->add_option("-n,--count", bench.count, "Instances per task")->check(CLI::Range(1, 100000));
  b->add_option("--seed", bench.seed, "Random seed");
  b->add_option("--json", bench.json, "Write the figures to this JSON file");
  b->add_option("--cost", bench.cost, "ssd, or a learned cost file (.json)");
  b->add_option("--lambda", bench.lambda, "Weight of SSD beside a style cost")
      ->check(CLI::NonNegativeNumber);
  AddPlannerOptions(b, &bench.planner);

  std::string check_path;
  auto* c =
      app.add_subcommand("check-model", "Load a scene model and describe its arm and obstacles");
  c->add_option("model", check_path, "MJCF file or scene name")->required();
  std::string save_world;
  c->add_option("--save-world", save_world,
                "Write its collision world (stylecost.world JSON, for MuJoCo-free use) to FILE");

  SimulateArgs sim;
  auto* s = app.add_subcommand("simulate", "Execute a trajectory in MuJoCo with PD tracking");
  s->add_option("trajectory", sim.trajectory, "Trajectory file (.json)")->required();
  s->add_option("-o,--out", sim.out, "Write the tracked motion here (.json)");
  s->add_option("--model", sim.model, "MJCF model (default: the trajectory's scene)");
  s->add_option("--hold", sim.tracking.hold_s, "Keep tracking the goal this long after the end (s)")
      ->check(CLI::NonNegativeNumber);
  s->add_option("--bandwidth", sim.tracking.frequency_hz, "PD bandwidth (Hz)")
      ->check(CLI::PositiveNumber);

  RenderArgs ren;
  auto* r = app.add_subcommand(
      "render", "Simulate a trajectory in MuJoCo and render it to a video (.mp4, .webm) or a PNG");
  r->add_option("trajectory", ren.trajectory, "Trajectory file (.json)")->required();
  r->add_option("-o,--out", ren.out, "Output .mp4 (H.264), .webm (VP9) or .png (one frame)")
      ->required();
  r->add_option("--side-by-side", ren.other, "Second trajectory: a query clip, A left, B right");
  r->add_option("--model", ren.model, "MJCF model (default: the trajectory's scene)");
  r->add_option("--preset", ren.preset, "fast (labeling) or study (full quality)")
      ->check(CLI::IsMember({"fast", "study"}));
  r->add_option("--width", ren.clip.width, "Width of one panel (pixels)")
      ->check(CLI::Range(16, 4096));
  r->add_option("--height", ren.clip.height, "Height (pixels)")->check(CLI::Range(16, 4096));
  r->add_option("--fps", ren.clip.fps, "Frames per second")->check(CLI::Range(1.0, 240.0));
  r->add_option("--camera", ren.clip.camera, "Camera of the scene (front, side)");
  r->add_flag("--overlay-path", ren.clip.overlay_path, "Draw the end-effector path");
  r->add_option("--hold", ren.hold_s, "Seconds the final pose is shown")
      ->check(CLI::Range(0.0, 60.0));
  r->add_option("--frame", ren.frame, "For .png: the frame to write (default: mid-motion)")
      ->check(CLI::NonNegativeNumber);
  r->add_flag("-q,--quiet", ren.quiet, "No progress");

  BenchSimArgs bsim;
  auto* bs = app.add_subcommand(
      "bench-sim", "Benchmark execution (us per control step) and rendering/encoding (frames/s)");
  bs->add_option("--tasks", bsim.tasks, "Tasks")->delimiter(',');
  bs->add_option("--repeats", bsim.repeats, "Executions per trajectory")
      ->check(CLI::Range(1, 10000));
  bs->add_option("--render-repeats", bsim.render_repeats, "Clips per rendering case")
      ->check(CLI::Range(1, 100));
  bs->add_option("--json", bsim.json, "Write the figures to this JSON file");
  bs->add_option("--scratch", bsim.scratch, "Keep the benchmark clips in this directory");

  TrainArgs tr;
  auto* t = app.add_subcommand(
      "train", "Learn a style cost from pairwise preferences of a (simulated or external) rater");
  {
    CliFlags flags(t, &TrainFlagNames());
    tr.config.Visit(flags);
  }
  t->add_option("--tasks", tr.tasks, "Tasks whose train instances are used")->delimiter(',');
  t->add_option("--rater", tr.rater, "simulated or external")
      ->check(CLI::IsMember({"simulated", "external"}));
  t->add_option("--rater-command", tr.command, "External rater program (run by /bin/sh)");
  t->add_option("--rater-protocol", tr.protocol,
                "External rater protocol: 2 (answers echo the query id) or 1 (no ids)")
      ->check(CLI::Range(1, 2));
  t->add_option("--beta", tr.beta, "Simulated rater rationality")->check(CLI::NonNegativeNumber);
  t->add_option("--lapse", tr.lapse, "Simulated rater lapse rate")->check(CLI::Range(0.0, 1.0));
  t->add_option("--label-log", tr.label_log, "Label log (default: OUT.labels.jsonl)");
  t->add_option("-o,--out", tr.out, "Output cost file (.json)")->required();

  RunArgs run;
  auto* ru = app.add_subcommand(
      "run", "Run an experiment file: learn, plan held-out instances, studies, plots, report");
  ru->add_option("experiment", run.file, "Experiment YAML (experiments/quickstart.yaml)");
  SweepPointArgs point;
  ru->add_option("--sweep", point.dir, "Run one point of this sweep directory (with --index)");
  ru->add_option("--index", point.index, "The sweep point to run (0-based; $SLURM_ARRAY_TASK_ID)")
      ->check(CLI::NonNegativeNumber);
  ru->add_option("-o,--out", run.options.out, "Output directory (default: the file's output.dir)");
  ru->add_option("-j,--jobs", run.options.jobs, "Parallel learning jobs (0: one per core)")
      ->check(CLI::Range(0, 256));
  ru->add_option("--video", run.video, "Override the file's video: off, fast, study")
      ->check(CLI::IsMember({"off", "fast", "study"}));
  ru->add_flag("--fresh", run.options.fresh,
               "Replace an earlier run in the output directory instead of resuming it");
  ru->add_flag("-q,--quiet", run.options.quiet, "No progress lines");
  ru->add_flag("--check", run.check_only, "Only validate the experiment file");
  AddServerOptions(ru, &run.options.server);
  ru->add_option("--undo-window", run.options.undo_window_s,
                 "Seconds a complete batch of human labels waits for an undo")
      ->check(CLI::Range(0.0, 600.0));

  SweepArgs sweep;
  auto* sw = app.add_subcommand(
      "sweep",
      "Expand a sweep file (a base experiment and overrides by dotted path) into one experiment "
      "per point in DIR, then run them locally or as a Slurm array");
  sw->add_option("sweep_file", sweep.file, "Sweep YAML (experiments/sweeps/paper_seeds.yaml)")
      ->required();
  sw->add_option("-o,--out", sweep.out, "Sweep directory (points/, runs/, sweep.json)")->required();
  sw->add_flag("--local", sweep.local, "Run the unfinished points here, then aggregate");
  sw->add_option("-j,--parallel", sweep.parallel, "--local: points at once")
      ->check(CLI::Range(1, 256));
  sw->add_flag("--slurm", sweep.slurm,
               "Write DIR/sweep.sbatch (an array, a point per task) and DIR/aggregate.sbatch");
  sw->add_flag("--submit", sweep.submit, "--slurm: submit both with sbatch, print the job ids");
  sw->add_option("--partition", sweep.partition, "--slurm: the partition");
  sw->add_option("--time", sweep.time, "--slurm: time limit per point (Slurm format, 2:00:00)");
  sw->add_option("--cpus-per-task", sweep.cpus_per_task, "--slurm: cores per point")
      ->check(CLI::Range(1, 1024));
  sw->add_option("--mem", sweep.mem, "--slurm: memory per point (Slurm format, 4G)");
  sw->add_option("--max-parallel", sweep.max_parallel, "--slurm: array tasks at once (0: any)")
      ->check(CLI::Range(0, 100000));
  sw->add_option("--program", sweep.program,
                 "The stylecost executable the points run (default: this one)");
  sw->add_flag("-q,--quiet", sweep.quiet, "No progress lines");

  std::string sweep_report_dir;
  auto* swr = app.add_subcommand(
      "sweep-report", "Aggregate a sweep: sweep_metrics.csv, plots over seeds, sweep.html");
  swr->add_option("sweep_dir", sweep_report_dir, "A sweep directory")->required();

  RunArgs label;
  label.options.human_all = true;
  auto* la = app.add_subcommand(
      "label",
      "Run an experiment with a person as every style's rater: serves the labeling page, "
      "learns from its answers (stored in RUN_DIR/people.sqlite), then evaluates as run does");
  la->add_option("experiment", label.file, "Experiment YAML")->required();
  la->add_option("-o,--out", label.options.out,
                 "Output directory (default: the file's output.dir)");
  la->add_option("-j,--jobs", label.options.jobs, "Parallel learning jobs (0: one per core)")
      ->check(CLI::Range(0, 256));
  la->add_option("--video", label.video, "Held-out videos: off, fast, study")
      ->check(CLI::IsMember({"off", "fast", "study"}));
  la->add_flag("--fresh", label.options.fresh, "Replace an earlier run instead of resuming it");
  la->add_flag("-q,--quiet", label.options.quiet, "No progress lines");
  AddServerOptions(la, &label.options.server);
  la->add_option("--undo-window", label.options.undo_window_s,
                 "Seconds a complete batch waits for an undo")
      ->check(CLI::Range(0.0, 600.0));

  StudyArgs study;
  auto* sa = app.add_subcommand(
      "study", "Serve the user-study pages of a complete run (its videos), or export the answers");
  sa->add_option("run_dir", study.run_dir, "A complete run directory (with videos)")->required();
  sa->add_flag("--export", study.export_only,
               "Write RUN_DIR/human/*.csv from the database and rebuild the report; no server");
  AddServerOptions(sa, &study.server);

  BenchLearnArgs bl;
  auto* bls = app.add_subcommand(
      "bench-learn", "Benchmark fitting style costs and planning with them against SSD alone");
  bls->add_option("-n,--count", bl.count, "Planning instances per task")
      ->check(CLI::Range(1, 10000));
  bls->add_option("--costs", bl.costs,
                  "Cost files (default: learn each of --styles, featurized and neural)")
      ->delimiter(',');
  bls->add_option("--styles", bl.styles, "Simulated raters to learn costs from")
      ->delimiter(',')
      ->check(CLI::IsMember({"happy", "sad", "hesitant"}));
  bls->add_option("--learn-seeds", bl.learn_seeds, "Costs learned per style and kind")
      ->check(CLI::Range(1, 1000));
  bls->add_option("--labels", bl.labels, "Labels per learned cost")->check(CLI::Range(1, 10000));
  bls->add_option("--save-costs", bl.save_costs,
                  "Write the learned costs to this directory (KIND_STYLE_seedK.json)");
  bls->add_option("--nn-pairs", bl.nn_pairs, "Pairs for the neural fit")
      ->check(CLI::Range(16, 1000000));
  bls->add_option("--seed", bl.seed, "Random seed");
  bls->add_option("--json", bl.json, "Write the figures to this JSON file");

  BenchQueriesArgs bq;
  auto* bqs = app.add_subcommand(
      "bench-queries",
      "Benchmark label efficiency: query strategies against known true weights, and the neural "
      "cost's held-out accuracy");
  bqs->add_option("--settings", bq.settings, "happy_sad (3 features), hesitant (12)")
      ->delimiter(',');
  bqs->add_option("--strategies", bq.strategies, "random, information_gain, disagreement")
      ->delimiter(',');
  bqs->add_option("--seeds", bq.seeds, "True weight vectors per setting")
      ->check(CLI::Range(0, 100000));
  bqs->add_option("--budgets", bq.budgets, "Label counts reported")
      ->delimiter(',')
      ->check(CLI::Range(1, 100000));
  bqs->add_option("--beta-scale", bq.beta_scale,
                  "Rater beta = this / median true cost difference of the paper's pairs")
      ->check(CLI::PositiveNumber);
  bqs->add_option("--lapse", bq.lapse, "Rater lapse rate")->check(CLI::Range(0.0, 1.0));
  bqs->add_option("--candidates", bq.candidates, "Active pool: motions per batch")
      ->check(CLI::Range(2, 10000));
  bqs->add_option("--instances", bq.instances, "Active pool: instances per batch")
      ->check(CLI::Range(1, 100));
  bqs->add_option("--norm", bq.norm, "Perturbation norm of the paper's variations (rad)")
      ->check(CLI::PositiveNumber);
  bqs->add_option("--pool-norm", bq.pool_norm, "Active pools: perturbation norm (rad)")
      ->check(CLI::PositiveNumber);
  bqs->add_option("--retime", bq.retime, "Active pools: fraction of variations also retimed")
      ->check(CLI::Range(0.0, 1.0));
  bqs->add_option("--model-lapse", bq.model_lapse, "Featurized likelihood's lapse")
      ->check(CLI::Range(0.0, 0.99));
  bqs->add_option("--prior-norm", bq.prior_norm, "Featurized prior: rms norm of the weights")
      ->check(CLI::PositiveNumber);
  bqs->add_option("--neural-seeds", bq.neural_seeds, "Neural runs per style (0: none)")
      ->check(CLI::Range(0, 100000));
  bqs->add_option("--neural-budgets", bq.neural_budgets, "Neural label counts reported")
      ->delimiter(',')
      ->check(CLI::Range(1, 100000));
  bqs->add_option("--neural-strategies", bq.neural_strategies, "Neural query strategies")
      ->delimiter(',');
  bqs->add_option("--ensemble", bq.ensemble, "Neural: networks per update")
      ->check(CLI::Range(1, 100));
  bqs->add_option("--hidden", bq.nn.hidden, "Neural: hidden layer sizes")
      ->delimiter(',')
      ->check(CLI::Range(1, 10000));
  bqs->add_option("--outputs", bq.nn.outputs, "Neural: outputs")->check(CLI::Range(1, 10000));
  bqs->add_option("--nn-steps", bq.nn.steps, "Neural: Adam steps per update")
      ->check(CLI::Range(0, 1000000));
  bqs->add_option("--nn-l2", bq.nn.l2, "Neural: weight decay")->check(CLI::NonNegativeNumber);
  bqs->add_option("--dropout", bq.nn.dropout, "Neural: dropout")->check(CLI::Range(0.0, 0.95));
  bqs->add_option("--rotations", bq.nn.rotations, "Neural: rotated copies per pair")
      ->check(CLI::Range(0, 100));
  bqs->add_option("--output-init", bq.nn.output_init, "Neural: output layer init scale")
      ->check(CLI::NonNegativeNumber);
  bqs->add_option("--output-bias", bq.nn.output_bias, "Neural: output layer init bias");
  bqs->add_option("--context", bq.nn.context,
                  "Neural: waypoints per step's input (2: the paper's, 3: adds x[t-2])")
      ->check(CLI::Range(2, 3));
  bqs->add_flag("--differences", bq.nn.differences,
                "Neural: train on steps and changes of speed (folded into the first layer)");
  bqs->add_option("--nn-lr", bq.nn.learning_rate, "Neural: Adam learning rate")
      ->check(CLI::PositiveNumber);
  bqs->add_option("--heldout-pairs", bq.heldout_pairs, "Neural: held-out pairs")
      ->check(CLI::Range(12, 100000));
  bqs->add_option("-j,--jobs", bq.jobs, "Processes at once (0: one per core)")
      ->check(CLI::Range(0, 1000));
  bqs->add_option("--seed", bq.seed, "Random seed");
  bqs->add_flag("!--no-plots", bq.plots, "No plots (tools/report.py)");
  bqs->add_option("-o,--out", bq.out, "Output directory (runs/, bench_queries.json)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*p) return RunPlan(plan) == 0 ? 0 : 1;
    if (*d) return RunDemo(demo) == 0 ? 0 : 1;
    if (*b) return RunBench(bench);
    if (*s) return RunSimulate(sim);
    if (*r) return RunRender(ren);
    if (*bs) return RunBenchSim(bsim);
    if (*bls) return RunBenchLearn(bl);
    if (*bqs) return RunBenchQueries(bq);
    if (*ru) {
      if (!point.dir.empty()) {
        if (!run.file.empty())
          throw InputError("run: give an experiment file or --sweep, not both");
        if (point.index < 0) throw InputError("run --sweep: --index is required");
        if (run.options.fresh || run.check_only || !run.video.empty())
          throw InputError(
              "run --sweep: --fresh, --check and --video do not apply to a sweep point (its "
              "configuration is DIR/points/NNNN.yaml; expand another sweep to change it)");
        point.jobs = run.options.jobs;
        point.quiet = run.options.quiet;
        return RunSweepPointCommand(point);
      }
      if (point.index >= 0) throw InputError("run: --index needs --sweep DIR");
      if (run.file.empty())
        throw InputError("run: the experiment file is required (or --sweep DIR --index I)");
      return RunExperimentCommand(run);
    }
    if (*sw) return RunSweepCommand(sweep);
    if (*swr) return RunSweepReportCommand(sweep_report_dir);
    if (*la) return RunExperimentCommand(label);
    if (*sa) return RunStudyCommand(study);
    if (*t) return RunTrain(tr);
    if (*g) {
      const Task task = LoadTask(ResolveTaskPath(gen_task));
      const auto model = MujocoModel::Load(task.scene_path);
      const auto inst = GenerateInstances(task, model->world(), gen_count, gen_seed);
      WriteTaskFile(gen_out, task, inst, model->world().robot.joint_names);
      std::cout << "wrote " << inst.size() << " instances of " << task.name << " (seed " << gen_seed
                << ") to " << gen_out << "\n";
      return 0;
    }
    if (*c) {
      std::string path = check_path;
      if (path.find(".xml") == std::string::npos)
        path = DefaultAssetsDir() + "/scenes/" + path + "/scene.xml";
      const auto model = MujocoModel::Load(path);
      const CollisionWorld& w = model->world();
      if (!save_world.empty()) {
        WriteWorldFile(save_world, w);
        std::cout << "wrote " << save_world << "\n";
      }
      std::cout << path << ": " << w.robot.dof() << " joints, " << w.robot.shapes.size()
                << " arm shapes, " << w.obstacles.size() << " obstacles, " << w.pairs.size()
                << " checked pairs\n";
      for (int j = 0; j < w.robot.dof(); ++j)
        std::cout << "  " << w.robot.joint_names[j] << " [" << w.robot.lower[j] << ", "
                  << w.robot.upper[j] << "] rad\n";
      for (const auto& o : w.obstacles) std::cout << "  obstacle " << o.name << "\n";
      return 0;
    }
  } catch (const RaterError& e) {
    std::cerr << "error: " << e.what() << " (the labels given so far are in the label log)\n";
    return 4;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
