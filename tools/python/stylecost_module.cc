// The Python module `stylecost` (pybind11): tasks, planning, execution, rendering, costs,
// raters, learning and experiments, with numpy arrays. Waypoints are ndarray[T, D] float64 in
// radians (row t is waypoint t; C++ holds the same numbers as a D x T column-major matrix, so
// the memory is shared in layout). The GIL is released while C++ plans, simulates, renders,
// trains and runs experiments; a Python rater's calls take it back. stylecost's input errors
// (InputError) become ValueError with the same "FILE:LINE: field: ..." message; rater failures
// become stylecost.RaterError; an exception raised by a Python rater stops training and
// reaches the caller unchanged (the answers before it are in the label log).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/file_util.h"
#include "core/planning/optimizer.h"
#include "core/style_features.h"
#include "learn/people/rater_factory.h"
#include "learn/runner/experiment.h"
#include "learn/runner/manifest.h"
#include "learn/style_cost.h"
#include "learn/trainer.h"
#include "sim/executor.h"
#include "sim/render.h"
#include "sim/video.h"
#include "tasks/task.h"
#include "tools/report_script.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace stylecost {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// ---------------------------------------------------------------------------------------------
// numpy <-> Eigen

// A [rows, cols] float64 array (any float dtype is cast); ValueError naming `what` otherwise.
Eigen::MatrixXd Matrix(const py::handle& obj, const char* what, int rows, int cols,
                       const char* shape) {
  Array a;
  try {
    a = Array::ensure(obj);
  } catch (...) {
  }
  if (!a) throw py::value_error(std::string(what) + ": expected a float array of shape " + shape);
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols)) {
    std::string got = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) got += (i ? ", " : "") + std::to_string(a.shape(i));
    throw py::value_error(std::string(what) + ": expected shape " + shape + ", got " + got +
                          (a.ndim() == 1 ? ",)" : ")"));
  }
  // Row-major [r, c] is column-major [c, r]: transpose into D x T.
  Eigen::MatrixXd m =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          a.data(), a.shape(0), a.shape(1));
  for (Eigen::Index i = 0; i < m.size(); ++i)
    if (!std::isfinite(m.data()[i]))
      throw py::value_error(std::string(what) + ": expected finite values, found " +
                            std::to_string(m.data()[i]));
  return m;
}

// Waypoints [T, D] as the D x T matrix C++ plans with.
Eigen::MatrixXd Waypoints(const py::handle& obj, int D, const char* what = "waypoints") {
  const std::string shape = "(T, " + std::to_string(D) + ")";
  Eigen::MatrixXd rows = Matrix(obj, what, -1, D, shape.c_str());
  if (rows.rows() < 3)
    throw py::value_error(std::string(what) + ": expected at least 3 waypoints, got " +
                          std::to_string(rows.rows()));
  return rows.transpose();
}

Eigen::VectorXd Vector(const py::handle& obj, const char* what, int n) {
  Array a;
  try {
    a = Array::ensure(obj);
  } catch (...) {
  }
  if (!a || a.ndim() != 1 || (n >= 0 && a.shape(0) != n))
    throw py::value_error(std::string(what) + ": expected a float array of shape (" +
                          (n >= 0 ? std::to_string(n) : std::string("N")) + ",)");
  Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
  for (double x : v)
    if (!std::isfinite(x)) throw py::value_error(std::string(what) + ": expected finite values");
  return v;
}

// A column-major matrix (rows x cols) as ndarray[cols, rows] (its transpose, C order).
py::array_t<double> Transposed(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.cols(), m.rows()});
  Eigen::Map<Eigen::MatrixXd>(a.mutable_data(), m.rows(), m.cols()) = m;
  return a;
}

