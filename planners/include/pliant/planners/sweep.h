// sweep.h — Pareto sweeps of the astar planner over p (paper §IV-A, Figs. 5–6): run A* for many
// values of p in parallel, group equivalent paths (same length and deformation) into path classes, and extract the
// Pareto front between path length and deformation.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pliant/core/planner.h"

namespace pliant::planners {

struct SweepRequest {
  const core::World* world = nullptr;
  core::Pose start, goal;
  std::vector<double> p_values;
  std::map<std::string, std::string> params;                          ///< other astar parameters (connectivity, …)
  unsigned threads = 0;                                               ///< 0 = all cores
  double time_limit = 60.0;                                           ///< per run
  std::function<void(std::size_t done, std::size_t total)> progress;  ///< called from worker threads
};

struct SweepRun {
  double p = 0.0;
  core::PlanStatus status = core::PlanStatus::NoPath;
  double length_steps = 0.0;
  double length_m = 0.0;
  double deformation = 0.0;
  double expansions = 0.0;
  double plan_time = 0.0;
  int path_class = -1;  ///< index into SweepResult::classes, -1 when unsolved
};

/// @brief Runs whose paths have the same length and the same deformation (to 1e-9 relative).
/// The class keeps the waypoints of its lowest-p run.
struct PathClass {
  int id = 0;
  double length_steps = 0.0;
  double length_m = 0.0;
  double deformation = 0.0;
  double p_min = 0.0, p_max = 0.0;  ///< range of p that produced it
  std::size_t runs = 0;
  bool pareto = false;  ///< on the length/deformation Pareto front
  std::vector<core::Waypoint> waypoints;
};

struct SweepResult {
  std::vector<SweepRun> runs;      ///< in the order of p_values
  std::vector<PathClass> classes;  ///< in order of first appearance by increasing p
  double wall_time = 0.0;
  double lattice_time = 0.0;  ///< time to evaluate every lattice state once
};

/// @brief Parse "a:b:step" (inclusive, rounded to the step) or a comma list "0,0.01,0.5".
/// @throws Error naming the text.
std::vector<double> parse_p_range(const std::string& text);

/// @brief Run the sweep. Lattice state costs are computed once and shared by all runs.
SweepResult run_sweep(const SweepRequest& request);

}  // namespace pliant::planners
