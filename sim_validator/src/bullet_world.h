// bullet_world.h — ownership of every Bullet object of one replay. BulletWorld creates the dynamics
// world (FEM or classic), owns shapes, rigid bodies, soft bodies and their forces, and destroys them in
// reverse order. SoftBody is our bookkeeping beside each btSoftBody (rest mesh, pins, tearing state).
// Internal to the library: this is the only header that includes Bullet.
#pragma once

#include <BulletSoftBody/btDeformableBodySolver.h>
#include <BulletSoftBody/btDeformableLagrangianForce.h>
#include <BulletSoftBody/btDeformableMultiBodyConstraintSolver.h>
#include <BulletSoftBody/btDeformableMultiBodyDynamicsWorld.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "pliant/sim_validator/replay.h"
#include "pliant/sim_validator/tet_mesh.h"

namespace pliant::sim_validator::detail {

inline btVector3 bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d ei(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
inline btTransform bt(const Eigen::Isometry3d& iso) {
  const Eigen::Quaterniond q(iso.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(Eigen::Vector3d(iso.translation())));
}

/// Our bookkeeping beside one btSoftBody (same node and tet order).
struct SoftBody {
  btSoftBody* body = nullptr;       ///< owned by BulletWorld
  TetMesh mesh;                     ///< rest nodes: world frame (env) or robot frame (robot)
  std::vector<double> rest_volume;  ///< per tet
  double total_rest_volume = 0.0;
  std::vector<Eigen::Vector3d> rest_world;  ///< rest positions in the world at the start
  std::vector<char> pinned;                 ///< node fixed (mass 0) from the start
  std::vector<int> surface_nodes;           ///< nodes on boundary faces
  bool robot = false;
  std::string material;  ///< environment material name (empty for the robot)
  // tearing (tearing.cpp)
  std::vector<Eigen::Matrix3d> dm_inv;  ///< per tet: inverse of the rest edge matrix
  std::vector<char> torn;               ///< per tet: left the mesh
  std::vector<int> alive_tets;          ///< per node: intact incident tets
  double torn_volume = 0.0;             ///< rest volume of the torn tets
  std::size_t torn_tets = 0;
};

/// Node positions of a soft body.
std::vector<Eigen::Vector3d> positions(const btSoftBody* b);

/// Every Bullet object of one replay. Not copyable; destroyed in reverse order of creation.
class BulletWorld {
 public:
  BulletWorld(const ReplayConfig& cfg, double voxel, double density);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  bool fem() const { return fem_ != nullptr; }
  btCollisionShape* own(std::unique_ptr<btCollisionShape> shape);
  void own(std::unique_ptr<btTriangleMesh> mesh);
  /// A static (mass 0) or kinematic rigid body.
  btRigidBody* add_rigid(btCollisionShape* shape, const btTransform& t, bool kinematic, int group, int mask);
  /// A soft body of `mesh` (rest shape) placed at `world_nodes`; nodes with pinned[i] get mass 0.
  SoftBody& add_soft(TetMesh mesh, const std::vector<Eigen::Vector3d>& world_nodes, const std::vector<char>& pinned,
                     bool robot, const std::string& material, int group, int mask);
  void step(double dt) { dyn_->stepSimulation(btScalar(dt), 0, btScalar(dt)); }
  void collect_garbage();
  const std::vector<std::unique_ptr<SoftBody>>& soft() const { return soft_; }

 private:
  const ReplayConfig& cfg_;
  double voxel_ = 0.0;
  double density_ = 0.0;
  std::unique_ptr<btSoftBodyRigidBodyCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btDbvtBroadphase> broadphase_;
  std::unique_ptr<btDeformableBodySolver> fem_solver_;
  std::unique_ptr<btConstraintSolver> constraint_solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> dyn_;
  btDeformableMultiBodyDynamicsWorld* fem_ = nullptr;
  btSoftRigidDynamicsWorld* classic_ = nullptr;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btTriangleMesh>> triangle_meshes_;
  std::vector<std::unique_ptr<btRigidBody>> rigid_;
  std::vector<std::unique_ptr<btDeformableLagrangianForce>> forces_;
  std::vector<std::unique_ptr<SoftBody>> soft_;
};

/// Bullet's soft-soft contact shuffle uses a file-static seed; reset it before every replay.
void reset_bullet_seed();

}  // namespace pliant::sim_validator::detail
