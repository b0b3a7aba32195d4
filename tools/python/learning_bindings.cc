// The Python module's raters, learning and experiments (conventions in bindings.h).
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/file_util.h"
#include "learn/people/rater_factory.h"
#include "learn/pretrain.h"
#include "learn/runner/experiment.h"
#include "learn/runner/manifest.h"
#include "learn/trainer.h"
#include "tools/cli/report_script.h"
#include "tools/python/bindings.h"
#include "tools/python/py_config.h"

namespace stylecost::bindings {
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Raters

// A Python callable as a rater: query dict in, "A" | "B" | "tie" out.
class PyRater final : public Rater {
 public:
  explicit PyRater(py::object f) : f_(std::move(f)) {}
  Choice Answer(const RaterQuery& q) override {
    py::gil_scoped_acquire gil;
    std::string answer;
    try {
      py::dict d;
      d["id"] = q.id;
      d["style"] = q.style;
      d["question"] = StyleQuestion(q.style);
      d["task"] = q.task;
      d["instance"] = q.instance;
      d["batch"] = q.batch;
      py::dict a = TrackedDict(*q.a), b = TrackedDict(*q.b);
      a["video"] = q.video_a.empty() ? py::object(py::none()) : py::object(py::str(q.video_a));
      b["video"] = q.video_b.empty() ? py::object(py::none()) : py::object(py::str(q.video_b));
      if (q.waypoints_a) a["waypoints"] = Transposed(*q.waypoints_a);
      if (q.waypoints_b) b["waypoints"] = Transposed(*q.waypoints_b);
      d["a"] = a;
      d["b"] = b;
      answer = py::str(f_(d)).cast<std::string>();
    } catch (py::error_already_set&) {
      error_ = std::current_exception();
      throw RaterError("the Python rater raised an exception at query " + std::to_string(q.id));
    }
    const auto c = ChoiceFromString(answer);
    if (!c) {
      error_ = std::make_exception_ptr(py::value_error(
          "rater: expected \"A\", \"B\" or \"tie\" from the Python rater at query " +
          std::to_string(q.id) + ", got '" + answer.substr(0, 80) + "'"));
      throw RaterError("the Python rater gave '" + answer.substr(0, 80) + "'");
    }
    return *c;
  }
  std::string Describe() const override { return "python callable"; }
  std::exception_ptr error() const { return error_; }

 private:
  py::object f_;
  std::exception_ptr error_;
};

struct PySimulatedRater {
  std::string style;
  double beta = 5, lapse = 0.05, tie_band = 0;
  uint64_t seed = 1;
};

}  // namespace

