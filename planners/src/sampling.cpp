// sampling.cpp — adapter from pliant's Planner interface to the OMPL-based 6-DOF planners:
// builds the cost space for the request's world, runs the planner under a time/iteration limit,
// densifies the path at voxel resolution, smooths it (optionally) and reports statistics.
#include "pliant/planners/sampling.h"

#include "ompl_space.h"
#include "pliant/core/error.h"
#include "pliant/core/trajectory.h"
#include "trrt.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <random>

namespace pliant::planners {

using namespace pliant::core;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

/// OMPL's TRRT with its sampler and transition-test RNG seeded (OMPL seeds them globally otherwise).
class SeededOmplTRRT : public og::TRRT {
public:
  using og::TRRT::TRRT;
  void seed(unsigned long long s) { rng_.setLocalSeed(std::uint_fast32_t(s * 2654435761ULL + 99)); }
};

class SamplingPlanner : public Planner {
public:
  explicit SamplingPlanner(const std::string& name) : Planner(name), kind_(name) {
    params_.declare_double("range", &range_, 0.0, 0.0, 10.0, "max extension, metres of robot-point motion; 0 = 10 voxels");
    params_.declare_double("goal_bias", &goal_bias_, 0.05, 0.0, 1.0, "probability of sampling the goal");
    params_.declare_double("init_temperature", &init_temperature_, 1e-6, 1e-12, 1e12, "initial temperature T");
    params_.declare_double("temp_change_factor", &temp_change_factor_, 2.0, 1.0, 100.0,
                           "temperature factor alpha (T-RRT)");
    params_.declare_double("frontier_threshold", &frontier_threshold_, 0.0, 0.0, 10.0,
                           "extensions shorter than this are refinements; 0 = range/2");
    params_.declare_double("frontier_node_ratio", &frontier_node_ratio_, 0.1, 0.0, 1.0,
                           "max share of refinement extensions");
    params_.declare_double("cost_threshold", &cost_threshold_, 1e30, 0.0, 1e30, "states costlier than this are rejected");
    params_.declare_int("max_iterations", &max_iterations_, 0, 0, 1LL << 40, "iteration limit; 0 = none");
    params_.declare_int("smooth", &smooth_, 0, 0, 100000, "cost-aware shortcut attempts after solving (never raise the cost integral)");
    params_.declare_double("motion_step", &motion_step_, 0.0, 0.0, 1.0,
                           "max robot-point motion between checked states on an edge; 0 = half a voxel");
    if (kind_ != "ompl_trrt") {
      params_.declare_int("max_states_failed", &n_fail_max_, 10, 1, 100000,
                          "nFailMax: consecutive failed transition tests before T rises");
      params_.declare_double("k_constant", &k_constant_, 0.0, 0.0, 1e12,
                             "K in exp(-(dc/d)/(K T)); 0 = mean start/goal cost, 1 if that is 0");
    }
    if (kind_ == "gradient_trrt") {
      params_.declare_double("gradient_step", &gradient_step_, 0.0, 0.0, 1.0, "descent step, metres; 0 = one voxel");
      params_.declare_int("gradient_max_steps", &gradient_max_steps_, 20, 1, 10000, "descent steps per rejected extension");
    }
  }

