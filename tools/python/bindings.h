// The Python module `stylecost` (pybind11): what its two files share. Waypoints are
// ndarray[T, D] float64 in radians (row t is waypoint t; C++ holds the same numbers as a D x T
// column-major matrix, so the memory is shared in layout). The GIL is released while C++ plans,
// simulates, renders, trains and runs experiments; a Python rater's calls take it back.
// stylecost's input errors (InputError) become ValueError with the same "FILE:LINE: field: ..."
// message; rater failures become stylecost.RaterError; an exception raised by a Python rater
// stops training and reaches the caller unchanged (the answers before it are in the label log).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>  // in every file of the module: the same casters everywhere

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/config_rule.h"
#include "core/cost.h"
#include "core/kinematics.h"
#include "learn/style_cost.h"
#include "sim/executor.h"

namespace stylecost::bindings {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Any cost a Python user holds: its C++ cost, the robot it reads, and (learned) its file data.
struct PyCost {
  std::shared_ptr<const Cost> cost;
  std::shared_ptr<const RobotModel> robot;  // null for SSD
  std::optional<StyleCost> style;           // a learned or weight-given style cost
  std::string kind;                         // "ssd", "featurized", "neural"
};

// A simulated motion kept for the rater that reads it (SimulatedRater.probability_a).
struct PyTracked {
  TrackedMotion motion;
};

// numpy <-> Eigen (bindings.cc). A [rows, cols] float64 array (any float dtype is cast, -1:
// any size); ValueError naming `what` and the expected `shape` otherwise, or for NaN/inf.
Eigen::MatrixXd Matrix(const py::handle& obj, const char* what, int rows, int cols,
                       const char* shape);
// Waypoints [T, D] as the D x T matrix C++ plans with (T >= 3).
Eigen::MatrixXd Waypoints(const py::handle& obj, int D, const char* what = "waypoints");
Eigen::VectorXd Vector(const py::handle& obj, const char* what, int n);
// A column-major matrix (rows x cols) as ndarray[cols, rows] (its transpose, C order).
py::array_t<double> Transposed(const Eigen::MatrixXd& m);
py::array_t<double> ToArray(const Eigen::VectorXd& v);
py::object JsonToPy(const nlohmann::json& j);
// A tracked motion as a dict of numpy arrays (simulate's documented result).
py::dict TrackedDict(const TrackedMotion& m);

// Arguments get the CLI's bounds (ValueError/TypeError naming the argument).
// A number its rule accepts (finite always): "name: expected a finite number >= 0, got -1".
double CheckArg(const char* name, double v, const Rule& rule);
// T: 3 to kMaxWaypoints waypoints, else ValueError naming `name` (the one rule of every T
// argument; "0 (the task's) or" in the message when `zero_is_task`).
int CheckWaypoints(int T, const char* name, bool zero_is_task = false);
// T: 0 is `task_T`; else CheckWaypoints.
int WaypointsOr(int T, int task_T, const char* name = "T");
// A duration in s: 0 is `task_s`; else finite, in (0, 600].
double DurationOr(double d, double task_s, const char* name = "duration");
// cost: None, or a stylecost Cost (TypeError naming what was given otherwise).
const PyCost* CostArg(const py::object& cost, const char* name = "cost");

// The raters, train, run_experiment and read_metrics (learning_bindings.cc).
void RegisterLearning(py::module_& m);

}  // namespace stylecost::bindings