void RegisterLearning(py::module_& m) {
  // Raters and learning.
  py::class_<PySimulatedRater>(m, "SimulatedRater",
                               "A built-in simulated rater of a paper style (happy, sad, "
                               "hesitant): Boltzmann choice with a lapse, seeded.")
      .def(py::init([](const std::string& style, double beta, double lapse, uint64_t seed,
                       double tie_band) {
             if (!HasBuiltinRater(style))
               throw py::value_error("style: no built-in simulated rater for '" + style +
                                     "' (happy, sad, hesitant)");
             CheckArg("beta", beta, Rule::NonNegative());  // RaterConfig's rules
             CheckArg("lapse", lapse, Rule::Probability());
             CheckArg("tie_band", tie_band, Rule::NonNegative());
             return PySimulatedRater{style, beta, lapse, tie_band, seed};
           }),
           py::arg("style"), py::arg("beta") = 5.0, py::arg("lapse") = 0.05, py::arg("seed") = 1,
           py::arg("tie_band") = 0.0)
      .def_readonly("style", &PySimulatedRater::style)
      .def(
          "probability_a",
          [](const PySimulatedRater& r, const PyTracked& a, const PyTracked& b) {
            SimulatedRater s(r.style, r.beta, r.lapse, r.seed, r.tie_band);
            return s.ProbabilityA(a.motion, b.motion);
          },
          py::arg("a"), py::arg("b"),
          "P(the rater says A looks more of the style) for two simulate(..., keep=True) motions.");

  m.def(
      "train",
      [](const std::string& style, const std::string& kind, const py::object& rater,
         const std::vector<std::string>& tasks, const std::string& label_log, bool resume,
         const std::string& out, const py::object& progress, const std::string& robot,
         const py::kwargs& config) {
        TrainOptions o;
        TrainConfig& c = o.config;
        c.style = style;
        c.kind = kind;
        PyKwargsIn in(py::dict(config), {{"lam", "lambda"}});
        c.Visit(in);
        in.Finish();
        if (const LearnedCostKind* k = FindCostKind(c.kind)) c.kind = k->name();
        if (const std::string err = c.Validate(); !err.empty()) throw py::value_error(err);
        o.label_log = label_log;
        if (!label_log.empty() && PathExists(label_log)) {
          if (!resume)
            throw py::value_error("label_log: " + label_log +
                                  " exists; give resume=True to continue it, or another path");
          o.replay = ReadLabelLog(label_log);
        }
        std::unique_ptr<Rater> owned;
        std::unique_ptr<PyRater> py_rater;
        Rater* r = nullptr;
        RaterConfig rc;  // simulated raters come from the one factory, as in experiment files
        RaterSetup rs;
        rs.style = style;
        rs.seed = c.seed;
        if (py::isinstance<PySimulatedRater>(rater)) {
          const auto& sr = rater.cast<const PySimulatedRater&>();
          rc.beta = sr.beta;
          rc.lapse = sr.lapse;
          rc.tie_band = sr.tie_band;
          rs.style = sr.style;
          rs.seed = sr.seed;
          rs.traits = BuiltinTraitWeights(sr.style);
          owned = MakeRater(rc, rs, "rater");
          r = owned.get();
        } else if (py::isinstance<py::str>(rater) && rater.cast<std::string>() == "simulated") {
          if (!HasBuiltinRater(style))
            throw py::value_error("rater: no built-in simulated rater for style '" + style +
                                  "'; give a Python callable");
          rs.traits = BuiltinTraitWeights(style);
          owned = MakeRater(rc, rs, "rater");
          r = owned.get();
        } else if (PyCallable_Check(rater.ptr())) {
          py_rater = std::make_unique<PyRater>(rater);
          r = py_rater.get();
        } else {
          throw py::type_error(
              "rater: expected \"simulated\", a SimulatedRater or a callable(query) -> "
              "\"A\" | \"B\" | \"tie\"");
        }
        std::vector<TrainingScene> scenes =
            LoadTrainingScenes(tasks, {}, PlannerOptions(), "tasks", robot);
        TrainResult res;
        try {
          py::gil_scoped_release release;
          res = TrainStyleCost(o, scenes, r, [&](const BatchLog& b) {
            if (progress.is_none()) return;
            py::gil_scoped_acquire gil;
            py::dict d;
            d["batch"] = b.batch;
            d["labels"] = b.labels;
            d["task"] = b.task;
            d["instance"] = b.instance;
            d["plan_ms"] = b.plan_ms;
            d["execute_ms"] = b.execute_ms;
            d["asked"] = b.asked;
            d["replayed"] = b.replayed;
            progress(d);
          });
        } catch (const RaterError&) {
          if (py_rater && py_rater->error()) std::rethrow_exception(py_rater->error());
          throw;
        }
        PyCost pc;
        pc.robot = std::make_shared<RobotModel>(scenes.front().model->world().robot);
        pc.cost = res.cost.cost();
        pc.kind = res.cost.kind_name();
        pc.style = res.cost;
        if (!out.empty()) SaveStyleCost(out, res.cost, pc.robot->joint_names);
        py::dict d;
        d["cost"] = pc;
        d["labels"] = res.pairs.size();
        d["seconds"] = res.seconds;
        d["batches"] = res.batches.size();
        d["label_log"] = label_log;
        return d;
      },
      py::arg("style"), py::arg("kind") = "featurized", py::arg("rater") = "simulated",
      py::arg("tasks") = std::vector<std::string>{"carry", "place", "handover"},
      py::arg("label_log") = "", py::arg("resume") = false, py::arg("out") = "",
      py::arg("progress") = py::none(), py::arg("robot") = "",
      "Learns a style cost from pairwise answers, as `stylecost train` (robot: a shipped robot "
      "or a robot file, default jaco7). rater: \"simulated\" "
      "(the style's built-in rater), a SimulatedRater, or a callable taking a query dict (id, "
      "style, question, task, instance, batch, and a and b: the motions as simulate returns "
      "them plus waypoints[T, D] and video) and returning \"A\", \"B\" or \"tie\". Every answer "
      "goes to label_log as it arrives (resume=True continues an existing log). The other "
      "keyword arguments are the training configuration, with the keys and bounds of an "
      "experiment file: labels=16, batch=4, seed=1, features=[...], T=10, duration=3, lam=1 "
      "(or lambda), strategy=\"\" (the kind's), ensemble=1, neural={...}, queries={...}, "
      "featurized={...}. A rater that raises stops training with its exception. Returns "
      "{cost, labels, seconds, batches}.");

  m.def(
      "pretrain",
      [](const std::vector<std::string>& logs, const std::string& out,
         const std::vector<std::string>& styles, uint64_t seed, const py::kwargs& config) {
        NeuralTrainOptions o;
        PyKwargsIn in{py::dict(config)};
        o.Visit(in);
        in.Finish();
        o.seed = seed;
        PretrainResult r;
        {
          py::gil_scoped_release release;
          r = PretrainFromLogs(logs, styles, o, out);
        }
        py::dict d;
        d["out"] = out;
        d["styles"] = r.body.styles;
        d["pairs"] = r.body.pairs;
        d["skipped"] = r.skipped;
        d["training_accuracy"] = r.fit.accuracy;
        d["loss"] = r.fit.loss;
        d["seconds"] = r.fit.seconds;
        return d;
      },
      py::arg("logs"), py::arg("out"), py::arg("styles") = std::vector<std::string>{},
      py::arg("seed") = 1,
      "Learns a neural body (hidden layers shared by styles, one output layer each) from label "
      "logs, as `stylecost pretrain`, and writes it to out; a new style's network starts from "
      "it with train(..., neural={\"pretrained\": out}). styles: only these (default: every "
      "style in the logs). The other keyword arguments are the network's training options "
      "(neural={...} of an experiment file: steps=400, inputs=\"paper\", hidden=[42, 21], ...). "
      "Returns {out, styles, pairs, skipped, training_accuracy, loss, seconds}.");

  // Experiments.
  m.def(
      "run_experiment",
      [](const std::string& path, const std::string& out_dir, int jobs, bool fresh, bool quiet,
         const std::string& video, bool report) {
        const ExperimentConfig c = LoadExperiment(path);
        RunOptions ro;
        ro.out = out_dir;
        ro.jobs = jobs;
        ro.fresh = fresh;
        ro.quiet = quiet;
        if (!video.empty()) {
          ro.video = VideoModeFromString(video);
          if (!ro.video)
            throw py::value_error("video: expected off, fast or study, got '" + video + "'");
        }
        RunSummary s;
        std::optional<std::vector<std::string>> files;
        std::string report_out;
        {
          py::gil_scoped_release release;
          s = RunExperiment(c, ro);
          if (report && (c.output.plots || c.output.report)) {
            files = RunReportScript(s.out_dir, c.output.plots, c.output.report, &report_out);
            if (files) AddToManifest(s.out_dir, *files);
          }
        }
        py::dict d;
        d["out_dir"] = s.out_dir;
        d["seconds"] = s.seconds;
        d["labels_asked"] = s.labels_asked;
        d["labels_replayed"] = s.labels_replayed;
        d["plans"] = s.plans;
        d["plans_failed"] = s.plans_failed;
        d["warnings"] = s.warnings;
        d["report"] =
            files ? py::object(py::str(s.out_dir + "/report.html")) : py::object(py::none());
        return d;
      },
      py::arg("path"), py::arg("out_dir") = "", py::arg("jobs") = -1, py::arg("fresh") = false,
      py::arg("quiet") = true, py::arg("video") = "", py::arg("report") = true,
      "Runs an experiment file as `stylecost run` (resuming an interrupted run in out_dir), then "
      "its plots and report. Returns the summary: out_dir, seconds, labels_asked, "
      "labels_replayed, plans, plans_failed, warnings, report.");
  m.def(
      "read_metrics",
      [](const std::string& run_dir) {
        return JsonToPy(ReadJsonFile(run_dir + "/metrics.json", "a run's metrics"));
      },
      py::arg("run_dir"), "A run's metrics.json as a dict.");
}

}  // namespace stylecost::bindings
