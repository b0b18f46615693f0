// schedule.cpp — the tow schedule (schedule.h).
#include "schedule.h"

#include <algorithm>
#include <cmath>

#include "pliant/core/error.h"
#include "settings_table.h"

namespace pliant::sim_validator::detail {

Eigen::Isometry3d Schedule::at(std::size_t step) const {
  if (poses.size() == 1 || step >= total) return poses.back().isometry();
  // segment containing step: first with end_step > step
  const std::size_t seg = std::size_t(std::upper_bound(end_step.begin(), end_step.end(), step) - end_step.begin());
  const std::size_t begin = seg == 0 ? 0 : end_step[seg - 1];
  const std::size_t n = end_step[seg] - begin;
  const double u = n == 0 ? 1.0 : double(step - begin) / double(n);
  const core::Pose& a = poses[seg];
  const core::Pose& b = poses[seg + 1];
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = a.orientation.normalized().slerp(u, b.orientation.normalized()).toRotationMatrix();
  iso.translation() = a.position + u * (b.position - a.position);
  return iso;
}

Schedule make_schedule(const std::vector<core::Waypoint>& wps, const ReplayConfig& c, double radius) {
  using core::Error;
  using core::format_error;
  Schedule s;
  for (const auto& w : wps) s.poses.push_back(w.pose);
  const double frame = c.time_step * c.substeps;
  const double omega = c.angular_speed > 0.0 ? c.angular_speed : c.speed / radius;
  std::size_t step = 0;
  for (std::size_t i = 0; i + 1 < wps.size(); ++i) {
    const double len = (wps[i + 1].pose.position - wps[i].pose.position).norm();
    const double ang = wps[i].pose.orientation.normalized().angularDistance(wps[i + 1].pose.orientation.normalized());
    const double duration = std::max(len / c.speed, ang / omega);
    const double frames = std::ceil(duration / frame - 1e-9);
    if (frames * frame > c.max_sim_time)
      throw Error(format_error("trajectory", "waypoints",
                               "towing takes longer than max_sim_time = " + shortest(c.max_sim_time) + " s"));
    step += std::size_t(frames) * std::size_t(c.substeps);
    s.end_step.push_back(step);
    s.ds.push_back(len + radius * ang);
  }
  s.total = step;
  if (double(s.total) * c.time_step > c.max_sim_time)
    throw Error(format_error("trajectory", "waypoints",
                             "towing takes " + shortest(double(s.total) * c.time_step) +
                                 " s, more than max_sim_time = " + shortest(c.max_sim_time) + " s"));
  return s;
}

}  // namespace pliant::sim_validator::detail
