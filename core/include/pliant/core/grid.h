// grid.h — the dense voxel grid of the environment (paper §III-A).
// Geometry (GridSpec) is separate from content (VoxelGrid) so that SDFs,
// cost fields and occupancy masks share one indexing scheme.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pliant::core {

/// @brief Geometry of a dense, axis-aligned voxel lattice.
/// Voxel (i,j,k) covers [origin + (i,j,k)*resolution, origin + (i+1,j+1,k+1)*resolution);
/// its centre is origin + (i+0.5, j+0.5, k+0.5)*resolution.
/// Linear index = i + dims.x * (j + dims.y * k)  (x fastest).
struct GridSpec {
  Eigen::Vector3d origin{0.0, 0.0, 0.0};  ///< world position of the grid's min corner [m]
  double resolution = 0.008;              ///< voxel edge length [m]
  Eigen::Vector3i dims{0, 0, 0};          ///< voxels along x, y, z

  std::size_t size() const { return std::size_t(dims.x()) * std::size_t(dims.y()) * std::size_t(dims.z()); }
  Eigen::Vector3d max_corner() const { return origin + dims.cast<double>() * resolution; }

  bool contains_index(const Eigen::Vector3i& ijk) const {
    return ijk.x() >= 0 && ijk.y() >= 0 && ijk.z() >= 0 && ijk.x() < dims.x() && ijk.y() < dims.y() &&
           ijk.z() < dims.z();
  }
  /// @brief Index of the voxel containing world point p (may be outside the grid).
  Eigen::Vector3i world_to_index(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d g = (p - origin) / resolution;
    return Eigen::Vector3i(int(std::floor(g.x())), int(std::floor(g.y())), int(std::floor(g.z())));
  }
  /// @brief Continuous grid coordinates (voxel units, 0 at the min corner).
  Eigen::Vector3d world_to_grid(const Eigen::Vector3d& p) const { return (p - origin) / resolution; }
  Eigen::Vector3d index_to_world(const Eigen::Vector3i& ijk) const {
    return origin + (ijk.cast<double>() + Eigen::Vector3d::Constant(0.5)) * resolution;
  }
  std::size_t linear(const Eigen::Vector3i& ijk) const {
    return std::size_t(ijk.x()) +
           std::size_t(dims.x()) * (std::size_t(ijk.y()) + std::size_t(dims.y()) * std::size_t(ijk.z()));
  }
  Eigen::Vector3i unlinear(std::size_t idx) const {
    const std::size_t nx = std::size_t(dims.x()), ny = std::size_t(dims.y());
    return Eigen::Vector3i(int(idx % nx), int((idx / nx) % ny), int(idx / (nx * ny)));
  }
  bool contains_world(const Eigen::Vector3d& p) const { return contains_index(world_to_index(p)); }
};

/// @brief Per-voxel deformability D in [0,1] and sensitivity S (>=0, +inf allowed, NaN = forbidden),
/// stored as a structure of arrays. Free space is D=1, S=0.
class VoxelGrid {
 public:
  VoxelGrid() = default;
  explicit VoxelGrid(const GridSpec& spec) : spec_(spec), d_(spec.size(), 1.0f), s_(spec.size(), 0.0f) {}

  const GridSpec& spec() const { return spec_; }
  std::size_t size() const { return d_.size(); }

  float deformability(std::size_t i) const { return d_[i]; }
  float sensitivity(std::size_t i) const { return s_[i]; }
  void set(std::size_t i, float d, float s) {
    d_[i] = d;
    s_[i] = s;
  }

  /// @brief A voxel is occupied unless it is exactly free space (D==1 and S==0).
  bool occupied(std::size_t i) const { return !(d_[i] == 1.0f && s_[i] == 0.0f); }

  const std::vector<float>& deformability_data() const { return d_; }
  const std::vector<float>& sensitivity_data() const { return s_; }
  std::vector<float>& deformability_data() { return d_; }
  std::vector<float>& sensitivity_data() { return s_; }

  std::size_t memory_bytes() const { return (d_.capacity() + s_.capacity()) * sizeof(float); }

 private:
  GridSpec spec_;
  std::vector<float> d_;
  std::vector<float> s_;
};

}  // namespace pliant::core
