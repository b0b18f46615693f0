// cost_kernel.h — internal: the flat-array kernels behind CostField::evaluate.
// No Eigen or FCL types here, so the AVX2 translation unit cannot change any ABI.
#pragma once

#include <cstddef>

namespace pliant::core::detail {

/// Inputs of one kernel call: one material group of robot points.
struct KernelArgs {
  const float* x;
  const float* y;
  const float* z;
  std::size_t n;
  const float* table;  ///< Eq. 1 value per environment voxel for this group's material
  float outside;       ///< value for a point outside the grid
  float m[12];         ///< row-major 3×4 affine map body point → continuous grid coordinates
  int nx, ny, nz;
};

/// Both kernels accumulate in 8 float lanes (point i of the group goes to lane i % 8), add the
/// lanes in order into a double, and return NaN as soon as a block of 8 produced a NaN. They give
/// bit-identical results.
double cost_kernel_scalar(const KernelArgs& a);
double cost_kernel_avx2(const KernelArgs& a);
bool cpu_has_avx2();

}  // namespace pliant::core::detail
