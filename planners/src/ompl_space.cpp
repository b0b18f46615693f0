// ompl_space.cpp — OMPL validity checker, voxel-resolution motion validator and seeded sampler.
#include "ompl_space.h"

#include <cmath>
#include <limits>

namespace pliant::planners::detail {

using namespace pliant::core;

core::Pose to_pose(const ob::State* s) {
  const auto* se3 = s->as<ob::SE3StateSpace::StateType>();
  const auto& r = se3->rotation();
  Pose p;
  p.position = Eigen::Vector3d(se3->getX(), se3->getY(), se3->getZ());
  p.orientation = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized();
  return p;
}

void from_pose(ob::State* s, const core::Pose& p) {
  auto* se3 = s->as<ob::SE3StateSpace::StateType>();
  se3->setXYZ(p.position.x(), p.position.y(), p.position.z());
  const Eigen::Quaterniond q = p.orientation.normalized();
  se3->rotation().w = q.w();
  se3->rotation().x = q.x();
  se3->rotation().y = q.y();
  se3->rotation().z = q.z();
}

Eigen::Isometry3d to_isometry(const ob::State* s) { return to_pose(s).isometry(); }

double state_cost(const CostSpace& cs, const ob::State* s) {
  if (!cs.si->satisfiesBounds(s)) return std::numeric_limits<double>::quiet_NaN();
  return cs.world->cost.evaluate(to_isometry(s));
}

double sweep_distance(const CostSpace& cs, const ob::State* a, const ob::State* b) {
  const Pose pa = to_pose(a), pb = to_pose(b);
  return (pa.position - pb.position).norm() + cs.robot_radius * pa.orientation.angularDistance(pb.orientation);
}

int motion_steps(const CostSpace& cs, const ob::State* a, const ob::State* b) {
  return std::max(1, int(std::ceil(sweep_distance(cs, a, b) / cs.motion_step)));
}

namespace {

class CostValidityChecker : public ob::StateValidityChecker {
 public:
  CostValidityChecker(const ob::SpaceInformationPtr& si, const CostSpace* cs) : ob::StateValidityChecker(si), cs_(cs) {}
  bool isValid(const ob::State* s) const override { return cost_feasible(state_cost(*cs_, s)); }

 private:
  const CostSpace* cs_;
};

/// Checks every state along the interpolated edge so that no robot point moves more than
/// motion_step between two checks.
class VoxelMotionValidator : public ob::MotionValidator {
 public:
  VoxelMotionValidator(const ob::SpaceInformationPtr& si, const CostSpace* cs) : ob::MotionValidator(si), cs_(cs) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    std::pair<ob::State*, double> last{nullptr, 0.0};
    return check(s1, s2, last);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    return check(s1, s2, last);
  }

 private:
  bool check(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const {
    if (!si_->isValid(s2)) {
      invalid_++;
      if (last.first) si_->copyState(last.first, s1);
      last.second = 0.0;
      return false;
    }
    const int n = motion_steps(*cs_, s1, s2);
    ob::State* tmp = si_->allocState();
    bool ok = true;
    double last_t = 0.0;
    for (int i = 1; i < n; ++i) {
      const double t = double(i) / n;
      si_->getStateSpace()->interpolate(s1, s2, t, tmp);
      if (!si_->isValid(tmp)) {
        ok = false;
        break;
      }
      last_t = t;
    }
    if (!ok) {
      invalid_++;
      if (last.first) si_->getStateSpace()->interpolate(s1, s2, last_t, last.first);
      last.second = last_t;
    } else {
      valid_++;
    }
    si_->freeState(tmp);
    return ok;
  }
  const CostSpace* cs_;
};

/// Uniform SE(3) sampler over the translation bounds with uniform orientation, seeded per instance.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, unsigned long long seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(std::uint_fast32_t(seed & 0xffffffffULL));
  }
  void sampleUniform(ob::State* s) override {
    const auto& b = space_->as<ob::SE3StateSpace>()->getBounds();
    auto* se3 = s->as<ob::SE3StateSpace::StateType>();
    se3->setXYZ(rng_.uniformReal(b.low[0], b.high[0]), rng_.uniformReal(b.low[1], b.high[1]),
                rng_.uniformReal(b.low[2], b.high[2]));
    double q[4];
    rng_.quaternion(q);  // x, y, z, w
    se3->rotation().x = q[0];
    se3->rotation().y = q[1];
    se3->rotation().z = q[2];
    se3->rotation().w = q[3];
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double distance) override {
    sampleUniform(s);
    const double d = space_->distance(near, s);
    if (d > distance) space_->interpolate(near, s, distance / d, s);
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double stddev) override {
    sampleUniformNear(s, mean, std::abs(rng_.gaussian(0.0, stddev)));
  }
};

}  // namespace

std::shared_ptr<CostSpace> make_cost_space(const World& world, unsigned long long seed, double motion_step) {
  auto cs = std::make_shared<CostSpace>();
  cs->world = &world;
  cs->robot_radius = std::max(world.robot.radius(), world.grid->spec().resolution);
  cs->motion_step = motion_step > 0 ? motion_step : 0.5 * world.grid->spec().resolution;
  cs->sampler_seed = std::make_shared<std::atomic<unsigned long long>>(seed * 0x9E3779B97F4A7C15ULL + 1);
  auto space = std::make_shared<ob::SE3StateSpace>();
  const GridSpec& g = world.grid->spec();
  ob::RealVectorBounds bounds(3);
  for (int a = 0; a < 3; ++a) {
    bounds.setLow(unsigned(a), g.origin[a]);
    bounds.setHigh(unsigned(a), g.max_corner()[a]);
  }
  space->setBounds(bounds);
  // rotation distance (radians) weighted by the robot radius: both parts become metres of motion
  space->setSubspaceWeight(1, cs->robot_radius);
  auto seeds = cs->sampler_seed;
  space->setStateSamplerAllocator([seeds](const ob::StateSpace* sp) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(sp, seeds->fetch_add(0x9E3779B97F4A7C15ULL));
  });
  cs->si = std::make_shared<ob::SpaceInformation>(space);
  cs->si->setStateValidityChecker(std::make_shared<CostValidityChecker>(cs->si, cs.get()));
  cs->si->setMotionValidator(std::make_shared<VoxelMotionValidator>(cs->si, cs.get()));
  cs->si->setup();
  return cs;
}

CostObjective::CostObjective(const ob::SpaceInformationPtr& si, std::shared_ptr<const CostSpace> cs,
                             double path_length_weight)
    : ob::OptimizationObjective(si), cs_(std::move(cs)), path_length_weight_(path_length_weight) {
  description_ = "pliant Eq. 1 deformation cost (mechanical work)";
}

ob::Cost CostObjective::stateCost(const ob::State* s) const { return ob::Cost(state_cost(*cs_, s)); }

ob::Cost CostObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
  const double c1 = state_cost(*cs_, s1), c2 = state_cost(*cs_, s2);
  return ob::Cost(std::max(0.0, c2 - c1) + path_length_weight_ * si_->distance(s1, s2));
}

}  // namespace pliant::planners::detail
