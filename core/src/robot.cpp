// robot.cpp — RobotModel: regroup body points by material into SoA arrays.
#include "pliant/core/robot.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pliant/core/error.h"

namespace pliant::core {

RobotModel::RobotModel(const std::vector<Eigen::Vector3d>& points, const std::vector<Material>& materials,
                       double resolution)
    : resolution_(resolution) {
  if (points.size() != materials.size()) throw Error("robot: points and materials differ in count");
  if (points.empty()) throw Error("robot: the robot has no points");
  // distinct materials in order of first appearance
  std::vector<Material> distinct;
  std::vector<std::size_t> group_of(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Material& m = materials[i];
    if (!(m.deformability >= 0.0 && m.deformability <= 1.0))
      throw Error(format_error("robot", "deformability", "must be in [0,1], got " + std::to_string(m.deformability)));
    if (m.sensitivity < 0.0) throw Error(format_error("robot", "sensitivity", "must be >= 0"));
    auto it = std::find(distinct.begin(), distinct.end(), m);
    group_of[i] = std::size_t(it - distinct.begin());
    if (it == distinct.end()) distinct.push_back(m);
  }
  x_.reserve(points.size());
  y_.reserve(points.size());
  z_.reserve(points.size());
  for (std::size_t g = 0; g < distinct.size(); ++g) {
    Group grp;
    grp.material = distinct[g];
    grp.begin = x_.size();
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (group_of[i] != g) continue;
      x_.push_back(float(points[i].x()));
      y_.push_back(float(points[i].y()));
      z_.push_back(float(points[i].z()));
      radius_ = std::max(radius_, points[i].norm());
    }
    grp.end = x_.size();
    groups_.push_back(grp);
  }
}

const Material& RobotModel::material_of(std::size_t i) const {
  for (const Group& g : groups_)
    if (i >= g.begin && i < g.end) return g.material;
  throw Error("robot: point index out of range");
}

}  // namespace pliant::core
