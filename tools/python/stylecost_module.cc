// The Python module `stylecost` (pybind11): tasks, planning, execution, rendering and costs
// here, raters, learning and experiments in learning_bindings.cc; conventions in bindings.h.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/planning/optimizer.h"
#include "core/style_features.h"
#include "learn/kinds/featurized.h"
#include "learn/raters.h"
#include "learn/trainer.h"
#include "sim/render.h"
#include "sim/video.h"
#include "tasks/robot_file.h"
#include "tasks/task.h"
#include "tools/python/bindings.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace stylecost::bindings {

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

std::shared_ptr<PyTask> LoadPyTask(const std::string& name_or_path, uint64_t seed,
                                   const std::string& robot) {
  auto t = std::make_shared<PyTask>();
  t->task = LoadTask(ResolveTaskPath(name_or_path));
  t->model = LoadScene(t->task.scene_path, robot);
  t->instances = ResolveInstances(t->task, t->model->world(), seed);
  t->seed = seed;
  return t;
}

// A name or index of the task's instances, or an Instance itself (e.g. from generate(), which
// the task does not list): then its own start and goal.
Instance FindInstance(const PyTask& t, const py::handle& inst) {
  if (py::isinstance<py::int_>(inst)) {
    long i = -1;
    try {
      i = inst.cast<long>();
    } catch (const py::cast_error&) {  // beyond a C long (10**20)
    }
    if (i < 0 || i >= static_cast<long>(t.instances.size()))
      throw py::value_error("instance: expected 0 to " + std::to_string(t.instances.size() - 1) +
                            ", got " + std::string(py::str(inst)));
    return t.instances[i];
  }
  std::string name;
  if (py::isinstance<PyInstance>(inst)) {
    const PyInstance p = inst.cast<PyInstance>();
    const long D = t.model->world().robot.dof();
    if (p.start.size() != D || p.goal.size() != D)
      throw py::value_error("instance: " + p.name + " has " + std::to_string(p.start.size()) +
                            " joints, the task's robot " + std::to_string(D));
    return Instance{p.name, p.split, p.start, p.goal};
  }
  if (py::isinstance<py::str>(inst))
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
  CheckWaypoints(T, "T");
  for (const auto& f : features) MakeFeature(f);  // InputError for an unknown name
  const int n = FeatureDimension(features, T);
  const Eigen::VectorXd w = Vector(weights, "weights", n);
  PyCost c;
  c.robot = task.robot();
  StyleCost s =
      MakeFeaturizedStyleCost("custom", std::make_shared<FeaturizedCost>(c.robot, features, w, T));
  c.cost = s.cost();
  c.kind = s.kind_name();
  c.style = s;
  return c;
}

PyCost LoadCost(const std::string& path, const PyTask& task) {
  PyCost c;
  c.robot = task.robot();
  StyleCost s = LoadStyleCost(path, c.robot);
  c.cost = s.cost();
  c.kind = s.kind_name();
  c.style = std::move(s);
  return c;
}

// The planning cost of the CLI (tools/cli/command_util.cc MakeCostBlend): style + lambda SSD, or
// a blend [(cost, weight), ...] of learned costs + lambda SSD.
WeightedSumCost PlanCost(const py::object& cost, double lambda) {
  CheckArg("lam", lambda, Rule::NonNegative());
  if (py::isinstance<py::list>(cost)) {
    std::vector<std::pair<const StyleCost*, double>> blend;
    const py::list items = cost.cast<py::list>();
    for (size_t i = 0; i < items.size(); ++i) {
      const std::string at = "cost[" + std::to_string(i) + "]";
      if (!py::isinstance<py::tuple>(items[i]) || py::len(items[i]) != 2)
        throw py::value_error(at + ": expected a (cost, weight) tuple");
      const py::tuple t = items[i].cast<py::tuple>();
      const PyCost* pc = CostArg(py::object(t[0]), at.c_str());
      if (!pc || !pc->style)
        throw py::value_error(at + ": expected a learned cost (load_cost, train) and a weight");
      const double w = t[1].cast<double>();
      CheckArg((at + " weight").c_str(), w, Rule::NonNegative());
      blend.push_back({&*pc->style, w});
    }
    return BlendedCost(blend, lambda);
  }
  const PyCost* pc = CostArg(cost);
  if (!pc) return PlanningCost(nullptr, 1.0);
  const PyCost& c = *pc;
  if (c.kind == "ssd") return PlanningCost(nullptr, 1.0);
  return PlanningCost(&*c.style, lambda);
}

// ---------------------------------------------------------------------------------------------
// The functions

