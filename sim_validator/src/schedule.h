// schedule.h — the tow schedule of a replay: each segment between waypoints takes a whole number of
// frames at no more than the towing speed (and angular speed); poses in between are interpolated
// (linear position, slerp orientation). Internal to the library.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "pliant/core/planner.h"
#include "pliant/sim_validator/replay.h"

namespace pliant::sim_validator::detail {

struct Schedule {
  std::vector<std::size_t> end_step;  ///< step index at which waypoint i+1 is reached
  std::size_t total = 0;              ///< tow steps
  std::vector<core::Pose> poses;      ///< the waypoints
  std::vector<double> ds;             ///< |Δp| + r·Δθ per segment (for the integrals)

  /// Robot pose at the end of `step` (the last pose from `total` on).
  Eigen::Isometry3d at(std::size_t step) const;
};

/// @throws core::Error when the tow would take longer than max_sim_time.
Schedule make_schedule(const std::vector<core::Waypoint>& waypoints, const ReplayConfig& config, double radius);

}  // namespace pliant::sim_validator::detail
