// gradient.h — the C-space cost gradient of paper Eq. 2 for 6-DOF planning:
//   ∇q = Jᵀ [C_1 ∇x_1, C_2 ∇x_2, …]
// over the robot points that lie in occupied voxels, where ∇x_i is the environment SDF gradient at
// the point (pointing out of the obstacle) scaled by the point's Eq. 1 cost C_i, and
// J_i = [I | −[r_i]×] maps a world-frame twist (v, ω) about the body origin to the point velocity
// v + ω × r_i (r_i = point − origin). Jᵀ f = (Σ f_i, Σ r_i × f_i): a force and a torque.
// Moving the robot along (force, torque) moves its points out of obstacles, i.e. it is a descent
// direction of the deformation cost (GradienT-RRT steps along it).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "pliant/core/scenario.h"

namespace pliant::core {

/// @brief A world-frame twist-space covector: linear part (force) and angular part (torque).
struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  bool is_zero() const { return force.isZero(0.0) && torque.isZero(0.0); }
};

/// @brief Jᵀ f for point forces f_i at world offsets r_i from the body origin.
Wrench transpose_jacobian(const std::vector<Eigen::Vector3d>& offsets, const std::vector<Eigen::Vector3d>& forces);

/// @brief Eq. 2 at `pose`: Σ over robot points in occupied voxels (or outside the grid) of
/// C_i·∇SDF(x_i), mapped through Jᵀ. Points with non-finite cost are skipped (the caller checks
/// feasibility separately). `contacts` receives the number of contributing points.
Wrench eq2_gradient(const World& world, const Eigen::Isometry3d& pose, std::size_t* contacts = nullptr);

/// @brief Apply a small world-frame twist to a pose: translation v, rotation ω (axis·angle) about
/// the body origin.
Eigen::Isometry3d apply_twist(const Eigen::Isometry3d& pose, const Eigen::Vector3d& v, const Eigen::Vector3d& w);

}  // namespace pliant::core