  PlanResult solve(const PlanRequest& req) override {
    const auto t0 = std::chrono::steady_clock::now();
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    PlanResult res;
    const World& w = *req.world;
    auto cs = detail::make_cost_space(w, req.seed, motion_step_);
    const auto& si = cs->si;
    ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
    detail::from_pose(start.get(), req.start);
    detail::from_pose(goal.get(), req.goal);
    auto finish = [&](PlanStatus s, std::string msg) {
      res.status = s;
      res.message = std::move(msg);
      res.plan_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return res;
    };
    if (!si->isValid(start.get())) return finish(PlanStatus::InvalidStart, "start state is infeasible");
    if (!si->isValid(goal.get())) return finish(PlanStatus::InvalidGoal, "goal state is infeasible");
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->addStartState(start);
    auto gs = std::make_shared<ob::GoalState>(si);
    gs->setState(goal);
    gs->setThreshold(1e-9);
    pdef->setGoal(gs);

    ob::PlannerPtr planner;
    std::shared_ptr<detail::TRRT> ours;
    if (kind_ == "ompl_trrt") {
      auto p = std::make_shared<SeededOmplTRRT>(si);
      p->seed(req.seed);
      *cs->sampler_seed = req.seed * 0x9E3779B97F4A7C15ULL + 7;
      if (range_ > 0) p->setRange(range_);
      p->setGoalBias(goal_bias_);
      p->setInitTemperature(init_temperature_);
      p->setTempChangeFactor(temp_change_factor_);
      if (frontier_threshold_ > 0) p->setFrontierThreshold(frontier_threshold_);
      p->setFrontierNodeRatio(frontier_node_ratio_);
      p->setCostThreshold(cost_threshold_);
      pdef->setOptimizationObjective(std::make_shared<detail::CostObjective>(si, cs, 0.0));
      planner = p;
    } else {
      ours = std::make_shared<detail::TRRT>(cs, kind_ == "gradient_trrt");
      ours->setSeed(req.seed);
      ours->setMaxIterations(max_iterations_);
      ours->range = range_;
      ours->goal_bias = goal_bias_;
      ours->init_temperature = init_temperature_;
      ours->temp_change_factor = temp_change_factor_;
      ours->frontier_threshold = frontier_threshold_;
      ours->frontier_node_ratio = frontier_node_ratio_;
      ours->cost_threshold = cost_threshold_;
      ours->max_states_failed = double(n_fail_max_);
      ours->k_constant = k_constant_;
      ours->gradient_step = gradient_step_;
      ours->gradient_max_steps = double(gradient_max_steps_);
      planner = ours;
    }
    planner->setProblemDefinition(pdef);
    planner->setup();
    long long iterations = 0;
    ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(req.time_limit);
    if (kind_ == "ompl_trrt" && max_iterations_ > 0) {
      ptc = ob::plannerOrTerminationCondition(
          ptc, ob::PlannerTerminationCondition([&] { return ++iterations > max_iterations_; }));
    }
    const ob::PlannerStatus st = planner->solve(ptc);
    if (ours)
      for (const auto& [k, v] : ours->stats()) res.stats[k] = v;
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    res.stats["nodes"] = double(data.numVertices());
    if (st != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
      const bool iter_limit = ours ? (max_iterations_ > 0 && res.stats["iterations"] >= double(max_iterations_))
                                   : (max_iterations_ > 0 && iterations > max_iterations_);
      return finish(iter_limit ? PlanStatus::IterationLimit : PlanStatus::Timeout,
                    iter_limit ? "iteration limit reached" : "time limit reached");
    }
    auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
    std::vector<ob::State*> states(path->getStates().begin(), path->getStates().end());
    res.stats["tree_path_states"] = double(states.size());
    std::vector<Waypoint> wps = densify(*cs, states);
    if (smooth_ > 0) wps = shortcut(*cs, wps, req.seed);
    res.waypoints = std::move(wps);
    const PathTotals t = compute_totals(res.waypoints, cs->robot_radius);
    res.stats["cost_integral"] = t.cost_integral;
    return finish(PlanStatus::Solved, "");
  }

private:
  /// Waypoints at motion_step resolution along the tree path, each with its Eq. 1 cost.
  static std::vector<Waypoint> densify(const detail::CostSpace& cs, const std::vector<ob::State*>& states) {
    std::vector<Waypoint> out;
    ob::State* tmp = cs.si->allocState();
    for (std::size_t i = 0; i + 1 < states.size(); ++i) {
      const int n = std::max(1, int(std::ceil(detail::sweep_distance(cs, states[i], states[i + 1]) / cs.motion_step)));
      for (int k = (i == 0 ? 0 : 1); k <= n; ++k) {
        cs.si->getStateSpace()->interpolate(states[i], states[i + 1], double(k) / n, tmp);
        out.push_back({detail::to_pose(tmp), detail::state_cost(cs, tmp)});
      }
    }
    if (states.size() == 1) out.push_back({detail::to_pose(states[0]), detail::state_cost(cs, states[0])});
    cs.si->freeState(tmp);
    return out;
  }

  static double integral(const std::vector<Waypoint>& w, std::size_t a, std::size_t b, double r) {
    double s = 0;
    for (std::size_t i = a + 1; i <= b; ++i) {
      const double ds = (w[i].pose.position - w[i - 1].pose.position).norm() +
                        r * w[i].pose.orientation.angularDistance(w[i - 1].pose.orientation);
      s += 0.5 * (w[i].cost + w[i - 1].cost) * ds;
    }
    return s;
  }

  /// Random shortcuts: replace waypoints a..b by the straight SE(3) segment when it is feasible and
  /// its cost integral is not larger and it is shorter.
  std::vector<Waypoint> shortcut(const detail::CostSpace& cs, std::vector<Waypoint> w, unsigned long long seed) const {
    std::mt19937_64 rng(seed ^ 0x5bd1e995ULL);
    ob::State* sa = cs.si->allocState();
    ob::State* sb = cs.si->allocState();
    for (long long attempt = 0; attempt < smooth_ && w.size() > 2; ++attempt) {
      std::uniform_int_distribution<std::size_t> u(0, w.size() - 1);
      std::size_t a = u(rng), b = u(rng);
      if (a > b) std::swap(a, b);
      if (b - a < 2) continue;
      detail::from_pose(sa, w[a].pose);
      detail::from_pose(sb, w[b].pose);
      if (!cs.si->checkMotion(sa, sb)) continue;
      std::vector<ob::State*> seg = {sa, sb};
      std::vector<Waypoint> repl = densify(cs, seg);
      const double old_len = compute_totals(std::vector<Waypoint>(w.begin() + long(a), w.begin() + long(b) + 1), cs.robot_radius).length_m;
      const double new_len = compute_totals(repl, cs.robot_radius).length_m;
      if (integral(repl, 0, repl.size() - 1, cs.robot_radius) > integral(w, a, b, cs.robot_radius) + 1e-12) continue;
      if (new_len >= old_len) continue;
      std::vector<Waypoint> next(w.begin(), w.begin() + long(a));
      next.insert(next.end(), repl.begin(), repl.end());
      next.insert(next.end(), w.begin() + long(b) + 1, w.end());
      w = std::move(next);
    }
    cs.si->freeState(sa);
    cs.si->freeState(sb);
    return w;
  }

  std::string kind_;
  double range_ = 0, goal_bias_ = 0.05, init_temperature_ = 1e-6, temp_change_factor_ = 2.0;
  double frontier_threshold_ = 0, frontier_node_ratio_ = 0.1, cost_threshold_ = 1e30, k_constant_ = 0;
  double motion_step_ = 0, gradient_step_ = 0;
  long long max_iterations_ = 0, smooth_ = 0, n_fail_max_ = 10, gradient_max_steps_ = 20;
};

}  // namespace

std::unique_ptr<Planner> make_sampling_planner(const std::string& name) {
  if (name != "trrt" && name != "gradient_trrt" && name != "ompl_trrt")
    throw Error(format_error("planner", name, "not a sampling planner (trrt, gradient_trrt, ompl_trrt)"));
  return std::make_unique<SamplingPlanner>(name);
}

}  // namespace pliant::planners
