// voxelize.h — solid voxelization of shapes on a GridSpec, and robust inside tests.
// Meshes are filled with ray-parity voting along several directions so that a
// mesh with small holes is still filled correctly (a hole spoils only the rays through it).
#pragma once

#include <cstdint>
#include <vector>

#include "pliant/core/grid.h"
#include "pliant/core/shape.h"

namespace pliant::core {

/// @brief Settings of the solid voxelizer.
struct VoxelizeConfig {
  int rays_per_axis = 1;  ///< jittered parity rays per axis direction (3 axes); majority vote wins
};

/// @brief Occupancy mask (1 = voxel centre inside the solid) over `grid`, for a placed shape.
/// Only voxels in the shape's world bounds are visited; the result has grid.size() entries.
std::vector<std::uint8_t> voxelize_solid(const ShapeInstance& shape, const GridSpec& grid,
                                         const VoxelizeConfig& config = {});

/// @brief Robust inside test for a world point: exact for primitives, generalized winding
/// number (>= 0.5) for meshes, which tolerates small holes.
bool point_inside(const ShapeInstance& shape, const Eigen::Vector3d& p);

/// @brief Voxel-centre points of a shape in its own frame (e.g. the points of a rigid body or of
/// its rigid core). Centres lie at (k + 0.5) * resolution for integer k.
struct BodyPoints {
  std::vector<Eigen::Vector3d> points;   ///< voxel centres in the shape frame [m], x fastest, then y, then z
  std::vector<Eigen::Vector3i> lattice;  ///< the integer k triple of each point (same order)
};

/// @brief Voxelize a shape in its own frame on the lattice whose voxel corners are integer
/// multiples of `resolution`, using the same solid voxelizer as voxelize_solid (identity pose).
/// @throws Error if resolution is not positive and finite, or no voxel centre lies inside the shape.
BodyPoints voxelize_body(const Shape& shape, double resolution);

}  // namespace pliant::core