py::tuple Plan(const PyTask& t, const py::handle& instance, const py::object& cost, int T,
               double duration, double lambda, int max_iterations, const py::object& initial) {
  const Instance inst = FindInstance(t, instance);
  T = WaypointsOr(T, t.task.T);
  duration = DurationOr(duration, t.task.duration);
  if (max_iterations < 0)
    throw py::value_error("max_iterations: expected 0 (the default) or a positive integer, got " +
                          std::to_string(max_iterations));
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
  traj.duration = DurationOr(duration, t.task.duration);
  if (!(hold_s >= 0) || hold_s > 60) throw py::value_error("hold_s: expected 0 to 60 s");
  traj.Validate("waypoints");
  TrackingOptions o;
  o.hold_s = hold_s;
  py::gil_scoped_release release;
  return Execute(*t.model, traj, o);
}

// Sets a Python exception from a C++ message that may quote invalid UTF-8 from the input (a
// bad byte becomes U+FFFD; PyErr_SetString would lose the whole message).
void SetError(PyObject* type, const char* what) {
  PyObject* msg = PyUnicode_DecodeUTF8(what, static_cast<Py_ssize_t>(std::strlen(what)), "replace");
  if (!msg) {
    PyErr_Clear();
    msg = PyUnicode_FromString("(the message could not be decoded)");
  }
  PyErr_SetObject(type, msg);
  Py_XDECREF(msg);
}

void Register(py::module_& m) {
  static py::exception<RaterError> rater_error(m, "RaterError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      SetError(PyExc_ValueError, e.what());
    } catch (const RaterError& e) {
      SetError(rater_error.ptr(), e.what());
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
      .def_property_readonly(
          "robot", [](const PyTask& t) { return t.model->world().robot.name; },
          "the robot's name (empty for a scene with its own arm)")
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
        py::arg("robot") = "",
        "Loads a shipped task (\"carry\", \"place\", \"handover\") or a task file with a robot "
        "(a shipped robot: \"jaco7\" (default), \"panda\", \"ur5e\", or a robot file), and "
        "solves its instances (IK seeded by seed, as `stylecost plan --seed`).");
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
          "kind", [](const PyCost& c) { return c.kind; },
          "\"ssd\" or a learned cost kind (\"featurized\", \"neural\", ...)")
      .def_property_readonly(
          "style", [](const PyCost& c) { return c.style ? c.style->style : std::string(); })
      .def_property_readonly(
          "T",
          [](const PyCost& c) -> py::object {
            if (c.style && c.style->model->T() > 0) return py::int_(c.style->model->T());
            return py::none();
          },
          "waypoints a featurized cost expects (None: any)")
      .def_property_readonly("features",
                             [](const PyCost& c) {
                               const auto w = c.style ? c.style->model->Weights() : std::nullopt;
                               return w ? w->features : std::vector<std::string>{};
                             })
      .def_property_readonly(
          "weights",
          [](const PyCost& c) -> py::object {
            const auto w = c.style ? c.style->model->Weights() : std::nullopt;
            if (w) return ToArray(w->values);
            return py::none();
          },
          "featurized: ndarray[k]")
      .def_property_readonly(
          "weight_labels",
          [](const PyCost& c) {
            const auto w = c.style ? c.style->model->Weights() : std::nullopt;
            return w ? w->labels : std::vector<std::string>{};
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
  m.def(
      "feature_dimension",
      [](const std::vector<std::string>& features, int T) {
        return FeatureDimension(features, CheckWaypoints(T, "T"));
      },
      py::arg("features"), py::arg("T") = 10);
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
        CheckArg("fps", fps, Rule::PositiveAtMost(240));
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
        if (time != -1.0) CheckArg("time", time, Rule::NonNegative());
        const TrackedMotion mo = Simulate(t, wp, duration, 0.0);
        const double when = time == -1.0 ? 0.5 * mo.duration : std::min(time, mo.duration);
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
        "alone when cost is None or ssd(); a list [(cost, weight), ...] blends learned costs: "
        "sum of weight * cost + lam * SSD), with T waypoints over duration s (0: the task's), "
        "as `stylecost plan`. Returns (waypoints ndarray[T, D] in rad, result) with the result's "
        "status, ok, iterations, wall_time_s, cost, cost_terms, min_clearance_m and message.");

  RegisterLearning(m);  // learning_bindings.cc
  m.attr("__version__") = STYLECOST_VERSION;
  // "condensed" (the default with Debian's Ipopt 3.11.9) or "mumps" (serialized: not
  // thread-safe, so threads do not plan in parallel).
  m.attr("linear_solver") = PlannerOptions::DefaultLinearSolver();
}

}  // namespace stylecost::bindings

PYBIND11_MODULE(stylecost, m) {
  m.doc() =
      "stylecost: robot motion style costs (Zhou and Dragan, IROS 2018): tasks, planning "
      "(Ipopt, FCL), MuJoCo execution, OSMesa rendering, featurized and neural costs, raters, "
      "learning from preferences, experiments. Waypoints are ndarray[T, D] float64 in rad.";
  stylecost::bindings::Register(m);
}
