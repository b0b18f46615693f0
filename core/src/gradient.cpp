// gradient.cpp — Eq. 2 (C-space cost gradient) from per-point Eq. 1 costs and the SDF gradient.
#include "pliant/core/gradient.h"

#include <cmath>

namespace pliant::core {

Wrench transpose_jacobian(const std::vector<Eigen::Vector3d>& offsets, const std::vector<Eigen::Vector3d>& forces) {
  Wrench w;
  for (std::size_t i = 0; i < offsets.size() && i < forces.size(); ++i) {
    w.force += forces[i];
    w.torque += offsets[i].cross(forces[i]);
  }
  return w;
}

Wrench eq2_gradient(const World& world, const Eigen::Isometry3d& pose, std::size_t* contacts) {
  std::vector<double> per_point;
  world.cost.evaluate_reference(pose, &per_point);
  const SignedDistanceField& sdf = world.sdf();
  const GridSpec& spec = world.grid->spec();
  std::vector<Eigen::Vector3d> offsets, forces;
  for (std::size_t i = 0; i < world.robot.size(); ++i) {
    const double c = per_point[i];
    if (!(c > 0.0) || !std::isfinite(c)) continue;
    const Eigen::Vector3d x = pose * world.robot.point(i);
    if (spec.contains_world(x) && !world.grid->occupied(spec.linear(spec.world_to_index(x)))) continue;
    offsets.push_back(x - pose.translation());
    forces.push_back(c * sdf.gradient(x));
  }
  if (contacts) *contacts = offsets.size();
  return transpose_jacobian(offsets, forces);
}

Eigen::Isometry3d apply_twist(const Eigen::Isometry3d& pose, const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
  Eigen::Isometry3d out = pose;
  const double angle = w.norm();
  if (angle > 0.0) out.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * pose.linear();
  out.translation() = pose.translation() + v;
  return out;
}

}  // namespace pliant::core