py::array_t<double> ToArray(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::object JsonToPy(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// ---------------------------------------------------------------------------------------------
// Tasks

struct PyInstance {
  std::string name, split;
  Eigen::VectorXd start, goal;
};

struct PyTask {
  Task task;
  std::shared_ptr<const MujocoModel> model;
  std::vector<Instance> instances;
  uint64_t seed = 1;
  // Planners with default options, kept between plan() calls (a Planner is not thread-safe:
  // a call takes one out, so concurrent calls each get their own).
  std::mutex mu;
  std::vector<std::unique_ptr<Planner>> planners;
  std::unique_ptr<Planner> TakePlanner() {
    {
      std::lock_guard<std::mutex> l(mu);
      if (!planners.empty()) {
        auto p = std::move(planners.back());
        planners.pop_back();
        return p;
      }
    }
    return std::make_unique<Planner>(model->world(), PlannerOptions());
  }
  void GivePlanner(std::unique_ptr<Planner> p) {
    std::lock_guard<std::mutex> l(mu);
    planners.push_back(std::move(p));
  }
  int dof() const { return model->world().robot.dof(); }
  std::shared_ptr<const RobotModel> robot() const {
    return std::make_shared<RobotModel>(model->world().robot);
  }
};

std::shared_ptr<PyTask> LoadPyTask(const std::string& name_or_path, uint64_t seed) {
  auto t = std::make_shared<PyTask>();
  t->task = LoadTask(ResolveTaskPath(name_or_path));
  t->model = MujocoModel::Load(t->task.scene_path);
  t->instances = ResolveInstances(t->task, t->model->world(), seed);
  t->seed = seed;
  return t;
}

const Instance& FindInstance(const PyTask& t, const py::handle& inst) {
  if (py::isinstance<py::int_>(inst)) {
    const long i = inst.cast<long>();
    if (i < 0 || i >= static_cast<long>(t.instances.size()))
      throw py::value_error("instance: expected 0 to " + std::to_string(t.instances.size() - 1) +
                            ", got " + std::to_string(i));
    return t.instances[i];
  }
  std::string name;
  if (py::isinstance<PyInstance>(inst))
    name = inst.cast<PyInstance>().name;
  else if (py::isinstance<py::str>(inst))
    name = inst.cast<std::string>();
  else
    throw py::type_error("instance: expected a name, an index or an Instance");
  std::string names;
  for (const auto& i : t.instances) {
    if (i.name == name) return i;
    names += (names.empty() ? "" : ", ") + i.name;
  }
  throw py::value_error("instance: task " + t.task.file + " has no instance '" + name +
                        "' (it has: " + names + ")");
}

PyInstance ToPy(const Instance& i) { return {i.name, i.split, i.start, i.goal}; }

// ---------------------------------------------------------------------------------------------
// Costs

// Any cost a Python user holds: its C++ cost, the robot it reads, and (learned) its file data.
struct PyCost {
  std::shared_ptr<const Cost> cost;
  std::shared_ptr<const RobotModel> robot;  // null for SSD
  std::optional<StyleCost> style;           // a learned or weight-given style cost
  std::string kind;                         // "ssd", "featurized", "neural"
};

double CostValue(const PyCost& c, const py::handle& wp) {
  const int D = c.robot ? c.robot->dof() : -1;
  Eigen::MatrixXd x;
  if (D >= 0) {
    x = Waypoints(wp, D);
  } else {
    x = Matrix(wp, "waypoints", -1, -1, "(T, D)").transpose();
  }
  return c.cost->Eval(x, nullptr);
}

py::tuple CostValueAndGradient(const PyCost& c, const py::handle& wp) {
  const int D = c.robot ? c.robot->dof() : -1;
  const Eigen::MatrixXd x =
      D >= 0 ? Waypoints(wp, D)
             : Eigen::MatrixXd(Matrix(wp, "waypoints", -1, -1, "(T, D)").transpose());
  Eigen::MatrixXd g;
  const double v = c.cost->Eval(x, &g);
  return py::make_tuple(v, Transposed(g));
}

PyCost MakeFeaturized(const PyTask& task, const std::vector<std::string>& features,
                      const py::handle& weights, int T) {
  if (T < 3) throw py::value_error("T: expected at least 3 waypoints, got " + std::to_string(T));
  for (const auto& f : features) MakeFeature(f);  // InputError for an unknown name
  const int n = FeatureDimension(features, T);
  const Eigen::VectorXd w = Vector(weights, "weights", n);
  PyCost c;
  c.robot = task.robot();
  StyleCost s;
  s.kind = CostKind::kFeaturized;
  s.style = "custom";
  s.featurized = std::make_shared<FeaturizedCost>(c.robot, features, w, T);
  c.cost = s.featurized;
  c.style = s;
  c.kind = "featurized";
  return c;
}

PyCost LoadCost(const std::string& path, const PyTask& task) {
  PyCost c;
  c.robot = task.robot();
  StyleCost s = LoadStyleCost(path, c.robot);
  c.cost = s.cost();
  c.kind = ToString(s.kind);
  c.style = std::move(s);
  return c;
}

// The planning cost of the CLI (tools/command_util.cc MakeCost): style + lambda SSD.
WeightedSumCost PlanCost(const py::object& cost, double lambda) {
  if (cost.is_none()) return PlanningCost(nullptr, 1.0);
  const PyCost& c = cost.cast<const PyCost&>();
  if (c.kind == "ssd") return PlanningCost(nullptr, 1.0);
  return PlanningCost(&*c.style, lambda);
}

// ---------------------------------------------------------------------------------------------
// Tracked motions

py::dict TrackedDict(const TrackedMotion& m) {
  const int N = m.num_steps(), T = static_cast<int>(m.waypoint_time.size());
  py::array_t<double> pos({N, 3}), quat({N, 4}), vel({N, 3}), dir({N, 3}), wpos({T, 3});
  auto P = pos.mutable_unchecked<2>();
  auto Q = quat.mutable_unchecked<2>();
  auto V = vel.mutable_unchecked<2>();
  auto R = dir.mutable_unchecked<2>();
  for (int k = 0; k < N; ++k) {
    const EeState& e = m.ee[k];
    for (int i = 0; i < 3; ++i) {
      P(k, i) = e.position[i];
      V(k, i) = e.velocity[i];
      R(k, i) = e.direction[i];
    }
    Q(k, 0) = e.orientation.w();
    Q(k, 1) = e.orientation.x();
    Q(k, 2) = e.orientation.y();
    Q(k, 3) = e.orientation.z();
  }
  auto W = wpos.mutable_unchecked<2>();
  for (int t = 0; t < T; ++t)
    for (int i = 0; i < 3; ++i) W(t, i) = m.waypoint_ee[t].position[i];
  py::dict d;
  d["joint_names"] = m.joint_names;
  d["duration"] = m.duration;
  d["times"] = ToArray(m.time);
  d["joints"] = Transposed(m.q);
  d["joint_velocities"] = Transposed(m.qd);
  d["reference"] = Transposed(m.q_ref);
  d["torques"] = Transposed(m.tau);
  d["ee_position"] = pos;
  d["ee_quaternion"] = quat;
  d["ee_velocity"] = vel;
  d["ee_direction"] = dir;
  d["waypoint_times"] = ToArray(m.waypoint_time);
  d["waypoint_joints"] = Transposed(m.waypoint_q);
  d["waypoint_ee_position"] = wpos;
  d["report"] = JsonToPy(ToJson(m.report));
  d["ok"] = m.report.ok();
  return d;
}

// A simulated motion kept for the rater that reads it (SimulatedRater.probability_a).
struct PyTracked {
  TrackedMotion motion;
};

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

// ---------------------------------------------------------------------------------------------
// The functions

py::tuple Plan(const PyTask& t, const py::handle& instance, const py::object& cost, int T,
               double duration, double lambda, int max_iterations, const py::object& initial) {
  const Instance& inst = FindInstance(t, instance);
  if (T <= 0) T = t.task.T;
  if (!(duration > 0)) duration = t.task.duration;
  if (T < 3) throw py::value_error("T: expected at least 3 waypoints, got " + std::to_string(T));
  if (T > 1000)
    throw py::value_error("T: expected at most 1000 waypoints, got " + std::to_string(T));
  const WeightedSumCost c = PlanCost(cost, lambda);
  PlannerOptions po;
  if (max_iterations > 0) po.max_iterations = max_iterations;
  std::optional<Eigen::MatrixXd> init;
  if (!initial.is_none()) {
    init = Waypoints(initial, t.dof(), "initial");
    if (init->cols() != T)
      throw py::value_error("initial: expected shape (" + std::to_string(T) + ", " +
                            std::to_string(t.dof()) + ")");
  }
  Trajectory traj;
  SolveResult r;
  {
    py::gil_scoped_release release;
    PyTask& task = const_cast<PyTask&>(t);
    std::unique_ptr<Planner> planner =
        max_iterations > 0 ? std::make_unique<Planner>(t.model->world(), po) : task.TakePlanner();
    r = planner->Plan(c, inst.start, inst.goal, T, duration, t.task.name + "/" + inst.name, &traj,
                      init ? &*init : nullptr);
    if (max_iterations <= 0) task.GivePlanner(std::move(planner));
  }
  py::dict result = JsonToPy(ToJson(r));
  result["ok"] = r.ok();
  result["message"] = r.message;
  result["duration"] = duration;
  return py::make_tuple(Transposed(traj.waypoints), result);
}

TrackedMotion Simulate(const PyTask& t, const py::handle& wp, double duration, double hold_s) {
  Trajectory traj;
  traj.waypoints = Waypoints(wp, t.dof());
  traj.duration = duration > 0 ? duration : t.task.duration;
  if (!(hold_s >= 0) || hold_s > 60) throw py::value_error("hold_s: expected 0 to 60 s");
  traj.Validate("waypoints");
  TrackingOptions o;
  o.hold_s = hold_s;
  py::gil_scoped_release release;
  return Execute(*t.model, traj, o);
}

void Register(py::module_& m) {
  static py::exception<RaterError> rater_error(m, "RaterError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const RaterError& e) {
      PyErr_SetString(rater_error.ptr(), e.what());
    }
  });

  py::class_<PyInstance>(m, "Instance", "A start/goal pair of a task, in joint space (rad).")
      .def_readonly("name", &PyInstance::name)
      .def_readonly("split", &PyInstance::split, "\"train\" or \"held_out\"")
      .def_property_readonly(
          "start", [](const PyInstance& i) { return ToArray(i.start); }, "ndarray[D], rad")
      .def_property_readonly(
          "goal", [](const PyInstance& i) { return ToArray(i.goal); }, "ndarray[D], rad")
      .def("__repr__", [](const PyInstance& i) {
        return "<stylecost.Instance " + i.name + " (" + i.split + ")>";
      });

  py::class_<PyTask, std::shared_ptr<PyTask>>(
      m, "Task", "A task file with its scene and its instances solved by IK (load_task).")
      .def_property_readonly("name", [](const PyTask& t) { return t.task.name; })
      .def_property_readonly("file", [](const PyTask& t) { return t.task.file; })
      .def_property_readonly("scene_path", [](const PyTask& t) { return t.task.scene_path; })
      .def_property_readonly(
          "T", [](const PyTask& t) { return t.task.T; }, "waypoints")
      .def_property_readonly(
          "duration", [](const PyTask& t) { return t.task.duration; }, "s")
      .def_property_readonly("dof", &PyTask::dof, "D, the arm's joints")
      .def_property_readonly("joint_names",
                             [](const PyTask& t) { return t.model->world().robot.joint_names; })
      .def_property_readonly(
          "instances",
          [](const PyTask& t) {
            std::vector<PyInstance> v;
            for (const auto& i : t.instances) v.push_back(ToPy(i));
            return v;
          },
          "every instance, train first")
      .def(
          "instance", [](const PyTask& t, const py::handle& i) { return ToPy(FindInstance(t, i)); },
          py::arg("name"), "An instance by name (or index).")
      .def("__repr__", [](const PyTask& t) {
        return "<stylecost.Task " + t.task.name + ": " + std::to_string(t.instances.size()) +
               " instances, T=" + std::to_string(t.task.T) + ">";
      });

  m.def("load_task", &LoadPyTask, py::arg("name_or_path"), py::arg("seed") = 1,
        "Loads a shipped task (\"carry\", \"place\", \"handover\") or a task file, and solves its "
        "instances (IK seeded by seed, as `stylecost plan --seed`).");
  m.def(
      "generate",
      [](const PyTask& t, int count, uint64_t seed) {
        if (count < 1 || count > 100000) throw py::value_error("count: expected 1 to 100000");
        std::vector<Instance> v;
        {
          py::gil_scoped_release release;
          v = GenerateInstances(t.task, t.model->world(), count, seed);
        }
        std::vector<PyInstance> out;
        for (const auto& i : v) out.push_back(ToPy(i));
        return out;
      },
      py::arg("task"), py::arg("count"), py::arg("seed") = 1,
      "count random collision-free instances from the task's generator (reproducible).");

  // Costs.
  py::class_<PyCost>(m, "Cost",
                     "A cost on waypoints ndarray[T, D] (rad): ssd(), FeaturizedCost, load_cost.")
      .def_property_readonly(
          "kind", [](const PyCost& c) { return c.kind; }, "\"ssd\", \"featurized\" or \"neural\"")
      .def_property_readonly(
          "style", [](const PyCost& c) { return c.style ? c.style->style : std::string(); })
      .def_property_readonly(
          "T",
          [](const PyCost& c) -> py::object {
            if (c.style && c.style->featurized) return py::int_(c.style->featurized->T());
            return py::none();
          },
          "waypoints a featurized cost expects (None: any)")
      .def_property_readonly("features",
                             [](const PyCost& c) {
                               return c.style && c.style->featurized
                                          ? c.style->featurized->feature_names()
                                          : std::vector<std::string>{};
                             })
      .def_property_readonly(
          "weights",
          [](const PyCost& c) -> py::object {
            if (c.style && c.style->featurized) return ToArray(c.style->featurized->weights());
            return py::none();
          },
          "featurized: ndarray[k]")
      .def_property_readonly(
          "weight_labels",
          [](const PyCost& c) {
            return c.style && c.style->featurized ? c.style->featurized->WeightLabels()
                                                  : std::vector<std::string>{};
          },
          "featurized: \"radius\", ..., \"velocity[3]\"")
      .def_property_readonly("training",
                             [](const PyCost& c) -> py::object {
                               return c.style ? JsonToPy(c.style->training) : py::none();
                             })
      .def("value", &CostValue, py::arg("waypoints"), "C(x) for waypoints ndarray[T, D] (rad).")
      .def("value_and_gradient", &CostValueAndGradient, py::arg("waypoints"),
           "(C(x), dC/dx as ndarray[T, D]).")
      .def(
          "gradient",
          [](const PyCost& c, const py::handle& wp) { return CostValueAndGradient(c, wp)[1]; },
          py::arg("waypoints"), "dC/dx as ndarray[T, D] (exact).")
      .def(
          "save",
          [](const PyCost& c, const std::string& path) {
            if (!c.style) throw py::value_error("save: SSD has no cost file");
            SaveStyleCost(path, *c.style, c.robot->joint_names);
          },
          py::arg("path"), "Writes the cost file (format stylecost.cost).")
      .def("__repr__",
           [](const PyCost& c) { return "<stylecost.Cost " + c.cost->Describe() + ">"; });

  m.def(
      "ssd",
      [] {
        PyCost c;
        c.cost = std::make_shared<SsdCost>();
        c.kind = "ssd";
        return c;
      },
      "C_ssd(x) = sum_t ||x[t+1] - x[t]||^2 (rad^2), the paper's Eq. 2.");
  m.def("FeaturizedCost", &MakeFeaturized, py::arg("task"), py::arg("features"), py::arg("weights"),
        py::arg("T") = 10,
        "w^T phi(x) on the task's arm: features from \"radius\", \"height\", \"orientation\", "
        "\"velocity\" (T - 1 values); weights ndarray[k] with k = feature_dimension(features, T).");
  struct NeuralTag {};
  py::class_<NeuralTag>(m, "NeuralCost", "Neural cost files (the MLP of Section II-E).")
      .def_static(
          "load",
          [](const std::string& path, const PyTask& task) {
            PyCost c = LoadCost(path, task);
            if (c.kind != "neural")
              throw py::value_error(path + ": kind: expected a neural cost file, got " + c.kind +
                                    " (load_cost reads either)");
            return c;
          },
          py::arg("path"), py::arg("task"), "A neural cost file on the task's arm, as a Cost.");
  m.def("feature_dimension", &FeatureDimension, py::arg("features"), py::arg("T") = 10);
  m.def("load_cost", &LoadCost, py::arg("path"), py::arg("task"),
        "A learned cost file (featurized or neural) on the task's arm.");
  m.def(
      "features",
      [](const PyTask& t, const py::handle& wp, std::vector<std::string> names) {
        const Eigen::MatrixXd x = Waypoints(wp, t.dof());
        if (names.empty()) names = FeatureNames();
        const WaypointStates s = KinematicStates(t.model->world().robot, x);
        py::dict d;
        for (const auto& n : names) {
          const auto f = MakeFeature(n);
          Eigen::VectorXd v(f->Size(s.T()));
          f->Values(s, v);
          d[py::str(n)] = ToArray(v);
        }
        return d;
      },
      py::arg("task"), py::arg("waypoints"), py::arg("names") = std::vector<std::string>{},
      "phi(x) by feature name (forward kinematics of the waypoints): {name: ndarray}.");

  // Execution and rendering.
  py::class_<PyTracked>(m, "Tracked", "A motion executed in MuJoCo (simulate).")
      .def_property_readonly(
          "data", [](const PyTracked& t) { return TrackedDict(t.motion); },
          "the arrays and the report (see simulate)")
      .def_property_readonly("ok", [](const PyTracked& t) { return t.motion.report.ok(); });
  m.def(
      "simulate",
      [](const PyTask& t, const py::handle& wp, double duration, double hold_s, bool keep) {
        TrackedMotion mo = Simulate(t, wp, duration, hold_s);
        py::dict d = TrackedDict(mo);
        if (keep) d["motion"] = PyTracked{std::move(mo)};
        return d;
      },
      py::arg("task"), py::arg("waypoints"), py::arg("duration") = 0.0, py::arg("hold_s") = 0.0,
      py::arg("keep") = false,
      "Executes waypoints ndarray[T, D] (rad) over duration s (0: the task's) on the task's "
      "MuJoCo arm with PD tracking. Returns a dict of numpy arrays over the N control steps: "
      "times[N] (s), joints[N, D], joint_velocities[N, D], reference[N, D], torques[N, D], "
      "ee_position[N, 3] (world, m), ee_quaternion[N, 4] (w, x, y, z), ee_velocity[N, 3] (m/s), "
      "ee_direction[N, 3]; at the waypoint times waypoint_times[T], waypoint_joints[T, D], "
      "waypoint_ee_position[T, 3]; report (the tracking report) and ok. keep=True adds "
      "\"motion\", a Tracked for SimulatedRater.probability_a.");
  m.def(
      "render",
      [](const PyTask& t, const py::handle& wp, const std::string& path, const std::string& preset,
         double duration, const py::object& other, int width, int height, double fps,
         const std::string& camera, double hold_s) {
        std::vector<TrackedMotion> motions;
        motions.push_back(Simulate(t, wp, duration, hold_s));
        if (!other.is_none()) motions.push_back(Simulate(t, other, duration, hold_s));
        ClipOptions clip;
        clip.preset = ParseRenderPreset(preset);
        clip.width = width;
        clip.height = height;
        clip.fps = fps;
        clip.camera = camera;
        const std::string ext = fs::path(path).extension().string();
        if (ext != ".mp4" && ext != ".webm" && ext != ".png")
          throw py::value_error("path: expected .mp4, .webm or .png, got '" + path + "'");
        ClipStats s;
        {
          py::gil_scoped_release release;
          std::vector<const TrackedMotion*> ptrs;
          for (const auto& mo : motions) ptrs.push_back(&mo);
          const std::vector<std::string> labels = motions.size() == 2
                                                      ? std::vector<std::string>{"A", "B"}
                                                      : std::vector<std::string>{""};
          const int still =
              ext == ".png" ? static_cast<int>(motions[0].duration * clip.fps / 2) : -1;
          s = RenderClip(*t.model, ptrs, labels, path, clip, still);
        }
        py::dict d;
        d["path"] = path;
        d["frames"] = s.frames;
        d["width"] = s.width;
        d["height"] = s.height;
        d["seconds"] = s.wall_s;
        d["gl_renderer"] = s.gl_renderer;
        return d;
      },
      py::arg("task"), py::arg("waypoints"), py::arg("path"), py::arg("preset") = "fast",
      py::arg("duration") = 0.0, py::arg("other") = py::none(), py::arg("width") = 640,
      py::arg("height") = 480, py::arg("fps") = 30.0, py::arg("camera") = "front",
      py::arg("hold_s") = 0.5,
      "Simulates and renders waypoints [T, D] (and `other` side by side as A and B) to .mp4, "
      ".webm or .png (the middle frame). Presets: \"fast\", \"study\".");
  m.def(
      "render_frame",
      [](const PyTask& t, const py::handle& wp, double time, const std::string& preset,
         double duration, int width, int height, const std::string& camera) {
        const TrackedMotion mo = Simulate(t, wp, duration, 0.0);
        const double when = time < 0 ? 0.5 * mo.duration : time;
        Image im;
        {
          py::gil_scoped_release release;
          Renderer r(*t.model, width, height, 1, ParseRenderPreset(preset), camera);
          View v;
          v.q = mo.JointsAt(when);
          r.Render({v}, &im);
        }
        py::array_t<uint8_t> a({im.height, im.width, 3});
        std::copy(im.rgb.begin(), im.rgb.end(), a.mutable_data());
        return a;
      },
      py::arg("task"), py::arg("waypoints"), py::arg("time") = -1.0, py::arg("preset") = "fast",
      py::arg("duration") = 0.0, py::arg("width") = 640, py::arg("height") = 480,
      py::arg("camera") = "front",
      "The tracked motion at `time` s (default: the middle) as ndarray[height, width, 3] uint8 "
      "(RGB, rows top to bottom).");

  // Planning.
  m.def("plan", &Plan, py::arg("task"), py::arg("instance"), py::arg("cost") = py::none(),
        py::arg("T") = 0, py::arg("duration") = 0.0, py::arg("lam") = 1.0,
        py::arg("max_iterations") = 0, py::arg("initial") = py::none(),
        "Plans an instance (name, index or Instance) of the task under cost + lam * SSD (SSD "
        "alone when cost is None or ssd()), with T waypoints over duration s (0: the task's), "
        "as `stylecost plan`. Returns (waypoints ndarray[T, D] in rad, result) with the result's "
        "status, ok, iterations, wall_time_s, cost, cost_terms, min_clearance_m and message.");

  // Raters and learning.
  py::class_<PySimulatedRater>(m, "SimulatedRater",
                               "A built-in simulated rater of a paper style (happy, sad, "
                               "hesitant): Boltzmann choice with a lapse, seeded.")
      .def(py::init([](const std::string& style, double beta, double lapse, uint64_t seed,
                       double tie_band) {
             if (!HasBuiltinRater(style))
               throw py::value_error("style: no built-in simulated rater for '" + style +
                                     "' (happy, sad, hesitant)");
             if (!(beta >= 0)) throw py::value_error("beta: expected >= 0");
             if (!(lapse >= 0 && lapse <= 1)) throw py::value_error("lapse: expected 0 to 1");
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
      [](const std::string& style, const std::string& kind, const py::object& rater, int labels,
         int batch, const std::vector<std::string>& tasks, uint64_t seed,
         const std::string& label_log, bool resume, const std::string& queries,
         const std::vector<std::string>& features, int T, double duration, double lambda,
         const std::string& out, const py::object& progress) {
        TrainOptions o;
        o.style = style;
        const auto k = CostKindFromString(kind == "nn" ? "neural" : kind);
        if (!k) throw py::value_error("kind: expected featurized or neural, got '" + kind + "'");
        o.kind = *k;
        o.labels = labels;
        o.batch = batch;
        o.seed = seed;
        o.features = features;
        o.T = T;
        o.duration = duration;
        o.lambda = lambda;
        o.fields = {"labels", "batch", "T", "features", "tasks", "candidates", "ensemble"};
        if (!queries.empty()) {
          const auto s = QueryStrategyFromString(queries);
          if (!s)
            throw py::value_error(
                "queries: expected random, information_gain or disagreement, got '" + queries +
                "'");
          (o.kind == CostKind::kNeural ? o.queries.neural_strategy : o.queries.strategy) = *s;
        }
        o.label_log = label_log;
        if (!label_log.empty() && fs::exists(label_log)) {
          if (!resume)
            throw py::value_error("label_log: " + label_log +
                                  " exists; give resume=True to continue it, or another path");
          o.replay = ReadLabelLog(label_log);
        }
        std::unique_ptr<Rater> owned;
        std::unique_ptr<PyRater> py_rater;
        Rater* r = nullptr;
        if (py::isinstance<PySimulatedRater>(rater)) {
          const auto& s = rater.cast<const PySimulatedRater&>();
          owned = std::make_unique<SimulatedRater>(s.style, s.beta, s.lapse, s.seed, s.tie_band);
          r = owned.get();
        } else if (py::isinstance<py::str>(rater) && rater.cast<std::string>() == "simulated") {
          if (!HasBuiltinRater(style))
            throw py::value_error("rater: no built-in simulated rater for style '" + style +
                                  "'; give a Python callable");
          owned = std::make_unique<SimulatedRater>(style, 5.0, 0.05, seed);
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
            LoadTrainingScenes(tasks, {}, PlannerOptions(), seed, "tasks");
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
        PyCost c;
        c.robot = std::make_shared<RobotModel>(scenes.front().model->world().robot);
        c.cost = res.cost.cost();
        c.kind = ToString(res.cost.kind);
        c.style = res.cost;
        if (!out.empty()) SaveStyleCost(out, res.cost, c.robot->joint_names);
        py::dict d;
        d["cost"] = c;
        d["labels"] = res.pairs.size();
        d["seconds"] = res.seconds;
        d["batches"] = res.batches.size();
        d["label_log"] = label_log;
        return d;
      },
      py::arg("style"), py::arg("kind") = "featurized", py::arg("rater") = "simulated",
      py::arg("labels") = 16, py::arg("batch") = 4,
      py::arg("tasks") = std::vector<std::string>{"carry", "place", "handover"},
      py::arg("seed") = 1, py::arg("label_log") = "", py::arg("resume") = false,
      py::arg("queries") = "", py::arg("features") = std::vector<std::string>{}, py::arg("T") = 10,
      py::arg("duration") = 3.0, py::arg("lam") = 1.0, py::arg("out") = "",
      py::arg("progress") = py::none(),
      "Learns a style cost from pairwise answers, as `stylecost train`. rater: \"simulated\" "
      "(the style's built-in rater), a SimulatedRater, or a callable taking a query dict (id, "
      "style, question, task, instance, batch, and a and b: the motions as simulate returns "
      "them plus waypoints[T, D] and video) and returning \"A\", \"B\" or \"tie\". Every answer "
      "goes to label_log as it arrives (resume=True continues an existing log). A rater that "
      "raises stops training with its exception. Returns {cost, labels, seconds, batches}.");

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
  m.attr("__version__") = STYLECOST_VERSION;
  // "condensed" (the default with Debian's Ipopt 3.11.9) or "mumps" (serialized: not
  // thread-safe, so threads do not plan in parallel).
  m.attr("linear_solver") = PlannerOptions::DefaultLinearSolver();
}

}  // namespace
}  // namespace stylecost

PYBIND11_MODULE(stylecost, m) {
  m.doc() =
      "stylecost: robot motion style costs (Zhou and Dragan, IROS 2018): tasks, planning "
      "(Ipopt, FCL), MuJoCo execution, OSMesa rendering, featurized and neural costs, raters, "
      "learning from preferences, experiments. Waypoints are ndarray[T, D] float64 in rad.";
  stylecost::Register(m);
}
