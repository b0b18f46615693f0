// measures.cpp — what a replay measures: tetrahedral volume loss (elastic: Σ max(0, V₀ − V) over
// intact tets; torn: the rest volume of torn tets), inverted tets, penetration depth, node speeds and
// the residual after settling.
#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>

#include <algorithm>
#include <limits>

#include "scene.h"

namespace pliant::sim_validator::detail {

namespace {

struct VolumeStats {
  double lost = 0.0;  ///< elastic + torn
  double torn = 0.0;
  std::size_t torn_tets = 0;
  std::size_t inverted = 0;  ///< intact tets with non-positive volume
};

VolumeStats volume_stats(const SoftBody& s) {
  const std::vector<Eigen::Vector3d> x = positions(s.body);
  VolumeStats v;
  for (std::size_t t = 0; t < s.mesh.tets.size(); ++t) {
    if (s.torn[t]) continue;
    const double vol = tet_volume(s.mesh, t, x);
    v.lost += std::max(0.0, s.rest_volume[t] - vol);
    v.inverted += vol <= 0.0 ? 1 : 0;
  }
  v.torn = s.torn_volume;
  v.torn_tets = s.torn_tets;
  v.lost += v.torn;
  return v;
}

/// Deepest node of `a` inside an intact tet of `b`: distance to b's nearest surface node.
double soft_depth(const SoftBody& a, const SoftBody& b) {
  const auto xa = positions(a.body);
  const auto xb = positions(b.body);
  Eigen::AlignedBox3d bb;
  for (const auto& p : xb) bb.extend(p);
  std::vector<Eigen::Vector3d> inside;
  for (std::size_t i = 0; i < xa.size(); ++i) {
    if (!bb.contains(xa[i]) || a.alive_tets[i] == 0) continue;
    for (std::size_t t = 0; t < b.mesh.tets.size(); ++t) {
      if (b.torn[t]) continue;
      const auto& q = b.mesh.tets[t];
      const Eigen::Vector3d& p0 = xb[std::size_t(q[0])];
      Eigen::Matrix3d m;
      m.col(0) = xb[std::size_t(q[1])] - p0;
      m.col(1) = xb[std::size_t(q[2])] - p0;
      m.col(2) = xb[std::size_t(q[3])] - p0;
      if (std::abs(m.determinant()) < 1e-18) continue;
      const Eigen::Vector3d l = m.inverse() * (xa[i] - p0);
      if (l.minCoeff() > 1e-6 && l.sum() < 1.0 - 1e-6) {
        inside.push_back(xa[i]);
        break;
      }
    }
  }
  double depth = 0.0;
  for (const auto& p : inside) {
    double d = std::numeric_limits<double>::infinity();
    for (int n : b.surface_nodes) d = std::min(d, (xb[std::size_t(n)] - p).norm());
    depth = std::max(depth, d);
  }
  return depth;
}

}  // namespace

double Scene::max_node_speed() const {
  double v = 0.0;
  for (const auto& s : bullet_.soft())
    for (int i = 0; i < s->body->m_nodes.size(); ++i)
      if (s->body->m_nodes[i].m_im > 0 && !s->body->m_nodes[i].m_battach)  // anchored nodes follow the core
        v = std::max(v, double(s->body->m_nodes[i].m_v.length()));
  return v;
}

double Scene::rest_volume() const {
  double v = 0.0;
  for (const auto& s : bullet_.soft()) v += s->total_rest_volume;
  return v;
}

double Scene::torn_volume() const {
  double v = 0.0;
  for (const auto& s : bullet_.soft()) v += s->torn_volume;
  return v;
}

double Scene::volume_lost() const {
  double v = 0.0;
  for (const auto& sp : bullet_.soft()) v += volume_stats(*sp).lost;
  return v;
}

void Scene::measure(WaypointMeasure& m) const {
  if (robot_soft_) {
    const VolumeStats r = volume_stats(*robot_soft_);
    m.robot_volume_lost_m3 = r.lost;
    m.robot_volume_lost_ratio = r.lost / robot_soft_->total_rest_volume;
    m.robot_volume_torn_m3 = r.torn;
    m.robot_torn_tets = r.torn_tets;
    m.robot_inverted_tets = r.inverted;
  }
  for (const auto& sp : bullet_.soft()) {
    if (sp->robot) continue;
    const VolumeStats e = volume_stats(*sp);
    m.env_volume_lost_m3 += e.lost;
    m.env_volume_torn_m3 += e.torn;
    m.env_torn_tets += e.torn_tets;
    m.env_inverted_tets += e.inverted;
    m.env_volume_lost_by_material[sp->material] += e.lost;
  }
  m.env_volume_lost_ratio = env_rest_volume_ > 0.0 ? m.env_volume_lost_m3 / env_rest_volume_ : 0.0;
  m.penetration_m = penetration();
}

void Scene::residual(ResidualMeasure& r) const {
  WaypointMeasure m;
  measure(m);
  r.robot_volume_lost_m3 = m.robot_volume_lost_m3;
  r.robot_volume_lost_ratio = m.robot_volume_lost_ratio;
  r.env_volume_lost_m3 = m.env_volume_lost_m3;
  r.env_volume_lost_ratio = m.env_volume_lost_ratio;
  r.robot_volume_torn_m3 = m.robot_volume_torn_m3;
  r.env_volume_torn_m3 = m.env_volume_torn_m3;
  r.robot_inverted_tets = m.robot_inverted_tets;
  r.env_inverted_tets = m.env_inverted_tets;
  if (robot_soft_) {
    const Eigen::Isometry3d inv = pose_.inverse();
    const auto x = positions(robot_soft_->body);
    for (std::size_t i = 0; i < x.size(); ++i)
      if (robot_soft_->alive_tets[i] > 0)
        r.robot_max_displacement_m =
            std::max(r.robot_max_displacement_m, (inv * x[i] - robot_soft_->mesh.nodes[i]).norm());
  }
  for (const auto& sp : bullet_.soft()) {
    if (sp->robot) continue;
    const auto x = positions(sp->body);
    for (std::size_t i = 0; i < x.size(); ++i)
      if (sp->alive_tets[i] > 0)
        r.env_max_displacement_m = std::max(r.env_max_displacement_m, (x[i] - sp->rest_world[i]).norm());
  }
}

/// Deepest free, intact soft node inside a rigid shape, or inside the other soft body (robot vs env).
/// Rigid shapes are measured as simulated (inset by the contact margin when rigid_inset is on).
double Scene::penetration() const {
  double depth = 0.0;
  const auto rigid_depth = [&](const Eigen::Vector3d& p, const btCollisionShape* shape, const btTransform& t) {
    if (!shape->isConvex()) return 0.0;
    btGjkEpaSolver2::sResults r;
    const btScalar d = btGjkEpaSolver2::SignedDistance(bt(p), 0, static_cast<const btConvexShape*>(shape), t, r);
    return d < 0 ? -double(d) : 0.0;
  };
  for (const auto& sp : bullet_.soft()) {
    const SoftBody& s = *sp;
    for (int i = 0; i < s.body->m_nodes.size(); ++i) {
      if (s.pinned[std::size_t(i)] || s.alive_tets[std::size_t(i)] == 0) continue;
      const Eigen::Vector3d p = ei(s.body->m_nodes[i].m_x);
      for (const auto& [shape, t] : rigid_shapes_) depth = std::max(depth, rigid_depth(p, shape, t));
      if (!s.robot && robot_rigid_shape_)
        depth = std::max(depth, rigid_depth(p, robot_rigid_shape_, robot_body_->getWorldTransform()));
    }
  }
  if (robot_soft_) {
    for (const auto& sp : bullet_.soft()) {
      if (sp->robot) continue;
      depth = std::max(depth, soft_depth(*robot_soft_, *sp));
      depth = std::max(depth, soft_depth(*sp, *robot_soft_));
    }
  }
  return depth;
}

}  // namespace pliant::sim_validator::detail
