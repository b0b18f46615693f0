// trrt.cpp — T-RRT (Jaillet et al. 2010) with nFailMax, and GradienT-RRT (Berenson et al. 2011).
#include "trrt.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/geometric/PathGeometric.h>

#include <cmath>
#include <limits>

#include "pliant/core/gradient.h"

namespace pliant::planners::detail {

TRRT::TRRT(std::shared_ptr<const CostSpace> cs, bool gradient)
    : ob::Planner(cs->si, gradient ? "GradienT-RRT" : "T-RRT"), cs_(std::move(cs)), gradient_(gradient) {
  specs_.approximateSolutions = false;
  specs_.directed = true;
  // every parameter is an OMPL planner parameter (name, setter, getter, suggested range)
  const auto declare = [this](const std::string& name, double* value, const std::string& range) {
    params().declareParam<double>(
        name, [value](double v) { *value = v; }, [value] { return *value; });
    params()[name].setRangeSuggestion(range);
  };
  declare("range", &range, "0.:0.001:10.");
  declare("goal_bias", &goal_bias, "0.:.05:1.");
  declare("max_states_failed", &max_states_failed, "1:1:1000");
  declare("temp_change_factor", &temp_change_factor, "1.:.1:100.");
  declare("init_temperature", &init_temperature, "0.:1e-6:1e6");
  declare("frontier_threshold", &frontier_threshold, "0.:0.001:10.");
  declare("frontier_node_ratio", &frontier_node_ratio, "0.:.01:1.");
  declare("cost_threshold", &cost_threshold, "0.:1.:1e30");
  declare("k_constant", &k_constant, "0.:0.1:1e9");
  declare("peak_edge_test", &peak_edge_test, "0:1:1");
  if (gradient_) {
    declare("gradient_step", &gradient_step, "0.:0.001:1.");
    declare("gradient_max_steps", &gradient_max_steps, "1:1:1000");
  }
}

TRRT::~TRRT() { clear(); }

void TRRT::clear() {
  Planner::clear();
  for (Motion& m : motions_)
    if (m.state) si_->freeState(m.state);
  motions_.clear();
  if (nn_) nn_->clear();
  sampler_.reset();
}

void TRRT::setup() {
  Planner::setup();
  if (!nn_) nn_ = std::make_shared<ompl::NearestNeighborsGNATNoThreadSafety<Motion*>>();
  nn_->setDistanceFunction([this](const Motion* a, const Motion* b) { return si_->distance(a->state, b->state); });
}

void TRRT::getPlannerData(ob::PlannerData& data) const {
  Planner::getPlannerData(data);
  for (const Motion& m : motions_) {
    // edge cost = change in cost between a node and its parent (as in the paper)
    if (m.parent)
      data.addEdge(ob::PlannerDataVertex(m.parent->state), ob::PlannerDataVertex(m.state), ob::PlannerDataEdge(),
                   ob::Cost(m.cost - m.parent->cost));
    else
      data.addStartVertex(ob::PlannerDataVertex(m.state));
  }
}

TRRT::Motion* TRRT::add_motion(const ob::State* s, Motion* parent, double cost) {
  motions_.emplace_back();
  Motion* m = &motions_.back();
  m->state = si_->cloneState(s);
  m->parent = parent;
  m->cost = cost;
  nn_->add(m);
  return m;
}

bool TRRT::transition_test(double c_parent, double c_child, double distance) {
  stats_["transition_tests"] += 1;
  if (!(c_child <= cost_threshold)) return false;
  if (c_child <= c_parent) return true;  // downhill or flat: always accepted
  const double slope = (c_child - c_parent) / std::max(distance, 1e-12);
  const double p = std::exp(-slope / (k_ * temperature_));
  if (rng_.uniform01() < p) {
    temperature_ /= temp_change_factor;
    fails_ = 0;
    return true;
  }
  if (fails_ > max_states_failed) {
    temperature_ *= temp_change_factor;
    fails_ = 0;
  } else {
    fails_ += 1;
  }
  stats_["transition_rejections"] += 1;
  return false;
}

TRRT::EdgeProfile TRRT::profile(const ob::State* a, const ob::State* b) const {
  EdgeProfile e;
  e.end_cost = state_cost(*cs_, b);
  if (!core::cost_feasible(e.end_cost)) return e;
  e.peak = e.end_cost;
  e.t_peak = 1.0;
  const int n = motion_steps(*cs_, a, b);
  ob::State* tmp = si_->allocState();
  bool ok = true;
  for (int i = 1; i < n; ++i) {
    const double t = double(i) / n;
    si_->getStateSpace()->interpolate(a, b, t, tmp);
    const double c = state_cost(*cs_, tmp);
    if (!core::cost_feasible(c)) {
      ok = false;
      break;
    }
    if (c > e.peak) {
      e.peak = c;
      e.t_peak = t;
    }
  }
  si_->freeState(tmp);
  e.valid = ok;
  return e;
}

bool TRRT::edge_transition(double cost_a, const EdgeProfile& e, double distance) {
  if (peak_edge_test > 0) return transition_test(cost_a, e.peak, std::max(e.t_peak * distance, 1e-12));
  return transition_test(cost_a, e.end_cost, distance);
}

bool TRRT::min_expand_control(double rand_distance) {
  if (rand_distance > frontier_) {
    n_expand_ += 1;
    return true;
  }
  if (n_refine_ / std::max(1.0, n_expand_ + n_refine_) < frontier_node_ratio) {
    n_refine_ += 1;
    return true;
  }
  return false;
}

bool TRRT::descend(ob::State* s, double* c) {
  stats_["gradient_descents"] += 1;
  const core::World& w = *cs_->world;
  const double step = gradient_step > 0 ? gradient_step : w.grid->spec().resolution;
  const double r = cs_->robot_radius;
  double cur = *c;
  bool improved = false;
  ob::State* next = si_->allocState();
  for (int k = 0; k < int(gradient_max_steps); ++k) {
    const Eigen::Isometry3d pose = to_isometry(s);
    const core::Wrench g = core::eq2_gradient(w, pose);
    if (g.is_zero()) break;
    // metric: a torque τ acts like a force τ/r at the robot's radius
    const double norm = std::sqrt(g.force.squaredNorm() + (g.torque / r).squaredNorm());
    if (!(norm > 0) || !std::isfinite(norm)) break;
    const Eigen::Vector3d v = step * g.force / norm;
    const Eigen::Vector3d omega = step * (g.torque / (r * r)) / norm;
    from_pose(next, core::Pose::from_isometry(core::apply_twist(pose, v, omega)));
    const double cn = state_cost(*cs_, next);
    if (!core::cost_feasible(cn) || !(cn < cur) || !si_->checkMotion(s, next)) break;
    si_->copyState(s, next);
    cur = cn;
    improved = true;
    stats_["gradient_steps"] += 1;
  }
  si_->freeState(next);
  *c = cur;
  return improved;
}

ob::PlannerStatus TRRT::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  stats_.clear();
  auto* goal = dynamic_cast<ob::GoalState*>(pdef_->getGoal().get());
  if (!goal) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  const ob::State* start_state = pis_.nextStart();
  if (!start_state) return ob::PlannerStatus::INVALID_START;
  const double c_start = state_cost(*cs_, start_state);
  const double c_goal = state_cost(*cs_, goal->getState());
  if (!core::cost_feasible(c_start)) return ob::PlannerStatus::INVALID_START;
  if (!core::cost_feasible(c_goal)) return ob::PlannerStatus::INVALID_GOAL;

