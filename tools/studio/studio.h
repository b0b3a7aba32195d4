// The live style studio (issue 27): a person picks a task and an instance, blends learned costs
// C = sum_i a_i C_i + lambda C_ssd with sliders, and sees the motion replanned, tracked in
// MuJoCo and replayed in a 3D view. This is the studio's work apart from HTTP, so that the tests
// drive it directly; tools/studio/studio_server.h maps the routes here:
//   GET  /api/studio/setup              -> Setup(): tasks and instances, costs, lambda
//   GET  /api/studio/scene?task=NAME    -> Scene(): the task's geometry (MuJoCo's visible geoms,
//                                          meshes, the "front" camera), world frame, z up, m
//   POST /api/studio/plan {task, instance, weights: {NAME: a}, lambda, seq}
//                                       -> Plan(): the plan's figures and the tracked frames
//   POST /api/studio/export {task, instance, weights, lambda, name, video}
//                                       -> Export(): trajectory, blend file and video in out/
// Errors: status >= 400 with {"error": "field: what was expected"}.
#pragma once

#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/planning/optimizer.h"
#include "sim/executor.h"

namespace stylecost {

struct StudioOptions {
  std::vector<std::string> costs;  // "FILE.json[:a]": one slider each, at a (default 1)
  std::string robot;               // shipped name or robot file; empty: jaco7
  std::vector<std::string> tasks = {"carry", "place", "handover"};  // names or task files
  double lambda = 1;                                                // SSD's weight at the start
  PlannerOptions planner;
  double hold_s = 0.5;  // tracking holds the goal this long after the motion, s
  double fps = 30;      // frames sent to the view, per second of motion
  std::string out;      // exports go here (Export() refuses without it)
  uint64_t seed = 1;    // IK of the task instances
};

struct StudioReply {
  int status = 200;
  nlohmann::json body;
};

class Studio {
 public:
  // Loads the tasks, scenes and costs; InputError naming the file or flag that does not fit.
  explicit Studio(StudioOptions o);
  ~Studio();
  nlohmann::json Setup() const;
  StudioReply Scene(const std::string& task) const;
  // Plans (one at a time: a request whose seq is older than the newest seen is answered
  // {superseded: true} without planning), tracks and samples the frames.
  StudioReply Plan(const nlohmann::json& body);
  StudioReply Export(const nlohmann::json& body);

 private:
  struct TaskState;
  struct Request;
  StudioReply Parse(const nlohmann::json& body, Request* r) const;
  WeightedSumCost BlendOf(const Request& r, nlohmann::json* files) const;
  SolveResult PlanRequest(const Request& r, const WeightedSumCost& cost, Trajectory* traj,
                          const Eigen::MatrixXd* initial) const;
  TrackedMotion Track(const Request& r, const Trajectory& traj) const;
  StudioOptions o_;
  std::vector<std::unique_ptr<TaskState>> tasks_;
  std::vector<std::string> names_;  // the sliders' cost names
  nlohmann::json files_;            // [{name, file, style, kind, weight}]
  struct Costs;
  std::unique_ptr<Costs> costs_;
  std::mutex mu_;
  long long newest_seq_ = -1;
};

}  // namespace stylecost
