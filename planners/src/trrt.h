// trrt.h — internal: T-RRT with nFailMax and GradienT-RRT, as ompl::base::Planner subclasses.
//
// T-RRT: L. Jaillet, J. Cortés, T. Siméon, "Sampling-Based Path Planning on Configuration-Space
// Costmaps", IEEE Trans. Robotics 26(4), 2010 — Algorithms 1–3: an RRT whose extensions must pass a
// transition test  p = exp(−(Δc/d) / (K·T))  (downhill always accepted, states above cost_threshold
// never). By default the test compares the new state with its parent, as in the paper; with
// peak_edge_test the climb is measured to the highest cost sampled along the edge (at motion_step
// resolution) over the distance to that point, so a long extension cannot tunnel through a costly
// region to a cheap state; the temperature T is divided by temp_change_factor after each accepted uphill move and
// multiplied by it after more than max_states_failed (nFailMax) consecutive rejections; frontier
// control (MinExpandControl) caps refinement expansions (shorter than frontier_threshold) at
// frontier_node_ratio of all expansions. OMPL 1.5's TRRT dropped nFailMax (2015), hence this class.
//
// GradienT-RRT: D. Berenson, T. Siméon, S. Srinivasa, "Addressing Cost-Space Chasms in
// Manipulation Planning", ICRA 2011: when an extension fails the transition test, the new state is
// moved down the cost gradient (paper Eq. 2 of pliant's source, ∇q = Jᵀ[C_i ∇x_i]) in steps of
// gradient_step metres of robot-point motion (at most gradient_max_steps, each step kept only if
// valid, its motion is valid and the cost decreases) and the result is added if it then passes the
// transition test from the same parent. This lets the tree slide into low-cost "chasms" that pure
// sampling rarely hits.
#pragma once

#include <ompl/base/Planner.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/RandomNumbers.h>

#include <deque>
#include <map>
#include <memory>
#include <string>

#include "ompl_space.h"

namespace pliant::planners::detail {

class TRRT : public ob::Planner {
 public:
  TRRT(std::shared_ptr<const CostSpace> cs, bool gradient);
  ~TRRT() override;

  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ob::PlannerData& data) const override;

  void setSeed(unsigned long long seed) { seed_ = seed; }
  void setMaxIterations(long long n) { max_iterations_ = n; }
  /// Counters of the last solve (iterations, nodes, transition tests, gradient descents, …).
  const std::map<std::string, double>& stats() const { return stats_; }

  // parameters (declared with OMPL's declareParam in the constructor)
  double range = 0.0;  ///< max extension (metres of robot-point motion); 0 = 10 voxels
  double goal_bias = 0.0;
  double max_states_failed = 10;    ///< nFailMax
  double temp_change_factor = 1.1;  ///< α
  double init_temperature = 1e-6;
  double frontier_threshold = 0.0;   ///< δ; 0 = range / 2
  double frontier_node_ratio = 0.1;  ///< ρ
  double cost_threshold = std::numeric_limits<double>::infinity();
  double k_constant = 0.0;      ///< K; 0 = mean cost of start and goal, or 1 if that is 0
  double goal_tolerance = 0.0;  ///< connect attempts when this close to the goal; 0 = range
  double gradient_step = 0.0;   ///< metres per descent step; 0 = one voxel
  double gradient_max_steps = 20;
  double peak_edge_test = 0;  ///< 1: transition test on the edge's highest cost, 0: end state

 private:
  struct Motion {
    ob::State* state = nullptr;
    Motion* parent = nullptr;
    double cost = 0.0;
  };
  /// Validity and the highest cost along the edge a→b, sampled at motion_step (the endpoint
  /// included). `t_peak` is the fraction of the edge where the highest cost occurs.
  struct EdgeProfile {
    bool valid = false;
    double end_cost = 0.0;
    double peak = 0.0;
    double t_peak = 1.0;
  };
  EdgeProfile profile(const ob::State* a, const ob::State* b) const;
  /// Transition test of an edge: the climb to its highest cost over the distance to that point.
  bool edge_transition(double cost_a, const EdgeProfile& e, double distance);
  Motion* add_motion(const ob::State* s, Motion* parent, double cost);
  bool transition_test(double c_parent, double c_child, double distance);
  bool min_expand_control(double rand_distance);
  /// Move `s` down the Eq. 2 gradient; returns true if it improved (s is updated, cost in *c).
  bool descend(ob::State* s, double* c);

  std::shared_ptr<const CostSpace> cs_;
  bool gradient_;
  unsigned long long seed_ = 1;
  long long max_iterations_ = 0;
  ompl::RNG rng_;
  ob::StateSamplerPtr sampler_;
  std::shared_ptr<ompl::NearestNeighbors<Motion*>> nn_;
  std::deque<Motion> motions_;
  double temperature_ = 0.0, k_ = 1.0, range_ = 0.0, frontier_ = 0.0;
  double fails_ = 0, n_expand_ = 0, n_refine_ = 0;
  std::map<std::string, double> stats_;
};

}  // namespace pliant::planners::detail
