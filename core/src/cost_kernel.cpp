// cost_kernel.cpp — portable scalar Eq. 1 cost kernel, bit-identical to the AVX2 one.
#include "cost_kernel.h"

#include <cmath>
#include <limits>

namespace pliant::core::detail {

double cost_kernel_scalar(const KernelArgs& a) {
  float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  const float* m = a.m;
  for (std::size_t i = 0; i < a.n; i += 8) {
    const std::size_t end = (a.n - i) < 8 ? a.n : i + 8;
    bool nan = false;
    for (std::size_t k = i; k < end; ++k) {
      const float px = a.x[k], py = a.y[k], pz = a.z[k];
      const float gx = ((m[0] * px + m[1] * py) + m[2] * pz) + m[3];
      const float gy = ((m[4] * px + m[5] * py) + m[6] * pz) + m[7];
      const float gz = ((m[8] * px + m[9] * py) + m[10] * pz) + m[11];
      float c = a.outside;
      // inside ⇔ 0 <= g < n (NaN compares false); for g >= 0 truncation is floor
      if (gx >= 0.0f && gy >= 0.0f && gz >= 0.0f && gx < float(a.nx) && gy < float(a.ny) && gz < float(a.nz))
        c = a.table[int(gx) + a.nx * (int(gy) + a.ny * int(gz))];
      acc[k - i] += c;
      nan |= std::isnan(c);
    }
    if (nan) return std::numeric_limits<double>::quiet_NaN();
  }
  double sum = 0.0;
  for (float l : acc) sum += double(l);
  return sum;
}

bool cpu_has_avx2() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
#else
  return false;
#endif
}

}  // namespace pliant::core::detail
