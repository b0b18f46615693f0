// cost.cpp — CostField: Eq. 1 lookup tables per robot material and pose evaluation.
#include "pliant/core/cost.h"

#include <cmath>
#include <limits>

#include "cost_kernel.h"
#include "pliant/core/error.h"

namespace pliant::core {

const char* to_string(OutsidePolicy p) {
  switch (p) {
    case OutsidePolicy::Infeasible:
      return "infeasible";
    case OutsidePolicy::Free:
      return "free";
    case OutsidePolicy::Rigid:
      return "rigid";
  }
  return "?";
}

namespace {

/// Eq. 1 between a robot material and one environment voxel, 0 where the voxel is free space.
double voxel_cost(const Material& a, double db, double sb) {
  if (db == 1.0 && sb == 0.0) return 0.0;  // free space is not "occupied": no contribution
  return eq1_cost(a.deformability, a.sensitivity, db, sb);
}

double outside_cost(const Material& a, OutsidePolicy p) {
  switch (p) {
    case OutsidePolicy::Infeasible:
      return std::numeric_limits<double>::quiet_NaN();
    case OutsidePolicy::Free:
      return 0.0;
    case OutsidePolicy::Rigid:
      return eq1_cost(a.deformability, a.sensitivity, 0.0, 0.0);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// Row-major 3×4 map from body coordinates to continuous grid coordinates.
void grid_affine(const GridSpec& spec, const Eigen::Isometry3d& pose, float out[12]) {
  const double inv = 1.0 / spec.resolution;
  const Eigen::Matrix3d r = pose.linear() * inv;
  const Eigen::Vector3d t = (pose.translation() - spec.origin) * inv;
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) out[row * 4 + col] = float(r(row, col));
    out[row * 4 + 3] = float(t(row));
  }
}

}  // namespace

CostField::CostField(std::shared_ptr<const VoxelGrid> env, const RobotModel& robot, OutsidePolicy outside)
    : robot_(robot), outside_(outside), env_(std::move(env)) {
  if (!env_) throw Error("cost field: no environment grid");
  spec_ = env_->spec();
  if (spec_.size() >= (std::size_t(1) << 31)) throw Error("cost field: grid has more than 2^31 voxels");
  const std::size_t n = spec_.size();
  const auto& groups = robot_.groups();
  table_.resize(groups.size() * n);
  outside_value_.resize(groups.size());
  const float* d = env_->deformability_data().data();
  const float* s = env_->sensitivity_data().data();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    float* row = table_.data() + g * n;
    const Material& m = groups[g].material;
    for (std::size_t v = 0; v < n; ++v) row[v] = float(voxel_cost(m, d[v], s[v]));
    outside_value_[g] = float(outside_cost(m, outside_));
  }
}

bool CostField::simd_available() { return detail::cpu_has_avx2(); }

double CostField::evaluate(const Eigen::Isometry3d& pose) const {
  detail::KernelArgs args{};
  grid_affine(spec_, pose, args.m);
  args.nx = spec_.dims.x();
  args.ny = spec_.dims.y();
  args.nz = spec_.dims.z();
  const bool simd = !force_scalar_ && detail::cpu_has_avx2();
  const std::size_t n = spec_.size();
  double total = 0.0;
  const auto& groups = robot_.groups();
  for (std::size_t g = 0; g < groups.size(); ++g) {
    args.x = robot_.x() + groups[g].begin;
    args.y = robot_.y() + groups[g].begin;
    args.z = robot_.z() + groups[g].begin;
    args.n = groups[g].end - groups[g].begin;
    args.table = table_.data() + g * n;
    args.outside = outside_value_[g];
    const double c = simd ? detail::cost_kernel_avx2(args) : detail::cost_kernel_scalar(args);
    if (std::isnan(c)) return c;
    total += c;
  }
  return total;
}

double CostField::evaluate_reference(const Eigen::Isometry3d& pose, std::vector<double>* per_point) const {
  if (per_point) per_point->assign(robot_.size(), 0.0);
  double total = 0.0;
  for (const auto& g : robot_.groups()) {
    for (std::size_t i = g.begin; i < g.end; ++i) {
      const Eigen::Vector3d w = pose * robot_.point(i);
      const Eigen::Vector3i ijk = spec_.world_to_index(w);
      double c;
      if (!spec_.contains_index(ijk)) {
        c = outside_cost(g.material, outside_);
      } else {
        const std::size_t v = spec_.linear(ijk);
        c = voxel_cost(g.material, env_->deformability(v), env_->sensitivity(v));
      }
      if (per_point) (*per_point)[i] = c;
      total += c;
    }
  }
  return total;
}

std::size_t CostField::count_contacts(const Eigen::Isometry3d& pose) const {
  std::size_t count = 0;
  for (std::size_t i = 0; i < robot_.size(); ++i) {
    const Eigen::Vector3i ijk = spec_.world_to_index(pose * robot_.point(i));
    if (!spec_.contains_index(ijk) || env_->occupied(spec_.linear(ijk))) ++count;
  }
  return count;
}

std::size_t CostField::memory_bytes() const {
  return table_.capacity() * sizeof(float) + 3 * robot_.size() * sizeof(float);
}

}  // namespace pliant::core
