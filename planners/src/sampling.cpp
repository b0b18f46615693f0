// sampling.cpp — adapter from pliant's Planner interface to the OMPL-based 6-DOF planners:
// builds the cost space for the request's world, runs the planner under a time/iteration limit,
// densifies the path at voxel resolution, smooths it (optionally) and reports statistics.
#include "pliant/planners/sampling.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/TRRT.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <random>

#include "ompl_space.h"
#include "pliant/core/error.h"
#include "pliant/core/trajectory.h"
#include "sampling_internal.h"
#include "trrt.h"

namespace pliant::planners {

using namespace pliant::core;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace detail {

namespace {
/// OMPL's TRRT with its transition-test RNG seeded (OMPL seeds it from a global seed otherwise).
class SeededOmplTRRT : public og::TRRT {
 public:
  using og::TRRT::TRRT;
  void seed(unsigned long long s) { rng_.setLocalSeed(std::uint_fast32_t(s * 2654435761ULL + 99)); }
};
}  // namespace

ob::PlannerPtr build_planner(const std::string& kind, const std::shared_ptr<CostSpace>& cs, const SamplingParams& p) {
  if (kind == "ompl_trrt") {
    auto t = std::make_shared<SeededOmplTRRT>(cs->si);
    if (p.range > 0)
      t->setRange(p.range);
    else
      t->setRange(10.0 * cs->world->grid->spec().resolution);  // same default extension as ours
    t->setGoalBias(p.goal_bias);
    t->setInitTemperature(p.init_temperature);
    t->setTempChangeFactor(p.temp_change_factor);
    if (p.frontier_threshold > 0) t->setFrontierThreshold(p.frontier_threshold);
    t->setFrontierNodeRatio(p.frontier_node_ratio);
    t->setCostThreshold(p.cost_threshold);
    return t;
  }
  auto t = std::make_shared<TRRT>(cs, kind == "gradient_trrt");
  t->setMaxIterations(p.max_iterations);
  t->range = p.range;
  t->goal_bias = p.goal_bias;
  t->init_temperature = p.init_temperature;
  t->temp_change_factor = p.temp_change_factor;
  t->frontier_threshold = p.frontier_threshold;
  t->frontier_node_ratio = p.frontier_node_ratio;
  t->cost_threshold = p.cost_threshold;
  t->max_states_failed = double(p.max_states_failed);
  t->k_constant = p.k_constant;
  t->gradient_step = p.gradient_step;
  t->gradient_max_steps = double(p.gradient_max_steps);
  t->peak_edge_test = p.peak_edge_test ? 1.0 : 0.0;
  return t;
}

void seed_planner(const ob::PlannerPtr& planner, const CostSpace& cs, unsigned long long seed) {
  *cs.sampler_seed = seed * 0x9E3779B97F4A7C15ULL + 7;
  if (auto* t = dynamic_cast<TRRT*>(planner.get())) t->setSeed(seed);
  if (auto* o = dynamic_cast<SeededOmplTRRT*>(planner.get())) o->seed(seed);
}

std::map<std::string, double> planner_stats(const ob::PlannerPtr& planner) {
  std::map<std::string, double> s;
  if (auto* t = dynamic_cast<TRRT*>(planner.get())) s = t->stats();
  ob::PlannerData data(planner->getSpaceInformation());
  planner->getPlannerData(data);
  s["nodes"] = double(data.numVertices());
  return s;
}

std::vector<Waypoint> densify(const CostSpace& cs, const std::vector<const ob::State*>& states) {
  std::vector<Waypoint> out;
  ob::State* tmp = cs.si->allocState();
  for (std::size_t i = 0; i + 1 < states.size(); ++i) {
    const int n = motion_steps(cs, states[i], states[i + 1]);
    for (int k = (i == 0 ? 0 : 1); k <= n; ++k) {
      cs.si->getStateSpace()->interpolate(states[i], states[i + 1], double(k) / n, tmp);
      out.push_back({to_pose(tmp), state_cost(cs, tmp)});
    }
  }
  if (states.size() == 1) out.push_back({to_pose(states[0]), state_cost(cs, states[0])});
  cs.si->freeState(tmp);
  return out;
}

std::vector<Waypoint> shortcut(const CostSpace& cs, std::vector<Waypoint> w, long long attempts,
                               unsigned long long seed) {
  std::mt19937_64 rng(seed ^ 0x5bd1e995ULL);
  ob::State* sa = cs.si->allocState();
  ob::State* sb = cs.si->allocState();
  for (long long attempt = 0; attempt < attempts && w.size() > 2; ++attempt) {
    std::uniform_int_distribution<std::size_t> u(0, w.size() - 1);
    std::size_t a = u(rng), b = u(rng);
    if (a > b) std::swap(a, b);
    if (b - a < 2) continue;
    from_pose(sa, w[a].pose);
    from_pose(sb, w[b].pose);
    if (!cs.si->checkMotion(sa, sb)) continue;
    const std::vector<Waypoint> repl = densify(cs, {sa, sb});
    const std::vector<Waypoint> old(w.begin() + long(a), w.begin() + long(b) + 1);
    const PathTotals shorter = compute_totals(repl, cs.robot_radius), before = compute_totals(old, cs.robot_radius);
    if (shorter.cost_integral > before.cost_integral || shorter.length_m >= before.length_m) continue;
    std::vector<Waypoint> next(w.begin(), w.begin() + long(a));
    next.insert(next.end(), repl.begin(), repl.end());
    next.insert(next.end(), w.begin() + long(b) + 1, w.end());
    w = std::move(next);
  }
  cs.si->freeState(sa);
  cs.si->freeState(sb);
  return w;
}

}  // namespace detail

namespace {

class SamplingPlanner : public Planner {
 public:
  explicit SamplingPlanner(const std::string& name) : Planner(name), kind_(name) {
    auto& p = p_;
    // trrt / gradient_trrt defaults were tuned on configs/wall_6dof.yaml (docs/benchmarks.md): a slow
    // temperature rise (alpha = 1.1) and no goal bias let the tree explore at low temperature and take
    // the cheaper passage. ompl_trrt keeps OMPL's own defaults, read from an OMPL TRRT instance.
    double d_range = 0, d_goal_bias = 0.0, d_init_t = 1e-6, d_alpha = 1.1, d_frontier = 0, d_ratio = 0.1,
           d_cost_threshold = 1e30;
    if (kind_ == "ompl_trrt") {
      auto space = std::make_shared<ob::SE3StateSpace>();
      ob::RealVectorBounds b(3);
      b.setLow(0.0);
      b.setHigh(1.0);
      space->setBounds(b);
      og::TRRT defaults(std::make_shared<ob::SpaceInformation>(space));
      d_goal_bias = defaults.getGoalBias();
      d_init_t = defaults.getInitTemperature();
      d_alpha = defaults.getTempChangeFactor();
      d_ratio = defaults.getFrontierNodeRatio();
      d_cost_threshold = std::min(1e30, defaults.getCostThreshold());
    }
    params_.declare_double("range", &p.range, d_range, 0.0, 10.0,
                           "max extension, metres of robot-point motion; 0 = 10 voxels");
    params_.declare_double("goal_bias", &p.goal_bias, d_goal_bias, 0.0, 1.0, "probability of sampling the goal");
    params_.declare_double("init_temperature", &p.init_temperature, d_init_t, 1e-12, 1e12, "initial temperature T");
    params_.declare_double("temp_change_factor", &p.temp_change_factor, d_alpha, kind_ == "ompl_trrt" ? 0.0 : 1.0,
                           100.0,
                           kind_ == "ompl_trrt" ? "OMPL's temperature change factor" : "temperature factor alpha");
    params_.declare_double("frontier_threshold", &p.frontier_threshold, d_frontier, 0.0, 10.0,
                           "extensions shorter than this are refinements; 0 = range/2 (OMPL: its own default)");
    params_.declare_double("frontier_node_ratio", &p.frontier_node_ratio, d_ratio, 0.0, 1.0,
                           "max share of refinement extensions");
    params_.declare_double("cost_threshold", &p.cost_threshold, d_cost_threshold, 0.0, 1e30,
                           "states costlier than this are rejected");
    params_.declare_int("max_iterations", &p.max_iterations, 0, 0, 1LL << 40, "iteration limit; 0 = none");
    params_.declare_int("smooth", &p.smooth, 0, 0, 100000,
                        "cost-aware shortcut attempts after solving (never raise the cost integral)");
    params_.declare_double("motion_step", &p.motion_step, 0.0, 0.0, 1.0,
                           "max robot-point motion between checked states on an edge; 0 = half a voxel");
    if (kind_ != "ompl_trrt") {
      params_.declare_int("max_states_failed", &p.max_states_failed, 10, 1, 100000,
                          "nFailMax: consecutive failed transition tests before T rises");
      params_.declare_double("k_constant", &p.k_constant, 0.0, 0.0, 1e12,
                             "K in exp(-(dc/d)/(K T)); 0 = mean start/goal cost, 1 if that is 0");
      params_.declare_bool("peak_edge_test", &p.peak_edge_test, false,
                           "transition test on the highest cost along the edge instead of the end state");
    }
    if (kind_ == "gradient_trrt") {
      params_.declare_double("gradient_step", &p.gradient_step, 0.0, 0.0, 1.0, "descent step, metres; 0 = one voxel");
      params_.declare_int("gradient_max_steps", &p.gradient_max_steps, 20, 1, 10000,
                          "descent steps per rejected extension");
    }
  }

