// cost_kernel_avx2.cpp — AVX2 version of the Eq. 1 cost kernel (8 robot points per step).
// Compiled with -mavx2 -mfma -ffp-contract=off; only called after cpu_has_avx2() said yes.
#include <immintrin.h>

#include <cmath>
#include <limits>

#include "cost_kernel.h"

namespace pliant::core::detail {

double cost_kernel_avx2(const KernelArgs& a) {
  const __m256 m0 = _mm256_set1_ps(a.m[0]), m1 = _mm256_set1_ps(a.m[1]), m2 = _mm256_set1_ps(a.m[2]),
               m3 = _mm256_set1_ps(a.m[3]);
  const __m256 m4 = _mm256_set1_ps(a.m[4]), m5 = _mm256_set1_ps(a.m[5]), m6 = _mm256_set1_ps(a.m[6]),
               m7 = _mm256_set1_ps(a.m[7]);
  const __m256 m8 = _mm256_set1_ps(a.m[8]), m9 = _mm256_set1_ps(a.m[9]), m10 = _mm256_set1_ps(a.m[10]),
               m11 = _mm256_set1_ps(a.m[11]);
  const __m256i nx = _mm256_set1_epi32(a.nx), ny = _mm256_set1_epi32(a.ny);
  const __m256i minus1 = _mm256_set1_epi32(-1);
  const __m256 nxf = _mm256_set1_ps(float(a.nx)), nyf = _mm256_set1_ps(float(a.ny)), nzf = _mm256_set1_ps(float(a.nz));
  const __m256 outside = _mm256_set1_ps(a.outside);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  __m256 acc = _mm256_setzero_ps();

  for (std::size_t i = 0; i < a.n; i += 8) {
    const std::size_t left = a.n - i;
    __m256 px, py, pz;
    __m256i valid;
    if (left >= 8) {
      px = _mm256_loadu_ps(a.x + i);
      py = _mm256_loadu_ps(a.y + i);
      pz = _mm256_loadu_ps(a.z + i);
      valid = minus1;
    } else {
      valid = _mm256_cmpgt_epi32(_mm256_set1_epi32(int(left)), lane);
      px = _mm256_maskload_ps(a.x + i, valid);
      py = _mm256_maskload_ps(a.y + i, valid);
      pz = _mm256_maskload_ps(a.z + i, valid);
    }
    // g = M * p, evaluated as ((m0*x + m1*y) + m2*z) + m3 to match the scalar kernel bit for bit.
    const __m256 gx = _mm256_add_ps(
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(m0, px), _mm256_mul_ps(m1, py)), _mm256_mul_ps(m2, pz)), m3);
    const __m256 gy = _mm256_add_ps(
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(m4, px), _mm256_mul_ps(m5, py)), _mm256_mul_ps(m6, pz)), m7);
    const __m256 gz = _mm256_add_ps(
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(m8, px), _mm256_mul_ps(m9, py)), _mm256_mul_ps(m10, pz)), m11);
    // inside ⇔ 0 <= g < n on every axis, compared in float (NaN compares false); for g >= 0
    // truncation equals floor, so the index needs no rounding step.
    const __m256 zero = _mm256_setzero_ps();
    __m256 inf = _mm256_and_ps(_mm256_cmp_ps(gx, zero, _CMP_GE_OQ), _mm256_cmp_ps(gx, nxf, _CMP_LT_OQ));
    inf = _mm256_and_ps(inf, _mm256_and_ps(_mm256_cmp_ps(gy, zero, _CMP_GE_OQ), _mm256_cmp_ps(gy, nyf, _CMP_LT_OQ)));
    inf = _mm256_and_ps(inf, _mm256_and_ps(_mm256_cmp_ps(gz, zero, _CMP_GE_OQ), _mm256_cmp_ps(gz, nzf, _CMP_LT_OQ)));
    const __m256i in = _mm256_and_si256(_mm256_castps_si256(inf), valid);
    const __m256i ix = _mm256_cvttps_epi32(gx);
    const __m256i iy = _mm256_cvttps_epi32(gy);
    const __m256i iz = _mm256_cvttps_epi32(gz);
    const __m256i idx = _mm256_add_epi32(ix, _mm256_mullo_epi32(nx, _mm256_add_epi32(iy, _mm256_mullo_epi32(ny, iz))));
    // lanes outside the grid take `outside`, padding lanes past n take 0
    const __m256 src = _mm256_and_ps(outside, _mm256_castsi256_ps(valid));
    const __m256 c = _mm256_mask_i32gather_ps(src, a.table, idx, _mm256_castsi256_ps(in), 4);
    acc = _mm256_add_ps(acc, c);
    if (_mm256_movemask_ps(_mm256_cmp_ps(c, c, _CMP_UNORD_Q)) != 0) return std::numeric_limits<double>::quiet_NaN();
  }
  alignas(32) float lanes[8];
  _mm256_store_ps(lanes, acc);
  double sum = 0.0;
  for (float l : lanes) sum += double(l);
  return sum;
}

}  // namespace pliant::core::detail
