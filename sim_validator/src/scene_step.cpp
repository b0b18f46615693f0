// scene_step.cpp — towing the robot: placing it, one Bullet step with the kinematic body moved, the
// anchors snapped to the core, tearing, and the divergence guard.
#include <cmath>

#include "scene.h"
#include "settings_table.h"

namespace pliant::sim_validator::detail {

void Scene::place_robot(const Eigen::Isometry3d& pose) {
  const btTransform t = bt(pose * robot_offset_);
  robot_body_->setWorldTransform(t);
  robot_body_->setInterpolationWorldTransform(t);
  robot_body_->setInterpolationLinearVelocity(btVector3(0, 0, 0));
  robot_body_->setInterpolationAngularVelocity(btVector3(0, 0, 0));
  robot_body_->setLinearVelocity(btVector3(0, 0, 0));
  robot_body_->setAngularVelocity(btVector3(0, 0, 0));
  pose_ = pose;
  if (robot_soft_) {
    btSoftBody* b = robot_soft_->body;
    for (int i = 0; i < b->m_nodes.size(); ++i) {
      const Eigen::Vector3d x = pose * robot_soft_->mesh.nodes[std::size_t(i)];
      b->m_nodes[i].m_x = bt(x);
      b->m_nodes[i].m_q = bt(x);
      b->m_nodes[i].m_v = btVector3(0, 0, 0);
    }
    b->updateBounds();
  }
}

bool Scene::step(const Eigen::Isometry3d& pose, std::string& why) {
  robot_body_->setWorldTransform(bt(pose * robot_offset_));
  pose_ = pose;
  bullet_.step(cfg_.time_step);
  if (velocity_decay_ < 1.0) relax();
  snap_anchors();
  if (cfg_.tearing && bullet_.fem()) tear();
  return check(why);
}

/// Dynamic relaxation: free node velocities decay by velocity_decay_ per step — for the environment
/// relative to the world, for the robot relative to the rigid motion of its core (towing is not damped).
void Scene::relax() {
  const btVector3 lin = robot_body_->getLinearVelocity(), ang = robot_body_->getAngularVelocity();
  const btVector3 origin = robot_body_->getWorldTransform().getOrigin();
  const btScalar f = btScalar(velocity_decay_);
  for (const auto& sp : bullet_.soft())
    for (int i = 0; i < sp->body->m_nodes.size(); ++i) {
      btSoftBody::Node& n = sp->body->m_nodes[i];
      if (!(n.m_im > 0)) continue;
      const btVector3 carried = sp->robot ? lin + ang.cross(n.m_x - origin) : btVector3(0, 0, 0);
      n.m_v = carried + (n.m_v - carried) * f;
    }
}

/// Anchored nodes follow the core exactly (removes drift of the velocity-level anchor).
void Scene::snap_anchors() {
  if (!robot_soft_) return;
  btSoftBody* b = robot_soft_->body;
  for (const auto& [n, local] : anchor_local_) b->m_nodes[n].m_x = bt(Eigen::Vector3d(pose_ * local));
}

bool Scene::check(std::string& why) const {
  for (const auto& sp : bullet_.soft()) {
    const SoftBody& s = *sp;
    for (int i = 0; i < s.body->m_nodes.size(); ++i) {
      const btSoftBody::Node& n = s.body->m_nodes[i];
      const Eigen::Vector3d x = ei(n.m_x);
      const double v = n.m_v.length();
      const char* who = s.robot ? "robot" : "environment";
      if (!x.allFinite() || !std::isfinite(v)) {
        why = std::string("non-finite position or velocity of ") + who + " node " + std::to_string(i);
        return false;
      }
      if (v > cfg_.divergence_speed) {
        why = std::string(who) + " node " + std::to_string(i) + " moves at " + shortest(v) + " m/s (divergence_speed " +
              shortest(cfg_.divergence_speed) + ")";
        return false;
      }
      if ((x.array() < bounds_min_.array()).any() || (x.array() > bounds_max_.array()).any()) {
        why = std::string(who) + " node " + std::to_string(i) + " left the grid by more than divergence_distance";
        return false;
      }
    }
  }
  return true;
}

}  // namespace pliant::sim_validator::detail