  const detail::SamplingParams& params_struct() const { return p_; }

  PlanResult solve(const PlanRequest& req) override {
    const auto t0 = std::chrono::steady_clock::now();
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    PlanResult res;
    auto finish = [&](PlanStatus s, std::string msg) {
      res.status = s;
      res.message = std::move(msg);
      res.plan_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return res;
    };
    auto cs = detail::make_cost_space(*req.world, req.seed, p_.motion_step);
    const auto& si = cs->si;
    ob::ScopedState<> start(si->getStateSpace()), goal(si->getStateSpace());
    detail::from_pose(start.get(), req.start);
    detail::from_pose(goal.get(), req.goal);
    if (!si->isValid(start.get())) return finish(PlanStatus::InvalidStart, "start state is infeasible");
    if (!si->isValid(goal.get())) return finish(PlanStatus::InvalidGoal, "goal state is infeasible");
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->addStartState(start);
    auto gs = std::make_shared<ob::GoalState>(si);
    gs->setState(goal);
    gs->setThreshold(1e-9);
    pdef->setGoal(gs);
    pdef->setOptimizationObjective(std::make_shared<detail::CostObjective>(si, cs, 0.0));

    ob::PlannerPtr planner = detail::build_planner(kind_, cs, p_);
    detail::seed_planner(planner, *cs, req.seed);
    planner->setProblemDefinition(pdef);
    planner->setup();
    long long iterations = 0;
    ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(req.time_limit);
    if (kind_ == "ompl_trrt" && p_.max_iterations > 0)
      ptc = ob::plannerOrTerminationCondition(
          ptc, ob::PlannerTerminationCondition([&] { return ++iterations > p_.max_iterations; }));
    const ob::PlannerStatus st = planner->solve(ptc);
    res.stats = detail::planner_stats(planner);
    if (st != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
      const bool iter_limit =
          p_.max_iterations > 0 && (kind_ == "ompl_trrt" ? iterations > p_.max_iterations
                                                         : res.stats["iterations"] >= double(p_.max_iterations));
      return finish(iter_limit ? PlanStatus::IterationLimit : PlanStatus::Timeout,
                    iter_limit ? "iteration limit reached" : "time limit reached");
    }
    auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
    const std::vector<const ob::State*> states(path->getStates().begin(), path->getStates().end());
    res.stats["tree_path_states"] = double(states.size());
    std::vector<Waypoint> wps = detail::densify(*cs, states);
    if (p_.smooth > 0) wps = detail::shortcut(*cs, std::move(wps), p_.smooth, req.seed);
    res.waypoints = std::move(wps);
    res.stats["cost_integral"] = compute_totals(res.waypoints, cs->robot_radius).cost_integral;
    return finish(PlanStatus::Solved, "");
  }

 private:
  std::string kind_;
  detail::SamplingParams p_;
};

}  // namespace

const detail::SamplingParams& detail::sampling_params(const Planner& planner) {
  const auto* p = dynamic_cast<const SamplingPlanner*>(&planner);
  if (!p) throw Error(format_error("planner", planner.name(), "not a sampling planner"));
  return p->params_struct();
}

std::unique_ptr<Planner> make_sampling_planner(const std::string& name) {
  if (name != "trrt" && name != "gradient_trrt" && name != "ompl_trrt")
    throw Error(format_error("planner", name, "not a sampling planner (trrt, gradient_trrt, ompl_trrt)"));
  return std::make_unique<SamplingPlanner>(name);
}

}  // namespace pliant::planners
