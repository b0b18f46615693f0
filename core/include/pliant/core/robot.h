// robot.h — the moving object as a set of body-frame points (voxel centres) with materials.
// Points are stored structure-of-arrays and grouped by material so the cost kernel runs one
// tight loop per material (see cost.h).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "pliant/core/material.h"

namespace pliant::core {

/// @brief Body-frame point set of the moving object. Each point has its own material; a rigid core
/// (D=0) inside a soft shell is expressed by giving the core points a rigid material.
class RobotModel {
 public:
  /// @brief A contiguous run [begin, end) of points sharing `material`.
  struct Group {
    Material material;
    std::size_t begin = 0;
    std::size_t end = 0;
  };

  RobotModel() = default;
  /// @brief Build from points and per-point materials (any order; points are regrouped by material,
  /// keeping their relative order inside a group).
  RobotModel(const std::vector<Eigen::Vector3d>& points, const std::vector<Material>& materials, double resolution);

  std::size_t size() const { return x_.size(); }
  double resolution() const { return resolution_; }
  const std::vector<Group>& groups() const { return groups_; }
  const float* x() const { return x_.data(); }
  const float* y() const { return y_.data(); }
  const float* z() const { return z_.data(); }
  Eigen::Vector3d point(std::size_t i) const { return {x_[i], y_[i], z_[i]}; }
  const Material& material_of(std::size_t i) const;
  /// @brief Radius of the smallest origin-centred ball containing all points.
  double radius() const { return radius_; }

 private:
  std::vector<float> x_, y_, z_;
  std::vector<Group> groups_;
  double resolution_ = 0.0;
  double radius_ = 0.0;
};

}  // namespace pliant::core
