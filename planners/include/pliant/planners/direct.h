// direct.h — `direct`: the straight SE(3) segment from start to goal, sampled at voxel scale.
// The simplest complete baseline of the registry (OpenRAVE's "straight line" check): it succeeds
// only when every sample on the straight segment is feasible, and reports the Eq. 1 cost of each.
#pragma once

#include "pliant/core/planner.h"

namespace pliant::planners {

/// @brief Straight-segment planner: linear position, spherical-linear orientation.
class DirectPlanner : public core::Planner {
 public:
  DirectPlanner();
  core::PlanResult solve(const core::PlanRequest& request) override;

 private:
  double step_ = 0.0;
  long long max_waypoints_ = 0;
};

}  // namespace pliant::planners