  rng_.setLocalSeed(std::uint_fast32_t(seed_ * 2654435761ULL + 12345));
  *cs_->sampler_seed = seed_ * 0x9E3779B97F4A7C15ULL + 7;
  sampler_ = si_->allocStateSampler();
  const double res = cs_->world->grid->spec().resolution;
  range_ = range > 0 ? range : 10.0 * res;
  frontier_ = frontier_threshold > 0 ? frontier_threshold : 0.5 * range_;
  const double goal_tol = goal_tolerance > 0 ? goal_tolerance : range_;
  k_ = k_constant > 0 ? k_constant : (c_start + c_goal > 0 ? 0.5 * (c_start + c_goal) : 1.0);
  temperature_ = init_temperature > 0 ? init_temperature : 1e-6;
  fails_ = n_expand_ = n_refine_ = 0;

  Motion* root = add_motion(start_state, nullptr, c_start);
  (void)root;
  ob::State* rand = si_->allocState();
  ob::State* cand = si_->allocState();
  Motion* solution = nullptr;
  long long it = 0;
  while (!ptc && (max_iterations_ <= 0 || it < max_iterations_)) {
    ++it;
    const bool to_goal = rng_.uniform01() < goal_bias;
    if (to_goal)
      si_->copyState(rand, goal->getState());
    else
      sampler_->sampleUniform(rand);
    Motion probe;
    probe.state = rand;
    Motion* near = nn_->nearest(&probe);
    const double d_rand = si_->distance(near->state, rand);
    if (!to_goal && !min_expand_control(d_rand)) continue;
    if (d_rand > range_)
      si_->getStateSpace()->interpolate(near->state, rand, range_ / d_rand, cand);
    else
      si_->copyState(cand, rand);
    EdgeProfile edge = profile(near->state, cand);
    if (!edge.valid) continue;
    double c_new = edge.end_cost;
    bool accepted = edge_transition(near->cost, edge, si_->distance(near->state, cand));
    if (!accepted && gradient_ && descend(cand, &c_new)) {
      edge = profile(near->state, cand);
      accepted = edge.valid && edge_transition(near->cost, edge, si_->distance(near->state, cand));
    }
    if (!accepted) continue;
    Motion* added = add_motion(cand, near, c_new);
    // try to connect the new node to the goal
    if (si_->distance(added->state, goal->getState()) <= goal_tol) {
      const EdgeProfile to_goal = profile(added->state, goal->getState());
      if (to_goal.valid && edge_transition(added->cost, to_goal, si_->distance(added->state, goal->getState()))) {
        solution = add_motion(goal->getState(), added, c_goal);
        break;
      }
    }
  }
  si_->freeState(rand);
  si_->freeState(cand);
  stats_["iterations"] = double(it);
  stats_["nodes"] = double(motions_.size());
  stats_["temperature"] = temperature_;
  if (!solution) return ob::PlannerStatus::TIMEOUT;  // time or iteration limit (see stats "iterations")
  auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
  std::vector<Motion*> chain;
  for (Motion* m = solution; m; m = m->parent) chain.push_back(m);
  for (auto itc = chain.rbegin(); itc != chain.rend(); ++itc) path->append((*itc)->state);
  pdef_->addSolutionPath(path, false, 0.0, getName());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

}  // namespace pliant::planners::detail
