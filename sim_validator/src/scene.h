// scene.h — one replay's simulated scene: the Bullet world with the environment and the robot built
// from a pliant world (scene_build.cpp), stepped with the robot towed along the schedule
// (scene_step.cpp), torn where tets pass the tear limits (tearing.cpp) and measured (measures.cpp).
// Internal to the library.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "bullet_world.h"
#include "pliant/core/scenario.h"
#include "pliant/sim_validator/replay.h"
#include "schedule.h"

namespace pliant::sim_validator::detail {

/// Collision groups: the robot's soft body never collides with its own core.
constexpr int kGroupEnv = 1 << 6;
constexpr int kGroupRobot = 1 << 7;
constexpr int kGroupCore = 1 << 8;
constexpr int kAll = -1;

class Scene {
 public:
  /// Build the scene; `schedule` gives the robot's swept volume (active_margin cropping). Fills the
  /// body counts of `info`. @throws core::Error over max_tets.
  Scene(const core::World& world, const ReplayConfig& cfg, const Schedule& schedule, ReplayResult& info);

  /// Initial placement: no velocity.
  void place_robot(const Eigen::Isometry3d& pose);
  /// Move the robot to `pose` for the end of the next step (kinematic bodies get their velocity from
  /// the move), step once, tear. Returns false (with the reason) when the state diverged.
  bool step(const Eigen::Isometry3d& pose, std::string& why);
  void collect_garbage() { bullet_.collect_garbage(); }

  /// Largest speed of any free node.
  double max_node_speed() const;
  void measure(WaypointMeasure& m) const;
  void residual(ResidualMeasure& r) const;
  /// Rest volume torn so far (robot + env).
  double torn_volume() const;
  /// Volume lost now, robot + env, elastic + torn (what the waypoint measure sums).
  double volume_lost() const;
  /// Rest volume of every simulated soft body.
  double rest_volume() const;

 private:
  // scene_build.cpp
  btCollisionShape* make_shape(const core::Shape& s, double inset);
  void build_environment(const Schedule& schedule, ReplayResult& info);
  void build_robot(ReplayResult& info);
  // scene_step.cpp
  void relax();
  void snap_anchors();
  bool check(std::string& why) const;
  // tearing.cpp
  void tear();
  // measures.cpp
  double penetration() const;

  const core::World& world_;
  const ReplayConfig& cfg_;
  double res_ = 0.0;
  double inset_ = 0.0;           ///< rigid shapes are inset by this much (the soft collision margin)
  double velocity_decay_ = 1.0;  ///< per step factor exp(−mass_damping·Δt) on free node velocities
  BulletWorld bullet_;
  std::vector<std::pair<btCollisionShape*, btTransform>> rigid_shapes_;  ///< static environment shapes
  SoftBody* robot_soft_ = nullptr;
  btRigidBody* robot_body_ = nullptr;
  const btCollisionShape* robot_rigid_shape_ = nullptr;
  Eigen::Isometry3d robot_offset_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  std::vector<std::pair<int, Eigen::Vector3d>> anchor_local_;
  double env_rest_volume_ = 0.0;  ///< whole soft bodies (before cropping)
  Eigen::Vector3d bounds_min_, bounds_max_;
};

/// Automatic mass scaling (ReplayConfig::density = 0): ρ = (λ + 2μ)(Δt / h)².
double scaled_density(const ReplayConfig& cfg, double voxel);

}  // namespace pliant::sim_validator::detail
