// Planner options, solve statuses and results as text and JSON.
#include "core/planning/optimizer.h"

namespace stylecost {

const char* ToString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSuccess:
      return "success";
    case SolveStatus::kInvalidInput:
      return "invalid_input";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kIterationLimit:
      return "iteration_limit";
    case SolveStatus::kPathInCollision:
      return "path_in_collision";
    case SolveStatus::kSolverError:
      return "solver_error";
  }
  return "unknown";
}

const char* PlannerOptions::DefaultLinearSolver() {
#if STYLECOST_CONDENSED_KKT
  return "condensed";
#else
  return "mumps";
#endif
}

std::string PlannerOptions::Validate() const {
#if STYLECOST_CONDENSED_KKT
  if (linear_solver != "condensed" && linear_solver != "mumps")
    return "linear_solver: expected condensed or mumps, got '" + linear_solver + "'";
#else
  if (linear_solver != "mumps")
    return "linear_solver: expected mumps (this build has no condensed solver: Ipopt is not "
           "3.11.9), got '" +
           linear_solver + "'";
#endif
  if (!(path.margin >= 0)) return "path.margin: must be >= 0 m";
  if (!(path.cap_distance > path.margin)) return "path.cap_distance: must exceed path.margin";
  if (path.samples_per_segment < 2) return "path.samples_per_segment: must be >= 2";
  if (max_iterations < 1) return "max_iterations: must be >= 1";
  if (iterations_per_waypoint < 1) return "iterations_per_waypoint: must be >= 1";
  if (!(tolerance > 0)) return "tolerance: must be > 0";
  if (!(dense_check_spacing > 0)) return "dense_check_spacing: must be > 0 m";
  if (!(guess_check_spacing > 0)) return "guess_check_spacing: must be > 0 m";
  if (!(guess_screen_factor >= 1)) return "guess_screen_factor: must be >= 1";
  if (max_refinements < 0) return "max_refinements: must be >= 0";
  return "";
}

nlohmann::json ToJson(const SolveResult& r) {
  nlohmann::json terms = nlohmann::json::object();
  for (const auto& [n, v] : r.cost_terms) terms[n] = v;
  return {{"status", ToString(r.status)},
          {"solver_status", r.solver_status},
          {"iterations", r.iterations},
          {"wall_time_s", r.wall_time_s},
          {"eval_time_s", r.eval_time_s},
          {"check_time_s", r.check_time_s},
          {"cost", r.cost},
          {"cost_terms", terms},
          {"max_constraint_violation", r.max_constraint_violation},
          {"samples_per_segment", r.samples_per_segment},
          {"pairs_used", r.pairs_used},
          {"constraint_rows", r.constraint_rows},
          {"jacobian_nonzeros", r.jacobian_nonzeros},
          {"rounds", r.rounds},
          {"restarts", r.restarts},
          {"stalled", r.stalled},
          {"min_clearance_m", r.check.min_clearance},
          {"closest_pair", r.check.closest_pair},
          {"max_joint_limit_violation_rad", r.check.max_limit_violation},
          {"message", r.message}};
}

}  // namespace stylecost
