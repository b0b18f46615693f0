// replay.cpp — the replay loop: checks the inputs, builds the scene (scene.h), tows the robot along
// the schedule step by step, records the measures at every waypoint, settles, and sums the totals.
// Bullet is compiled in double precision here (bullet-float64); no Bullet type leaves the library.
#include "pliant/sim_validator/replay.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "pliant/core/error.h"
#include "scene.h"

namespace pliant::sim_validator {

using core::Error;
using core::format_error;
using detail::Scene;

const char* to_string(ReplayStatus s) {
  switch (s) {
    case ReplayStatus::Ok:
      return "ok";
    case ReplayStatus::Diverged:
      return "diverged";
    case ReplayStatus::Cancelled:
      return "cancelled";
  }
  return "?";
}

int bullet_version() { return btGetVersion(); }
bool bullet_double_precision() {
#ifdef BT_USE_DOUBLE_PRECISION
  return true;
#else
  return false;
#endif
}

ReplayResult replay(const core::World& world, const core::TrajectoryFile& traj, const ReplayConfig& cfg,
                    const ProgressCallback& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  validate_config(cfg);
  if (traj.scenario_sha256 != world.scenario_sha256)
    throw Error(format_error("trajectory", "scenario.sha256",
                             "trajectory was planned for another scenario ('" + traj.scenario_name + "', sha256 " +
                                 traj.scenario_sha256.substr(0, 12) + "…) than '" + world.config.name + "' (sha256 " +
                                 world.scenario_sha256.substr(0, 12) + "…); refusing to replay"));
  if (traj.waypoints.empty()) throw Error(format_error("trajectory", "waypoints", "no waypoints to replay"));
  for (std::size_t i = 0; i < traj.waypoints.size(); ++i) {
    const core::Pose& p = traj.waypoints[i].pose;
    if (!p.position.allFinite() || !p.orientation.coeffs().allFinite() || std::abs(p.orientation.norm() - 1.0) > 1e-3)
      throw Error(format_error("trajectory", "waypoints[" + std::to_string(i) + "]",
                               "position must be finite and orientation a unit quaternion"));
  }

  ReplayResult out;
  out.config = cfg;
  out.scenario_name = world.config.name;
  out.scenario_sha256 = world.scenario_sha256;
  out.variant = world.config.variant;
  out.planner = traj.planner;
  out.bullet_version = bullet_version();

  const double radius = std::max(world.robot.radius(), world.grid->spec().resolution);
  const detail::Schedule sched = detail::make_schedule(traj.waypoints, cfg, radius);
  const std::size_t settle_steps = std::size_t(std::ceil(cfg.settle_time / cfg.time_step - 1e-9));

  detail::reset_bullet_seed();
  Scene scene(world, cfg, sched, out);
  scene.place_robot(sched.at(0));

  const auto record = [&](std::size_t wp, std::size_t step) {
    WaypointMeasure m;
    m.index = wp;
    m.step = step;
    m.sim_time = double(step) * cfg.time_step;
    m.planned_cost = traj.waypoints[wp].cost;
    scene.measure(m);
    out.waypoints.push_back(m);
  };
  record(0, 0);

  // Measures are taken at rest: at each waypoint the robot is held until every node is slower than
  // settle_speed, or the volume lost changes by less than hold_tolerance from one frame to the next
  // (contacts keep nodes jittering above settle_speed), at most hold_time; so the measures do not
  // depend on the towing speed.
  const std::size_t hold_steps = std::size_t(std::ceil(cfg.hold_time / cfg.time_step - 1e-9));
  const double volume_floor = 1e-6 * scene.rest_volume();  // changes below a millionth count as none
  ReplayProgress pr;
  pr.total_steps = sched.total + settle_steps + hold_steps * (traj.waypoints.size() - 1);
  pr.waypoints = traj.waypoints.size();
  std::size_t step = 0, tow = 0, next_wp = 1;
  std::string why;
  const auto finish = [&](ReplayStatus st, const std::string& msg) {
    out.status = st;
    out.message = msg;
  };
  bool stopped = false;
  // One Bullet step with the robot at `pose`; at the end of a frame, garbage collection and progress
  // (which may cancel). False when the replay stopped (diverged or cancelled).
  const auto advance = [&](const Eigen::Isometry3d& pose, const char* phase, bool frame_end) {
    if (!scene.step(pose, why)) {
      out.diverged_step = (long long)step;
      finish(ReplayStatus::Diverged, "diverged at step " + std::to_string(step) + phase + ": " + why);
      stopped = true;
      return false;
    }
    ++step;
    if (frame_end) {
      scene.collect_garbage();
      pr.step = step;
      pr.sim_time = double(step) * cfg.time_step;
      pr.waypoint = next_wp;
      if (progress && !progress(pr)) {
        finish(ReplayStatus::Cancelled, "cancelled at step " + std::to_string(step) + phase);
        stopped = true;
        return false;
      }
    }
    return true;
  };
  while (tow < sched.total && !stopped) {
    if (!advance(sched.at(tow + 1), "", (step + 1) % std::size_t(cfg.substeps) == 0)) break;
    ++tow;
    while (!stopped && next_wp < traj.waypoints.size() && sched.end_step[next_wp - 1] == tow) {
      double last = scene.volume_lost();
      for (std::size_t h = 0; h < hold_steps && scene.max_node_speed() >= cfg.settle_speed; ++h) {
        if (!advance(sched.at(tow), " while holding at a waypoint", (step + 1) % std::size_t(cfg.substeps) == 0)) break;
        if ((h + 1) % std::size_t(cfg.substeps) != 0 || cfg.hold_tolerance <= 0.0) continue;
        const double now = scene.volume_lost();  // at rest enough: the measure stopped changing
        if (std::abs(now - last) <= cfg.hold_tolerance * std::max(now, last) + volume_floor) break;
        last = now;
      }
      if (!stopped) record(next_wp++, step);
    }
  }
  while (!stopped && next_wp < traj.waypoints.size()) record(next_wp++, step);  // zero-length tail segments

  if (!stopped) {
    // settle with the robot held at the goal
    const Eigen::Isometry3d goal = sched.at(sched.total);
    std::size_t s = 0;
    pr.phase = "settle";
    for (; s < settle_steps; ++s) {
      const bool frame_end = (s + 1) % std::size_t(cfg.substeps) == 0;
      if (!advance(goal, " while settling", frame_end)) break;
      if (frame_end && scene.max_node_speed() < cfg.settle_speed) {
        ++s;
        out.residual.settled = true;
        break;
      }
    }
    if (!stopped) {
      out.residual.settle_time = double(s) * cfg.time_step;
      scene.residual(out.residual);
    }
  }

  // totals over the waypoints reached
  ReplayTotals& T = out.totals;
  for (std::size_t i = 0; i < out.waypoints.size(); ++i) {
    const WaypointMeasure& m = out.waypoints[i];
    const double total = m.robot_volume_lost_m3 + m.env_volume_lost_m3;
    T.volume_lost_sum_m3 += total;
    T.robot_volume_lost_sum_m3 += m.robot_volume_lost_m3;
    T.env_volume_lost_sum_m3 += m.env_volume_lost_m3;
    T.max_robot_volume_lost_m3 = std::max(T.max_robot_volume_lost_m3, m.robot_volume_lost_m3);
    T.max_env_volume_lost_m3 = std::max(T.max_env_volume_lost_m3, m.env_volume_lost_m3);
    T.max_penetration_m = std::max(T.max_penetration_m, m.penetration_m);
    T.max_inverted_tets = std::max(T.max_inverted_tets, m.robot_inverted_tets + m.env_inverted_tets);
    if (i > 0) {
      const WaypointMeasure& a = out.waypoints[i - 1];
      const double ds = sched.ds[m.index - 1];
      T.robot_sim_cost += 0.5 * (a.robot_volume_lost_m3 + m.robot_volume_lost_m3) * ds;
      T.env_sim_cost += 0.5 * (a.env_volume_lost_m3 + m.env_volume_lost_m3) * ds;
    }
  }
  T.sim_cost = T.robot_sim_cost + T.env_sim_cost;
  T.torn_volume_m3 = scene.torn_volume();
  T.steps = step;
  T.sim_time = double(step) * cfg.time_step;
  T.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  T.real_time_factor = T.wall_time > 0.0 ? T.sim_time / T.wall_time : 0.0;
  return out;
}

}  // namespace pliant::sim_validator
