// sampling_internal.h — internal: building and seeding the OMPL-based planners, and turning their
// tree paths into dense pliant waypoints. Shared by the planner adapter and the benchmark.
#pragma once

#include <ompl/base/Planner.h>

#include <memory>
#include <string>
#include <vector>

#include "ompl_space.h"
#include "pliant/core/planner.h"

namespace pliant::planners::detail {

/// Parameters of trrt / gradient_trrt / ompl_trrt (defaults as declared in sampling.cpp).
struct SamplingParams {
  double range = 0, goal_bias = 0.0, init_temperature = 1e-6, temp_change_factor = 1.1;
  double frontier_threshold = 0, frontier_node_ratio = 0.1, cost_threshold = 1e30, k_constant = 0;
  double motion_step = 0, gradient_step = 0;
  long long max_iterations = 0, smooth = 0, max_states_failed = 10, gradient_max_steps = 20;
  bool peak_edge_test = false;
};

/// The parameters of a planner made by make_sampling_planner (after its ParamSet was applied).
/// @throws core::Error for any other planner.
const SamplingParams& sampling_params(const core::Planner& planner);

/// Create the OMPL planner of `kind` on `cs` with `params` (not yet seeded).
ob::PlannerPtr build_planner(const std::string& kind, const std::shared_ptr<CostSpace>& cs,
                             const SamplingParams& params);
/// Seed the planner's own RNG and the samplers it will allocate (call before setup()/solve()).
void seed_planner(const ob::PlannerPtr& planner, const CostSpace& cs, unsigned long long seed);
/// Counters of the last solve (our planners) plus the node count.
std::map<std::string, double> planner_stats(const ob::PlannerPtr& planner);

/// Waypoints at motion_step resolution along a path of states, each with its Eq. 1 cost.
std::vector<core::Waypoint> densify(const CostSpace& cs, const std::vector<const ob::State*>& states);
/// Random shortcuts that never raise the cost integral (and shorten the path).
std::vector<core::Waypoint> shortcut(const CostSpace& cs, std::vector<core::Waypoint> w, long long attempts,
                                     unsigned long long seed);

}  // namespace pliant::planners::detail
