// ompl_space.h — internal: pliant's cost space as OMPL objects. SE(3) state space bounded by the
// grid, Eq. 1 validity (NaN/∞ invalid), motions checked at voxel resolution, a seeded uniform
// sampler (so every run is reproducible from its seed) and the cost objective OMPL's TRRT uses.
#pragma once

#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include <atomic>
#include <memory>

#include "pliant/core/scenario.h"

namespace pliant::planners::detail {

namespace ob = ompl::base;

/// The world seen through OMPL. `motion_step` is the largest displacement of any robot point
/// between two checked states on an edge (metres).
struct CostSpace {
  const core::World* world = nullptr;
  ob::SpaceInformationPtr si;
  double robot_radius = 0.0;
  double motion_step = 0.0;
  std::shared_ptr<std::atomic<unsigned long long>> sampler_seed;  ///< next sampler seed
};

core::Pose to_pose(const ob::State* s);
void from_pose(ob::State* s, const core::Pose& p);
Eigen::Isometry3d to_isometry(const ob::State* s);
double state_cost(const CostSpace& cs, const ob::State* s);
/// Displacement bound of robot points between two states: |Δp| + r·Δθ.
double sweep_distance(const CostSpace& cs, const ob::State* a, const ob::State* b);
/// Number of equal steps that keep every robot point within motion_step between checked states (≥ 1).
int motion_steps(const CostSpace& cs, const ob::State* a, const ob::State* b);

/// Build the space for `world`. Samplers allocated from it are seeded from `seed` in allocation order.
std::shared_ptr<CostSpace> make_cost_space(const core::World& world, unsigned long long seed, double motion_step);

/// Eq. 1 state cost as an OMPL objective (for OMPL's TRRT); motion cost = mechanical work
/// max(0, c2 − c1) + path_length_weight·distance, as OMPL's MechanicalWorkOptimizationObjective.
class CostObjective : public ob::OptimizationObjective {
 public:
  CostObjective(const ob::SpaceInformationPtr& si, std::shared_ptr<const CostSpace> cs, double path_length_weight);
  ob::Cost stateCost(const ob::State* s) const override;
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override;
  bool isSymmetric() const override { return false; }

 private:
  std::shared_ptr<const CostSpace> cs_;
  double path_length_weight_;
};

}  // namespace pliant::planners::detail
