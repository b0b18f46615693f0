// direct.cpp — DirectPlanner: sample the straight SE(3) segment and check every sample.
#include "pliant/planners/direct.h"

#include <chrono>
#include <cmath>

namespace pliant::planners {

using namespace pliant::core;

DirectPlanner::DirectPlanner() : Planner("direct") {
  params_.declare_double("step", &step_, 0.0, 0.0, 1e3,
                         "largest motion of any robot point between samples [m]; 0 = grid resolution");
  params_.declare_int("max_waypoints", &max_waypoints_, 1000000, 2, 100000000,
                      "refuse segments that would need more samples than this");
}

PlanResult DirectPlanner::solve(const PlanRequest& req) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult res;
  const auto finish = [&](PlanStatus s, std::string msg) {
    res.status = s;
    res.message = std::move(msg);
    res.plan_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  };
  const World& w = *req.world;
  const double step = step_ > 0.0 ? step_ : w.grid->spec().resolution;
  const double c0 = w.cost.evaluate(req.start.isometry());
  const double c1 = w.cost.evaluate(req.goal.isometry());
  res.stats["states_evaluated"] = 2;
  if (!cost_feasible(c0)) return finish(PlanStatus::InvalidStart, "start state is infeasible");
  if (!cost_feasible(c1)) return finish(PlanStatus::InvalidGoal, "goal state is infeasible");
  const double dist = (req.goal.position - req.start.position).norm();
  const double ang = req.start.orientation.angularDistance(req.goal.orientation);
  const double sweep = dist + w.robot.radius() * ang;
  const double samples = std::ceil(sweep / step);
  if (samples + 1 > double(max_waypoints_))
    return finish(PlanStatus::IterationLimit,
                  "segment needs " + std::to_string((long long)samples + 1) + " samples, more than max_waypoints");
  const long long n = std::max<long long>(1, (long long)samples);
  for (long long i = 0; i <= n; ++i) {
    const double t = double(i) / double(n);
    Waypoint wp;
    wp.pose.position = (1.0 - t) * req.start.position + t * req.goal.position;
    wp.pose.orientation = req.start.orientation.slerp(t, req.goal.orientation).normalized();
    wp.cost = i == 0 ? c0 : (i == n ? c1 : w.cost.evaluate(wp.pose.isometry()));
    if (i != 0 && i != n) res.stats["states_evaluated"] += 1;
    if (!cost_feasible(wp.cost)) {
      res.waypoints.clear();
      return finish(PlanStatus::NoPath,
                    "straight segment is blocked at sample " + std::to_string(i) + " of " + std::to_string(n));
    }
    res.waypoints.push_back(wp);
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > req.time_limit) {
      res.waypoints.clear();
      return finish(PlanStatus::Timeout, "time limit reached");
    }
  }
  return finish(PlanStatus::Solved, "");
}

}  // namespace pliant::planners
