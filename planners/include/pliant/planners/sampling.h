// sampling.h — the 6-DOF sampling planners, registered by name:
//   trrt           T-RRT with nFailMax (Jaillet, Cortés, Siméon 2010) — pliant's implementation
//   gradient_trrt  GradienT-RRT (Berenson, Siméon, Srinivasa 2011) on the Eq. 2 cost gradient
//   ompl_trrt      OMPL 1.5's own geometric::TRRT, as a peer for benchmarks
// All plan in SE(3) through OMPL (ompl::base::SE3StateSpace bounded by the grid), treat NaN/∞
// Eq. 1 cost as invalid, check motions so that no robot point moves more than half a voxel between
// checked states, and are reproducible from the request seed. Results are densified to voxel
// resolution with the cost of every waypoint; optional cost-aware shortcut smoothing never raises
// the cost integral.
#pragma once

#include <memory>

#include "pliant/core/planner.h"

namespace pliant::planners {

/// @brief Create one of "trrt", "gradient_trrt", "ompl_trrt" (throws core::Error otherwise).
std::unique_ptr<core::Planner> make_sampling_planner(const std::string& name);

}  // namespace pliant::planners
