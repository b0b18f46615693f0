// tet_mesh.h — tetrahedral meshes of voxelized bodies for the Bullet validator (paper §IV-D).
// Each voxel cube is split into the 6 tetrahedra of the Kuhn (Freudenthal) triangulation around its
// main diagonal; the split is the same in every cube, so neighbouring cubes share face diagonals and
// the mesh is conforming, and it matches the planner's voxels exactly.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace pliant::sim_validator {

/// @brief Nodes and tetrahedra (node indices, positive orientation).
struct TetMesh {
  std::vector<Eigen::Vector3d> nodes;
  std::vector<std::array<int, 4>> tets;
};

/// @brief Tetrahedralize voxels given by integer lattice coordinates k (cube [k, k+1]·resolution).
TetMesh tetrahedralize_voxels(const std::vector<Eigen::Vector3i>& lattice, double resolution);

/// @brief Signed volume of tet t at the given node positions (positive when not inverted).
double tet_volume(const TetMesh& mesh, std::size_t t, const std::vector<Eigen::Vector3d>& positions);
/// @brief Sum of signed tet volumes at `positions` (pass mesh.nodes for the rest volume).
double total_volume(const TetMesh& mesh, const std::vector<Eigen::Vector3d>& positions);
/// @brief Number of tets with non-positive volume.
std::size_t count_inverted(const TetMesh& mesh, const std::vector<Eigen::Vector3d>& positions);

}  // namespace pliant::sim_validator
