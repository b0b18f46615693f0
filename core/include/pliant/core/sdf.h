// sdf.h — signed distance fields over a GridSpec, with trilinear interpolation and gradient.
// Bulk distances come from a linear-time Euclidean distance transform (Felzenszwalb &
// Huttenlocher 2012) of the solid occupancy; voxels near a surface are refined with exact FCL
// distance queries to the real geometry. The sign always comes from the occupancy (robust inside
// test), never from FCL (its mesh penetration depth is unreliable, see docs/toolchain facts).
//
// Conventions (implemented in core/src/sdf.cpp):
// - Samples live at voxel centres. The EDT measures centre-to-centre distances; the surface is taken to
//   lie half a voxel beyond the last centre on its side. With e_in / e_out the squared EDT (voxels^2) to
//   the nearest inside / outside centre:
//     outside voxel: d = +res * (sqrt(e_in) - 0.5)        inside voxel: d = -res * (sqrt(e_out) - 0.5)
//   so a voxel face-adjacent to the other phase gets |d| = res/2. For inside voxels the space beyond
//   the grid counts as outside (along axes with more than one voxel; a one-voxel axis is a 2-D slice,
//   i.e. an infinite extrusion): depths never exceed the distance to the grid boundary, and a solid
//   that touches the boundary gets its exact depth there from the FCL band.
// - Near-surface refinement (|d| <= exact_band * res, use_fcl, shapes non-empty): the magnitude becomes
//   the exact distance from the voxel centre to the surfaces of `shapes`; the sign stays the occupancy's.
//     outside voxel: |d| = min over shapes of the distance to the shape (= distance to their union);
//     inside voxel:  |d| = max over the shapes containing the centre of the distance to their surface,
//                    a lower bound of the distance to the union's boundary that ignores the internal
//                    surfaces of overlapping shapes (exact where a single shape contains the centre).
//   An inside voxel that no shape contains (occupancy/geometry disagreement at the boundary) gets the min.
//   Primitives: outside distances come from FCL (radius-0 sphere vs Box/Sphere/Cylinder, GST_LIBCCD, whose
//   sphere-primitive solvers are closed forms). Inside a primitive FCL's default query only reports -1 and
//   its signed (EPA) query is slow, up to ~1e-4 m off on curved shapes and can abort on an assert, so
//   the depth inside a primitive is computed in closed form. Meshes: fcl::BVHModel<OBBRSS>, whose answer is
//   the unsigned distance to the surface on both sides; a mesh contains the centre per the occupancy when
//   it is the only shape near the voxel, otherwise per point_inside() (voxelize.h). FCL leaves the mesh
//   distance uninitialised when the query touches a triangle exactly, so mesh queries are nudged by
//   1e-8 voxel and checked against the reported nearest point (retried, else 0).
// - A shape is consulted only if its world AABB grown by (exact_band + 1) voxels holds the voxel centre;
//   a band voxel with no such shape keeps its EDT value. |d| is finally clamped to max_distance (an empty
//   occupancy gives +max_distance everywhere).
// - Work is split over std::thread workers on disjoint ranges; results do not depend on the thread count.
// - Invalid input (size mismatches, non-positive resolution or dims, bad shapes) throws pliant::core::Error.
#pragma once

#include <cstdint>
#include <vector>

#include "pliant/core/grid.h"
#include "pliant/core/shape.h"

namespace pliant::core {

/// @brief Settings of the SDF builder.
struct SdfConfig {
  double exact_band = 2.0;    ///< refine |d| <= exact_band voxels with exact FCL distances
  bool use_fcl = true;        ///< false: EDT only (voxel-centre distances)
  float max_distance = 1e9f;  ///< clamp |d| (metres)
};

/// @brief Signed distance field: negative inside, positive outside, metres, sampled at voxel centres.
class SignedDistanceField {
 public:
  SignedDistanceField() = default;
  SignedDistanceField(const GridSpec& spec, std::vector<float> values);

  const GridSpec& spec() const { return spec_; }
  const std::vector<float>& data() const { return values_; }
  float at(std::size_t linear_index) const { return values_[linear_index]; }

  /// @brief Trilinear interpolation at a world point (clamped to the grid's voxel-centre box).
  double distance(const Eigen::Vector3d& p) const;
  /// @brief Gradient by central differences of the trilinear interpolant (step = resolution/2).
  Eigen::Vector3d gradient(const Eigen::Vector3d& p) const;

 private:
  GridSpec spec_;
  std::vector<float> values_;
};

/// @brief Squared Euclidean distance transform in voxel units (FH 2012): for every voxel the squared
/// distance (in voxels^2) to the nearest voxel whose `mask` value equals `target`. Infinite when none.
std::vector<float> distance_transform_sq(const std::vector<std::uint8_t>& mask, const Eigen::Vector3i& dims,
                                         std::uint8_t target);

/// @brief SDF of a set of solids. `occupancy` is the union of their solid voxelizations on `spec`
/// (1 inside). `shapes` is the exact geometry used for the near-surface FCL refinement.
SignedDistanceField build_sdf(const GridSpec& spec, const std::vector<std::uint8_t>& occupancy,
                              const std::vector<ShapeInstance>& shapes, const SdfConfig& config = {});

/// @brief SDF of placed solids: voxelizes each shape with voxelize_solid() (default VoxelizeConfig),
/// ORs the masks into the occupancy and calls build_sdf() with the same shapes.
SignedDistanceField build_sdf_for_shapes(const GridSpec& spec, const std::vector<ShapeInstance>& shapes,
                                         const SdfConfig& config = {});

}  // namespace pliant::core
