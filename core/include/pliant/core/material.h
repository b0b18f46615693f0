// material.h — deformability/sensitivity pairs and the per-point cost of paper Eq. 1.
#pragma once

#include <cmath>
#include <limits>

namespace pliant::core {

/// @brief Material of a voxel or robot point. D in [0,1] (0 rigid, 1 empty), S >= 0 (+inf allowed,
/// NaN forbids any state touching it).
struct Material {
  double deformability = 1.0;
  double sensitivity = 0.0;

  static Material free_space() { return {1.0, 0.0}; }
  static Material rigid() { return {0.0, 0.0}; }
  bool operator==(const Material& o) const {
    return deformability == o.deformability &&
           (sensitivity == o.sensitivity || (std::isnan(sensitivity) && std::isnan(o.sensitivity)));
  }
};

/// @brief Paper Eq. 1 for a robot point a inside an occupied environment voxel b:
///   C = Da/(Da+Db)·Sa + Db/(Da+Db)·Sb.
/// Conventions (docs/cost.md): both rigid (Da+Db == 0) ⇒ NaN (implicit collision); any NaN
/// sensitivity ⇒ NaN; a term whose weight is exactly 0 contributes 0 even when its S is +inf
/// (a rigid voxel is not deformed, so its sensitivity does not matter).
inline double eq1_cost(double da, double sa, double db, double sb) {
  if (std::isnan(sa) || std::isnan(sb)) return std::numeric_limits<double>::quiet_NaN();
  const double sum = da + db;
  if (!(sum > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double ta = da > 0.0 ? (da / sum) * sa : 0.0;
  const double tb = db > 0.0 ? (db / sum) * sb : 0.0;
  return ta + tb;
}

/// @brief A state cost is feasible when it is finite (NaN = collision/forbidden, +inf = forbidden).
inline bool cost_feasible(double c) { return std::isfinite(c); }

}  // namespace pliant::core
