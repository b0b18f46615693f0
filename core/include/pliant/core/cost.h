// cost.h — the deformation cost of a robot pose (paper Eq. 1 summed over the robot's points).
// This is the hot path of every planner. A CostField precomputes, for each robot material m and
// environment voxel v, the Eq. 1 value c[m][v] (0 for free voxels, NaN where infeasible), so that a
// pose evaluation is: transform point → voxel index → one load → add. An AVX2 kernel (selected at
// run time) does 8 points per step; NaN short-circuits evaluation after every block.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "pliant/core/grid.h"
#include "pliant/core/robot.h"

namespace pliant::core {

/// @brief What a robot point outside the grid costs.
enum class OutsidePolicy {
  Infeasible,  ///< NaN: the state is invalid (default)
  Free,        ///< outside is free space: 0
  Rigid,       ///< outside is rigid material (D=0,S=0): NaN for rigid points, S_a for soft points
};
const char* to_string(OutsidePolicy p);

/// @brief Precomputed per-material Eq. 1 cost over an environment grid for one robot.
class CostField {
 public:
  CostField() = default;
  CostField(std::shared_ptr<const VoxelGrid> env, const RobotModel& robot,
            OutsidePolicy outside = OutsidePolicy::Infeasible);

  /// @brief Sum of Eq. 1 over all robot points at `pose` (body → world). NaN as soon as one point
  /// is infeasible (evaluation stops early), +inf if a point touches an infinite sensitivity.
  double evaluate(const Eigen::Isometry3d& pose) const;

  /// @brief Same sum, computed point by point in double precision straight from Eq. 1 (no table,
  /// no SIMD). Used by tests as the reference and by tools that need per-point costs.
  double evaluate_reference(const Eigen::Isometry3d& pose, std::vector<double>* per_point = nullptr) const;

  /// @brief Number of robot points whose environment voxel is occupied or outside the grid.
  std::size_t count_contacts(const Eigen::Isometry3d& pose) const;

  const GridSpec& spec() const { return spec_; }
  const VoxelGrid& environment() const { return *env_; }
  const RobotModel& robot() const { return robot_; }
  OutsidePolicy outside_policy() const { return outside_; }
  std::size_t memory_bytes() const;
  /// @brief True when the SIMD kernel is in use on this CPU.
  static bool simd_available();
  /// @brief Force the scalar kernel (tests compare both paths).
  void set_force_scalar(bool v) { force_scalar_ = v; }

 private:
  GridSpec spec_;
  RobotModel robot_;
  OutsidePolicy outside_ = OutsidePolicy::Infeasible;
  std::shared_ptr<const VoxelGrid> env_;  // shared, immutable; used by evaluate_reference
  std::vector<float> table_;              // groups × voxels
  std::vector<float> outside_value_;      // per group
  bool force_scalar_ = false;
};

}  // namespace pliant::core
