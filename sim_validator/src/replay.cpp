// replay.cpp — the Bullet side of the validator: builds the scene from a pliant world, tows the robot
// along the trajectory in fixed steps and measures tetrahedral volume loss (see replay.h).
// Bullet is compiled in double precision here (bullet-float64); no Bullet type leaves this file.
#include "pliant/sim_validator/replay.h"

#include <BulletCollision/NarrowPhaseCollision/btGjkEpa2.h>
#include <BulletSoftBody/btDeformableBodySolver.h>
#include <BulletSoftBody/btDeformableGravityForce.h>
#include <BulletSoftBody/btDeformableMultiBodyConstraintSolver.h>
#include <BulletSoftBody/btDeformableMultiBodyDynamicsWorld.h>
#include <BulletSoftBody/btDeformableNeoHookeanForce.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <unordered_map>

#include "pliant/core/error.h"
#include "pliant/core/mesh_io.h"
#include "pliant/core/text.h"
#include "pliant/core/voxelize.h"
#include "pliant/sim_validator/tet_mesh.h"

namespace pliant::sim_validator {

namespace {
/// btDeformableBodySolver with its Krylov solver limits exposed (they are protected in Bullet).
class TunedDeformableSolver : public btDeformableBodySolver {
 public:
  void set_krylov(int max_iterations) {
    m_cg.m_maxIterations = max_iterations;
    m_cr.m_maxIterations = max_iterations;
  }
};
}  // namespace

namespace {

using core::Error;
using core::format_error;

// Collision groups: the robot's soft body never collides with its own core.
constexpr int kGroupEnv = 1 << 6;
constexpr int kGroupRobot = 1 << 7;
constexpr int kGroupCore = 1 << 8;
constexpr int kAll = -1;

btVector3 bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ei(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btTransform bt(const Eigen::Isometry3d& iso) {
  const Eigen::Quaterniond q(iso.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(Eigen::Vector3d(iso.translation())));
}

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

/// A mesh is convex when every vertex lies on one side of every face plane.
bool mesh_is_convex(const core::TriangleMesh& m) {
  const double scale = m.bounds().diagonal().norm();
  const double tol = 1e-6 * scale;
  if (double(m.faces.size()) * double(m.vertices.size()) > 4e7) return false;
  for (const auto& f : m.faces) {
    const Eigen::Vector3d& a = m.vertices[std::size_t(f[0])];
    const Eigen::Vector3d n = (m.vertices[std::size_t(f[1])] - a).cross(m.vertices[std::size_t(f[2])] - a);
    const double len = n.norm();
    if (!(len > 0.0)) continue;
    bool pos = false, neg = false;
    for (const auto& v : m.vertices) {
      const double d = n.dot(v - a) / len;
      pos |= d > tol;
      neg |= d < -tol;
      if (pos && neg) return false;
    }
  }
  return true;
}

/// Greedy merge of the set voxels of `mask` into axis-aligned boxes [lo, hi) (voxel corners): grow
/// along x, then y, then z while every voxel is set and unclaimed.
std::vector<std::pair<Eigen::Vector3i, Eigen::Vector3i>> greedy_boxes(const std::vector<std::uint8_t>& mask,
                                                                      const core::GridSpec& spec) {
  std::vector<std::uint8_t> used(mask.size(), 0);
  std::vector<std::pair<Eigen::Vector3i, Eigen::Vector3i>> boxes;
  const auto free_set = [&](int i, int j, int k) {
    if (!spec.contains_index({i, j, k})) return false;
    const std::size_t v = spec.linear({i, j, k});
    return mask[v] && !used[v];
  };
  for (int k = 0; k < spec.dims.z(); ++k)
    for (int j = 0; j < spec.dims.y(); ++j)
      for (int i = 0; i < spec.dims.x(); ++i) {
        if (!free_set(i, j, k)) continue;
        int x1 = i + 1;
        while (free_set(x1, j, k)) ++x1;
        int y1 = j + 1;
        for (bool ok = true; ok;) {
          for (int x = i; x < x1 && ok; ++x) ok = free_set(x, y1, k);
          if (ok) ++y1;
        }
        int z1 = k + 1;
        for (bool ok = true; ok;) {
          for (int y = j; y < y1 && ok; ++y)
            for (int x = i; x < x1 && ok; ++x) ok = free_set(x, y, z1);
          if (ok) ++z1;
        }
        for (int z = k; z < z1; ++z)
          for (int y = j; y < y1; ++y)
            for (int x = i; x < x1; ++x) used[spec.linear({x, y, z})] = 1;
        boxes.push_back({Eigen::Vector3i(i, j, k), Eigen::Vector3i(x1, y1, z1)});
      }
  return boxes;
}

/// Soft body bookkeeping: Bullet body plus our own tet mesh (same node order) and rest measures.
struct SoftInfo {
  btSoftBody* body = nullptr;
  TetMesh mesh;                     ///< rest nodes: world frame (env) or robot frame (robot)
  std::vector<double> rest_volume;  ///< per tet
  double total_rest_volume = 0.0;
  std::vector<Eigen::Vector3d> rest_world;  ///< env: rest positions in the world
  std::vector<char> pinned;                 ///< env: node fixed (mass 0)
  std::vector<int> surface_nodes;           ///< nodes on boundary faces
  bool robot = false;
};

struct VolumeStats {
  double lost = 0.0;
  std::size_t inverted = 0;
};

VolumeStats volume_stats(const SoftInfo& s, const std::vector<Eigen::Vector3d>& x) {
  VolumeStats v;
  for (std::size_t t = 0; t < s.mesh.tets.size(); ++t) {
    const double vol = tet_volume(s.mesh, t, x);
    v.lost += std::max(0.0, s.rest_volume[t] - vol);
    v.inverted += vol <= 0.0 ? 1 : 0;
  }
  return v;
}

std::vector<Eigen::Vector3d> positions(const btSoftBody* b) {
  std::vector<Eigen::Vector3d> x(std::size_t(b->m_nodes.size()));
  for (int i = 0; i < b->m_nodes.size(); ++i) x[std::size_t(i)] = ei(b->m_nodes[i].m_x);
  return x;
}

/// Boundary faces of a tet mesh (faces used by exactly one tet), oriented outward.
std::vector<std::array<int, 3>> boundary_faces(const TetMesh& m) {
  std::map<std::array<int, 3>, std::pair<std::array<int, 3>, int>> faces;
  for (const auto& t : m.tets) {
    // outward faces of a positively oriented tet (0,1,2,3)
    const std::array<std::array<int, 3>, 4> fs = {
        {{t[0], t[2], t[1]}, {t[0], t[1], t[3]}, {t[1], t[2], t[3]}, {t[0], t[3], t[2]}}};
    for (const auto& f : fs) {
      std::array<int, 3> key = f;
      std::sort(key.begin(), key.end());
      auto it = faces.find(key);
      if (it == faces.end())
        faces.emplace(key, std::make_pair(f, 1));
      else
        ++it->second.second;
    }
  }
  std::vector<std::array<int, 3>> out;
  for (const auto& [key, val] : faces)
    if (val.second == 1) out.push_back(val.first);
  return out;
}

/// Piecewise-constant-velocity tow schedule: each segment takes a whole number of frames.
struct Schedule {
  std::vector<std::size_t> end_step;  ///< step index at which waypoint i+1 is reached
  std::size_t total = 0;
  std::vector<core::Pose> poses;
  std::vector<double> ds;  ///< |Δp| + r·Δθ per segment (for the integrals)

  Eigen::Isometry3d at(std::size_t step) const {
    if (poses.size() == 1 || step >= total) return poses.back().isometry();
    // segment containing step: first with end_step > step
    const std::size_t seg = std::size_t(std::upper_bound(end_step.begin(), end_step.end(), step) - end_step.begin());
    const std::size_t begin = seg == 0 ? 0 : end_step[seg - 1];
    const std::size_t n = end_step[seg] - begin;
    const double u = n == 0 ? 1.0 : double(step - begin) / double(n);
    const core::Pose& a = poses[seg];
    const core::Pose& b = poses[seg + 1];
    Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
    iso.linear() = a.orientation.normalized().slerp(u, b.orientation.normalized()).toRotationMatrix();
    iso.translation() = a.position + u * (b.position - a.position);
    return iso;
  }
};

Schedule make_schedule(const std::vector<core::Waypoint>& wps, const ReplayConfig& c, double radius) {
  Schedule s;
  for (const auto& w : wps) s.poses.push_back(w.pose);
  const double frame = c.time_step * c.substeps;
  const double omega = c.angular_speed > 0.0 ? c.angular_speed : c.speed / radius;
  std::size_t step = 0;
  for (std::size_t i = 0; i + 1 < wps.size(); ++i) {
    const double len = (wps[i + 1].pose.position - wps[i].pose.position).norm();
    const double ang = wps[i].pose.orientation.normalized().angularDistance(wps[i + 1].pose.orientation.normalized());
    const double duration = std::max(len / c.speed, ang / omega);
    const double frames = std::ceil(duration / frame - 1e-9);
    if (frames * frame > c.max_sim_time)
      throw Error(format_error("trajectory", "waypoints",
                               "towing takes longer than max_sim_time = " + num(c.max_sim_time) + " s"));
    step += std::size_t(frames) * std::size_t(c.substeps);
    s.end_step.push_back(step);
    s.ds.push_back(len + radius * ang);
  }
  s.total = step;
  if (double(s.total) * c.time_step > c.max_sim_time)
    throw Error(format_error("trajectory", "waypoints",
                             "towing takes " + num(double(s.total) * c.time_step) +
                                 " s, more than max_sim_time = " + num(c.max_sim_time) + " s"));
  return s;
}

/// Owns every Bullet object of one replay; destroyed in reverse order of creation.
class Scene {
 public:
  Scene(const core::World& world, const ReplayConfig& cfg, ReplayResult& info) : world_(world), cfg_(cfg) {
    res_ = world.grid->spec().resolution;
    density_ = cfg.density;
    if (density_ <= 0.0) {
      const double e = cfg.young_modulus, nu = cfg.poisson_ratio;
      const double p_modulus = e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));  // λ + 2μ
      density_ = p_modulus * (cfg.time_step / res_) * (cfg.time_step / res_);
    }
    info.density = density_;
    soft_.reserve(world.config.environment.size() + 1);  // SoftInfo addresses stay valid
    build_world();
    build_environment(info);
    build_robot(info);
  }

  ~Scene() {
    if (fem_) {
      for (auto& s : soft_) fem_->removeSoftBodyForce(s.body);
      for (auto& s : soft_) fem_->removeSoftBody(s.body);
    } else if (classic_) {
      for (auto& s : soft_) classic_->removeSoftBody(s.body);
    }
    for (auto& s : soft_) delete s.body;
    for (auto& b : rigid_) {
      dyn_->removeRigidBody(b.get());
    }
    rigid_.clear();
    forces_.clear();
    dyn_.reset();
    fem_solver_.reset();
    constraint_solver_.reset();
    broadphase_.reset();
    dispatcher_.reset();
    collision_config_.reset();
    shapes_.clear();
    triangle_meshes_.clear();
  }

  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  /// Place the robot at `pose` for the end of the next step (kinematic bodies get their velocity
  /// from the move), then step once. Returns false when the state diverged.
  bool step(const Eigen::Isometry3d& pose, std::string& why) {
    move_robot(pose);
    dyn_->stepSimulation(btScalar(cfg_.time_step), 0, btScalar(cfg_.time_step));
    snap_anchors();
    return check(why);
  }

  /// Initial placement: no velocity.
  void place_robot(const Eigen::Isometry3d& pose) {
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

  void collect_garbage() {
    if (fem_)
      fem_->getWorldInfo().m_sparsesdf.GarbageCollect();
    else
      classic_->getWorldInfo().m_sparsesdf.GarbageCollect();
  }

  /// Largest speed of any free node.
  double max_node_speed() const {
    double v = 0.0;
    for (const auto& s : soft_)
      for (int i = 0; i < s.body->m_nodes.size(); ++i)
        if (s.body->m_nodes[i].m_im > 0) v = std::max(v, double(s.body->m_nodes[i].m_v.length()));
    return v;
  }

  void measure(WaypointMeasure& m) const {
    if (robot_soft_) {
      const VolumeStats r = volume_stats(*robot_soft_, positions(robot_soft_->body));
      m.robot_volume_lost_m3 = r.lost;
      m.robot_volume_lost_ratio = r.lost / robot_soft_->total_rest_volume;
      m.robot_inverted_tets = r.inverted;
    }
    double lost = 0.0;
    std::size_t inv = 0;
    for (const auto& s : soft_) {
      if (s.robot) continue;
      const VolumeStats e = volume_stats(s, positions(s.body));
      lost += e.lost;
      inv += e.inverted;
    }
    m.env_volume_lost_m3 = lost;
    m.env_volume_lost_ratio = env_rest_volume_ > 0.0 ? lost / env_rest_volume_ : 0.0;
    m.env_inverted_tets = inv;
    m.penetration_m = penetration();
  }

  void residual(ResidualMeasure& r) const {
    WaypointMeasure m;
    measure(m);
    r.robot_volume_lost_m3 = m.robot_volume_lost_m3;
    r.robot_volume_lost_ratio = m.robot_volume_lost_ratio;
    r.env_volume_lost_m3 = m.env_volume_lost_m3;
    r.env_volume_lost_ratio = m.env_volume_lost_ratio;
    r.robot_inverted_tets = m.robot_inverted_tets;
    r.env_inverted_tets = m.env_inverted_tets;
    if (robot_soft_) {
      const Eigen::Isometry3d inv = pose_.inverse();
      const auto x = positions(robot_soft_->body);
      for (std::size_t i = 0; i < x.size(); ++i)
        r.robot_max_displacement_m =
            std::max(r.robot_max_displacement_m, (inv * x[i] - robot_soft_->mesh.nodes[i]).norm());
    }
    for (const auto& s : soft_) {
      if (s.robot) continue;
      const auto x = positions(s.body);
      for (std::size_t i = 0; i < x.size(); ++i)
        r.env_max_displacement_m = std::max(r.env_max_displacement_m, (x[i] - s.rest_world[i]).norm());
    }
  }

 private:
  void build_world() {
    collision_config_ = std::make_unique<btSoftBodyRigidBodyCollisionConfiguration>();
    dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
    broadphase_ = std::make_unique<btDbvtBroadphase>();
    const btVector3 g(0, 0, btScalar(-cfg_.gravity));
    if (cfg_.world == WorldKind::Fem) {
      auto solver = std::make_unique<TunedDeformableSolver>();
      solver->set_krylov(cfg_.solver_iterations);
      fem_solver_ = std::move(solver);
      auto sol = std::make_unique<btDeformableMultiBodyConstraintSolver>();
      sol->setDeformableSolver(fem_solver_.get());
      auto w = std::make_unique<btDeformableMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), sol.get(),
                                                                    collision_config_.get(), fem_solver_.get());
      constraint_solver_ = std::move(sol);
      w->setGravity(g);
      w->getWorldInfo().m_gravity = g;
      w->getWorldInfo().m_sparsesdf.setDefaultVoxelsz(btScalar(res_));
      w->getWorldInfo().m_sparsesdf.Reset();
      w->setImplicit(cfg_.implicit);
      w->setLineSearch(false);
      fem_ = w.get();
      dyn_ = std::move(w);
    } else {
      constraint_solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
      auto w = std::make_unique<btSoftRigidDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                          constraint_solver_.get(), collision_config_.get());
      w->setGravity(g);
      btSoftBodyWorldInfo& wi = w->getWorldInfo();
      wi.m_gravity = g;
      wi.air_density = 0;
      wi.water_density = 0;
      wi.m_dispatcher = dispatcher_.get();
      wi.m_broadphase = broadphase_.get();
      wi.m_sparsesdf.Initialize();
      wi.m_sparsesdf.setDefaultVoxelsz(btScalar(res_));
      wi.m_sparsesdf.Reset();
      classic_ = w.get();
      dyn_ = std::move(w);
    }
  }

  btCollisionShape* make_shape(const core::Shape& s) {
    const btScalar m = btScalar(std::min(1e-4, 0.01 * res_));
    std::unique_ptr<btCollisionShape> shape;
    switch (s.kind) {
      case core::Shape::Kind::Box:
        shape = std::make_unique<btBoxShape>(bt(Eigen::Vector3d(0.5 * s.size)));
        shape->setMargin(m);
        break;
      case core::Shape::Kind::Sphere:
        shape = std::make_unique<btSphereShape>(btScalar(s.radius));
        break;
      case core::Shape::Kind::Cylinder:
        shape = std::make_unique<btCylinderShapeZ>(
            btVector3(btScalar(s.radius), btScalar(s.radius), btScalar(0.5 * s.height)));
        shape->setMargin(m);
        break;
      case core::Shape::Kind::Mesh: {
        if (mesh_is_convex(*s.mesh)) {
          auto hull = std::make_unique<btConvexHullShape>();
          for (const auto& v : s.mesh->vertices) hull->addPoint(bt(v), false);
          hull->recalcLocalAabb();
          hull->setMargin(m);
          shape = std::move(hull);
        } else {
          auto tm = std::make_unique<btTriangleMesh>(true, false);
          for (const auto& f : s.mesh->faces)
            tm->addTriangle(bt(s.mesh->vertices[std::size_t(f[0])]), bt(s.mesh->vertices[std::size_t(f[1])]),
                            bt(s.mesh->vertices[std::size_t(f[2])]), false);
          shape = std::make_unique<btBvhTriangleMeshShape>(tm.get(), true);
          shape->setMargin(m);
          triangle_meshes_.push_back(std::move(tm));
        }
        break;
      }
    }
    shapes_.push_back(std::move(shape));
    return shapes_.back().get();
  }

  btRigidBody* add_rigid(btCollisionShape* shape, const btTransform& t, bool kinematic, int group, int mask) {
    btRigidBody::btRigidBodyConstructionInfo ci(0, nullptr, shape, btVector3(0, 0, 0));
    ci.m_startWorldTransform = t;
    ci.m_friction = btScalar(cfg_.friction);
    auto body = std::make_unique<btRigidBody>(ci);
    body->setWorldTransform(t);
    body->setInterpolationWorldTransform(t);
    if (kinematic) {
      body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      body->setActivationState(DISABLE_DEACTIVATION);
    }
    dyn_->addRigidBody(body.get(), group, mask);
    rigid_.push_back(std::move(body));
    return rigid_.back().get();
  }

  SoftInfo& add_soft(TetMesh mesh, const std::vector<Eigen::Vector3d>& world_nodes, const std::vector<char>& pinned,
                     bool robot, int group, int mask) {
    SoftInfo s;
    s.robot = robot;
    s.mesh = std::move(mesh);
    s.pinned = pinned;
    btSoftBodyWorldInfo& wi = fem_ ? fem_->getWorldInfo() : classic_->getWorldInfo();
    std::vector<btVector3> x(world_nodes.size());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = bt(world_nodes[i]);
    std::vector<btScalar> mass(x.size(), 0);
    // lumped masses: each tet gives a quarter of its mass to each node
    for (std::size_t t = 0; t < s.mesh.tets.size(); ++t) {
      const double v = tet_volume(s.mesh, t, s.mesh.nodes);
      s.rest_volume.push_back(v);
      s.total_rest_volume += v;
      for (int n : s.mesh.tets[t]) mass[std::size_t(n)] += btScalar(0.25 * density_ * v);
    }
    auto* b = new btSoftBody(&wi, int(x.size()), x.data(), mass.data());
    std::set<std::pair<int, int>> links;
    for (const auto& t : s.mesh.tets) {
      b->appendTetra(t[0], t[1], t[2], t[3]);
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) links.insert({std::min(t[i], t[j]), std::max(t[i], t[j])});
    }
    for (const auto& l : links) b->appendLink(l.first, l.second);
    const auto faces = boundary_faces(s.mesh);
    std::vector<char> on_surface(x.size(), 0);
    for (const auto& f : faces) {
      b->appendFace(f[0], f[1], f[2]);
      for (int n : f) on_surface[std::size_t(n)] = 1;
    }
    for (std::size_t i = 0; i < on_surface.size(); ++i)
      if (on_surface[i]) s.surface_nodes.push_back(int(i));
    for (std::size_t i = 0; i < pinned.size(); ++i)
      if (pinned[i]) b->setMass(int(i), 0);
    b->getCollisionShape()->setMargin(btScalar(cfg_.margin * res_));
    b->m_cfg.kDF = btScalar(cfg_.friction);
    b->m_cfg.kKHR = 1;
    b->m_cfg.kCHR = 1;
    b->m_cfg.kSHR = 1;
    b->setSelfCollision(false);
    if (fem_) {
      b->initializeDmInverse();
      b->m_tetraScratches.resize(b->m_tetras.size());
      b->m_tetraScratchesTn.resize(b->m_tetras.size());
      b->m_cfg.collisions =
          btSoftBody::fCollision::SDF_RD | btSoftBody::fCollision::SDF_RDN | btSoftBody::fCollision::VF_DD;
      b->initializeFaceTree();
      fem_->addSoftBody(b, group, mask);
      const double e = cfg_.young_modulus, nu = cfg_.poisson_ratio;
      const double mu = e / (2.0 * (1.0 + nu));
      const double lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
      auto nh = std::make_unique<btDeformableNeoHookeanForce>(btScalar(mu), btScalar(lambda), btScalar(cfg_.damping));
      fem_->addForce(b, nh.get());
      forces_.push_back(std::move(nh));
      if (cfg_.gravity != 0.0) {
        auto gf = std::make_unique<btDeformableGravityForce>(btVector3(0, 0, btScalar(-cfg_.gravity)));
        fem_->addForce(b, gf.get());
        forces_.push_back(std::move(gf));
      }
    } else {
      // classic: links keep edge lengths; stiffness from Young's modulus relative to a soft foam
      b->m_materials[0]->m_kLST = btScalar(std::clamp(cfg_.young_modulus / 1.0e5, 0.05, 1.0));
      b->m_cfg.piterations = 4;
      b->m_cfg.kDP = btScalar(std::clamp(cfg_.damping, 0.0, 1.0));
      b->m_cfg.collisions = btSoftBody::fCollision::SDF_RS | btSoftBody::fCollision::VF_SS;
      classic_->addSoftBody(b, group, mask);
    }
    b->setActivationState(DISABLE_DEACTIVATION);
    s.body = b;
    s.rest_world = world_nodes;
    soft_.push_back(std::move(s));
    return soft_.back();
  }

  void build_environment(ReplayResult& info) {
    const core::GridSpec& spec = world_.grid->spec();
    const auto& env = world_.config.environment;
    std::vector<std::uint8_t> rigid_voxel(spec.size(), 0), taken(spec.size(), 0);
    std::vector<std::vector<std::uint8_t>> masks(env.size());
    for (std::size_t i = 0; i < env.size(); ++i) {
      masks[i] = core::voxelize_solid(world_.shapes[i], spec);
      if (env[i].material.deformability == 0.0) {
        for (std::size_t v = 0; v < spec.size(); ++v) rigid_voxel[v] |= masks[i][v];
        const core::Shape& shape = world_.shapes[i].shape;
        if (shape.kind == core::Shape::Kind::Mesh && !mesh_is_convex(*shape.mesh)) {
          // Bullet's deformable-rigid contact (btSparseSdf) only measures convex shapes, and soft
          // bodies explode against a btBvhTriangleMeshShape: a concave mesh becomes the union of
          // static boxes over its voxels (greedily merged), the very solid the planner sees.
          for (const auto& [lo, hi] : greedy_boxes(masks[i], spec)) {
            const Eigen::Vector3d a = spec.origin + lo.cast<double>() * spec.resolution;
            const Eigen::Vector3d b = spec.origin + hi.cast<double>() * spec.resolution;
            auto box = std::make_unique<btBoxShape>(bt(Eigen::Vector3d(0.5 * (b - a))));
            box->setMargin(btScalar(std::min(1e-4, 0.01 * res_)));
            shapes_.push_back(std::move(box));
            btTransform t;
            t.setIdentity();
            t.setOrigin(bt(Eigen::Vector3d(0.5 * (a + b))));
            rigid_shapes_.push_back({shapes_.back().get(), t});
            add_rigid(rigid_shapes_.back().first, rigid_shapes_.back().second, false, kGroupEnv, kAll);
            ++info.env_rigid_bodies;
          }
        } else {
          rigid_shapes_.push_back({make_shape(shape), bt(world_.shapes[i].pose)});
          add_rigid(rigid_shapes_.back().first, rigid_shapes_.back().second, false, kGroupEnv, kAll);
          ++info.env_rigid_bodies;
        }
      }
    }
    std::size_t tets = 0;
    for (std::size_t i = 0; i < env.size(); ++i) {
      if (env[i].material.deformability == 0.0) continue;
      std::vector<Eigen::Vector3i> lattice;
      for (std::size_t v = 0; v < spec.size(); ++v) {
        if (!masks[i][v] || rigid_voxel[v] || taken[v]) continue;
        taken[v] = 1;
        lattice.push_back(spec.unlinear(v));
      }
      if (lattice.empty()) continue;
      tets += lattice.size() * 6;
      if (tets > cfg_.max_tets)
        throw Error(format_error(
            world_.config.path, "environment." + env[i].name,
            "soft environment needs more than max_tets = " + std::to_string(cfg_.max_tets) + " tetrahedra"));
      TetMesh mesh = tetrahedralize_voxels(lattice, spec.resolution);
      for (auto& n : mesh.nodes) n += spec.origin;
      // pin nodes that touch a rigid voxel; else nodes on the grid boundary; else the lowest layer
      std::vector<char> pinned(mesh.nodes.size(), 0);
      std::size_t npinned = 0;
      const auto corner_of = [&](const Eigen::Vector3d& p) {
        return Eigen::Vector3i((((p - spec.origin) / spec.resolution).array().round()).cast<int>());
      };
      for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
        const Eigen::Vector3i c = corner_of(mesh.nodes[n]);
        for (int dz = -1; dz <= 0 && !pinned[n]; ++dz)
          for (int dy = -1; dy <= 0 && !pinned[n]; ++dy)
            for (int dx = -1; dx <= 0 && !pinned[n]; ++dx) {
              const Eigen::Vector3i v = c + Eigen::Vector3i(dx, dy, dz);
              if (spec.contains_index(v) && rigid_voxel[spec.linear(v)]) pinned[n] = 1;
            }
        npinned += std::size_t(pinned[n]);
      }
      if (npinned == 0) {
        for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
          const Eigen::Vector3i c = corner_of(mesh.nodes[n]);
          for (int a = 0; a < 3; ++a)
            if (c[a] == 0 || c[a] == spec.dims[a]) pinned[n] = 1;
          npinned += std::size_t(pinned[n]);
        }
      }
      if (npinned == 0) {
        double zmin = std::numeric_limits<double>::infinity();
        for (const auto& p : mesh.nodes) zmin = std::min(zmin, p.z());
        for (std::size_t n = 0; n < mesh.nodes.size(); ++n)
          if (mesh.nodes[n].z() < zmin + 0.5 * spec.resolution) pinned[n] = 1, ++npinned;
      }
      const std::vector<Eigen::Vector3d> nodes = mesh.nodes;
      SoftInfo& s = add_soft(std::move(mesh), nodes, pinned, false, kGroupEnv, kAll);
      ++info.env_soft_bodies;
      info.env_tets += s.mesh.tets.size();
      info.env_nodes += s.mesh.nodes.size();
      info.env_pinned_nodes += npinned;
      env_rest_volume_ += s.total_rest_volume;
    }
    info.env_rest_volume_m3 = env_rest_volume_;
    bounds_min_ = spec.origin - Eigen::Vector3d::Constant(cfg_.divergence_distance);
    bounds_max_ = spec.max_corner() + Eigen::Vector3d::Constant(cfg_.divergence_distance);
  }

  void build_robot(ReplayResult& info) {
    const core::RobotModel& rm = world_.robot;
    bool hard = true;
    for (const auto& g : rm.groups()) hard &= g.material.deformability == 0.0;
    info.robot_hard = hard;
    const Eigen::Isometry3d start = world_.config.start.isometry();
    if (hard) {
      const core::RobotSpec& spec = world_.config.robot;
      core::Shape shape;
      if (spec.shape.kind == "box")
        shape = core::Shape::box(spec.shape.size);
      else if (spec.shape.kind == "sphere")
        shape = core::Shape::sphere(spec.shape.radius);
      else if (spec.shape.kind == "cylinder")
        shape = core::Shape::cylinder(spec.shape.radius, spec.shape.height);
      else {
        core::MeshLoadOptions opt;
        opt.scale = spec.shape.scale;
        shape = core::Shape::from_mesh(core::load_mesh(spec.shape.mesh_resolved, opt));
      }
      robot_offset_ = Eigen::Isometry3d::Identity();
      robot_body_ = add_rigid(make_shape(shape), bt(start), true, kGroupCore, kAll);
      robot_rigid_shape_ = robot_body_->getCollisionShape();
      return;
    }
    const double res = rm.resolution();
    std::vector<Eigen::Vector3i> lattice(rm.size());
    std::vector<Eigen::Vector3i> core_voxels;
    for (std::size_t i = 0; i < rm.size(); ++i) {
      const Eigen::Vector3d p = rm.point(i) / res - Eigen::Vector3d::Constant(0.5);
      lattice[i] = Eigen::Vector3i(int(std::lround(p.x())), int(std::lround(p.y())), int(std::lround(p.z())));
      if (rm.material_of(i).deformability == 0.0) core_voxels.push_back(lattice[i]);
    }
    if (core_voxels.empty()) {
      // no rigid core: tow by the voxels nearest the body origin
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < rm.size(); ++i) best = std::min(best, rm.point(i).norm());
      for (std::size_t i = 0; i < rm.size(); ++i)
        if (rm.point(i).norm() <= best + 1e-9 * res) core_voxels.push_back(lattice[i]);
    }
    if (lattice.size() * 6 > cfg_.max_tets)
      throw Error(format_error(world_.config.path, "robot",
                               "robot needs more than max_tets = " + std::to_string(cfg_.max_tets) + " tetrahedra"));
    TetMesh mesh = tetrahedralize_voxels(lattice, res);
    Eigen::AlignedBox3d core_box;
    for (const auto& k : core_voxels) {
      core_box.extend(k.cast<double>() * res);
      core_box.extend((k + Eigen::Vector3i::Ones()).cast<double>() * res);
    }
    std::set<std::tuple<int, int, int>> core_corners;
    for (const auto& k : core_voxels)
      for (int dz = 0; dz <= 1; ++dz)
        for (int dy = 0; dy <= 1; ++dy)
          for (int dx = 0; dx <= 1; ++dx) core_corners.insert({k.x() + dx, k.y() + dy, k.z() + dz});
    std::vector<int> anchored;
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
      const Eigen::Vector3d c = mesh.nodes[n] / res;
      if (core_corners.count({int(std::lround(c.x())), int(std::lround(c.y())), int(std::lround(c.z()))}))
        anchored.push_back(int(n));
    }
    std::vector<Eigen::Vector3d> world_nodes(mesh.nodes.size());
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n) world_nodes[n] = start * mesh.nodes[n];
    SoftInfo& s = add_soft(std::move(mesh), world_nodes, {}, true, kGroupRobot, kAll & ~kGroupCore);
    robot_soft_ = &s;
    // the kinematic core: a box over the core voxels (slightly shrunk so the surface nodes are free)
    robot_offset_ = Eigen::Isometry3d::Identity();
    robot_offset_.translation() = core_box.center();
    const Eigen::Vector3d half = 0.5 * core_box.sizes() - Eigen::Vector3d::Constant(0.05 * res);
    core::Shape core_shape = core::Shape::box(2.0 * half);
    robot_body_ = add_rigid(make_shape(core_shape), bt(start * robot_offset_), true, kGroupCore, kAll & ~kGroupRobot);
    for (int n : anchored) {
      if (fem_)
        s.body->appendDeformableAnchor(n, robot_body_);
      else
        s.body->appendAnchor(n, robot_body_, true, 1);
      anchor_local_.push_back({n, s.mesh.nodes[std::size_t(n)]});
    }
    info.robot_tets = s.mesh.tets.size();
    info.robot_nodes = s.mesh.nodes.size();
    info.robot_anchored_nodes = anchored.size();
    info.robot_rest_volume_m3 = s.total_rest_volume;
  }

  void move_robot(const Eigen::Isometry3d& pose) {
    robot_body_->setWorldTransform(bt(pose * robot_offset_));
    pose_ = pose;
  }

  /// Anchored nodes follow the core exactly (removes drift of the velocity-level anchor).
  void snap_anchors() {
    if (!robot_soft_) return;
    btSoftBody* b = robot_soft_->body;
    for (const auto& [n, local] : anchor_local_) b->m_nodes[n].m_x = bt(Eigen::Vector3d(pose_ * local));
  }

  bool check(std::string& why) const {
    for (const auto& s : soft_) {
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
          why = std::string(who) + " node " + std::to_string(i) + " moves at " + num(v) + " m/s (divergence_speed " +
                num(cfg_.divergence_speed) + ")";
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

  /// Deepest free soft node inside a rigid shape, or inside the other soft body (robot vs env).
  double penetration() const {
    double depth = 0.0;
    const auto rigid_depth = [&](const Eigen::Vector3d& p, const btCollisionShape* shape, const btTransform& t) {
      if (!shape->isConvex()) return 0.0;
      btGjkEpaSolver2::sResults r;
      const btScalar d = btGjkEpaSolver2::SignedDistance(bt(p), 0, static_cast<const btConvexShape*>(shape), t, r);
      return d < 0 ? -double(d) : 0.0;
    };
    for (const auto& s : soft_) {
      for (int i = 0; i < s.body->m_nodes.size(); ++i) {
        if (!s.robot && s.pinned[std::size_t(i)]) continue;
        const Eigen::Vector3d p = ei(s.body->m_nodes[i].m_x);
        for (const auto& [shape, t] : rigid_shapes_) depth = std::max(depth, rigid_depth(p, shape, t));
        if (!s.robot && robot_rigid_shape_)
          depth = std::max(depth, rigid_depth(p, robot_rigid_shape_, robot_body_->getWorldTransform()));
      }
    }
    if (robot_soft_) {
      for (const auto& s : soft_) {
        if (s.robot) continue;
        depth = std::max(depth, soft_depth(*robot_soft_, s));
        depth = std::max(depth, soft_depth(s, *robot_soft_));
      }
    }
    return depth;
  }

  /// Deepest node of `a` inside a tet of `b`: distance to b's nearest surface node.
  static double soft_depth(const SoftInfo& a, const SoftInfo& b) {
    const auto xa = positions(a.body);
    const auto xb = positions(b.body);
    Eigen::AlignedBox3d bb;
    for (const auto& p : xb) bb.extend(p);
    std::vector<Eigen::Vector3d> inside;
    for (std::size_t i = 0; i < xa.size(); ++i) {
      if (!bb.contains(xa[i])) continue;
      for (const auto& t : b.mesh.tets) {
        const Eigen::Vector3d& p0 = xb[std::size_t(t[0])];
        Eigen::Matrix3d m;
        m.col(0) = xb[std::size_t(t[1])] - p0;
        m.col(1) = xb[std::size_t(t[2])] - p0;
        m.col(2) = xb[std::size_t(t[3])] - p0;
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

  const core::World& world_;
  const ReplayConfig& cfg_;
  double res_ = 0.0;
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
  std::vector<SoftInfo> soft_;  // reserved in the constructor: robot_soft_ stays valid
  std::vector<std::pair<btCollisionShape*, btTransform>> rigid_shapes_;
  SoftInfo* robot_soft_ = nullptr;
  btRigidBody* robot_body_ = nullptr;
  const btCollisionShape* robot_rigid_shape_ = nullptr;
  Eigen::Isometry3d robot_offset_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d pose_ = Eigen::Isometry3d::Identity();
  std::vector<std::pair<int, Eigen::Vector3d>> anchor_local_;
  double env_rest_volume_ = 0.0;
  Eigen::Vector3d bounds_min_, bounds_max_;
};

// Bullet's inline btSoftBody::applyRepulsionForce shuffles soft-soft contacts with a file-static LCG
// `seed` (btSoftBody.h) that survives from one world to the next, so a second soft-on-soft replay in
// the same process would differ from the first. Taking the function's address emits it here; the
// library's calls bind to this copy (its symbol is weak and exported), which uses this translation
// unit's `seed`, reset at the start of every replay.
constexpr unsigned long kBulletSeed = 243703;
void reset_bullet_seed() {
  static void (btSoftBody::*volatile emit)(btScalar, bool) = &btSoftBody::applyRepulsionForce;
  (void)emit;
  seed = kBulletSeed;
}

void check(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw Error(format_error("validation", field, what));
}

}  // namespace

const char* to_string(WorldKind w) { return w == WorldKind::Fem ? "fem" : "classic"; }

WorldKind world_kind_from_string(const std::string& s) {
  if (s == "fem") return WorldKind::Fem;
  if (s == "classic") return WorldKind::Classic;
  throw Error(format_error("validation", "world", "unknown world '" + s + "' (expected fem or classic)"));
}

const char* to_string(ReplayStatus s) {
  switch (s) {
    case ReplayStatus::Ok:
      return "ok";
    case ReplayStatus::Diverged:
      return "diverged";
    case ReplayStatus::Cancelled:
      return "cancelled";
  }
  return "?";
}

int bullet_version() { return btGetVersion(); }
bool bullet_double_precision() {
#ifdef BT_USE_DOUBLE_PRECISION
  return true;
#else
  return false;
#endif
}

ReplayConfig config_from_scenario(const core::ScenarioConfig& sc) {
  ReplayConfig c;
  c.world = world_kind_from_string(sc.validation.world);
  c.time_step = sc.validation.time_step;
  c.substeps = sc.validation.substeps;
  c.speed = sc.validation.speed;
  c.young_modulus = sc.validation.young_modulus;
  c.poisson_ratio = sc.validation.poisson_ratio;
  for (const auto& [key, value] : sc.validation.settings) {
    try {
      apply_setting(c, key, value);
    } catch (const Error& e) {
      throw Error(format_error(sc.path, "validation." + key, e.what()));
    }
  }
  return c;
}

void validate_config(const ReplayConfig& c) {
  const auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  check(in(c.time_step, 1e-6, 0.1), "time_step", "must be in [1e-06, 0.1] s, got " + num(c.time_step));
  check(c.substeps >= 1 && c.substeps <= 1000, "substeps", "must be in [1, 1000], got " + std::to_string(c.substeps));
  check(in(c.speed, 1e-6, 100.0), "speed", "must be in [1e-06, 100] m/s, got " + num(c.speed));
  check(in(c.young_modulus, 1e-3, 1e12), "young_modulus", "must be in [0.001, 1e12] Pa, got " + num(c.young_modulus));
  check(in(c.poisson_ratio, 0.0, 0.499), "poisson_ratio", "must be in [0, 0.499], got " + num(c.poisson_ratio));
  check(in(c.angular_speed, 0.0, 1e3), "angular_speed", "must be in [0, 1000] rad/s, got " + num(c.angular_speed));
  check(in(c.density, 0.0, 1e7), "density", "must be in [0, 1e7] kg/m^3 (0 = automatic), got " + num(c.density));
  check(in(c.damping, 0.0, 10.0), "damping", "must be in [0, 10], got " + num(c.damping));
  check(c.solver_iterations >= 1 && c.solver_iterations <= 10000, "solver_iterations",
        "must be in [1, 10000], got " + std::to_string(c.solver_iterations));
  check(in(c.friction, 0.0, 1.0), "friction", "must be in [0, 1], got " + num(c.friction));
  check(in(c.margin, 1e-3, 2.0), "margin", "must be in [0.001, 2] voxels, got " + num(c.margin));
  check(in(c.gravity, -1e3, 1e3), "gravity", "must be in [-1000, 1000] m/s^2, got " + num(c.gravity));
  check(in(c.settle_time, 0.0, 600.0), "settle_time", "must be in [0, 600] s, got " + num(c.settle_time));
  check(in(c.settle_speed, 0.0, 1e3), "settle_speed", "must be in [0, 1000] m/s, got " + num(c.settle_speed));
  check(in(c.divergence_speed, 1e-3, 1e6), "divergence_speed",
        "must be in [0.001, 1e6] m/s, got " + num(c.divergence_speed));
  check(in(c.divergence_distance, 1e-3, 1e6), "divergence_distance",
        "must be in [0.001, 1e6] m, got " + num(c.divergence_distance));
  check(in(c.max_sim_time, 1e-3, 1e6), "max_sim_time", "must be in [0.001, 1e6] s, got " + num(c.max_sim_time));
  check(c.max_tets >= 6 && c.max_tets <= 50000000, "max_tets",
        "must be in [6, 5e7], got " + std::to_string(c.max_tets));
}

namespace {
struct SettingRef {
  const char* name;
  double ReplayConfig::*d;
  int ReplayConfig::*i;
  std::size_t ReplayConfig::*z;
};
const std::vector<SettingRef>& setting_table() {
  static const std::vector<SettingRef> t = {
      {"time_step", &ReplayConfig::time_step, nullptr, nullptr},
      {"substeps", nullptr, &ReplayConfig::substeps, nullptr},
      {"solver_iterations", nullptr, &ReplayConfig::solver_iterations, nullptr},
      {"speed", &ReplayConfig::speed, nullptr, nullptr},
      {"young_modulus", &ReplayConfig::young_modulus, nullptr, nullptr},
      {"poisson_ratio", &ReplayConfig::poisson_ratio, nullptr, nullptr},
      {"angular_speed", &ReplayConfig::angular_speed, nullptr, nullptr},
      {"density", &ReplayConfig::density, nullptr, nullptr},
      {"damping", &ReplayConfig::damping, nullptr, nullptr},
      {"friction", &ReplayConfig::friction, nullptr, nullptr},
      {"margin", &ReplayConfig::margin, nullptr, nullptr},
      {"gravity", &ReplayConfig::gravity, nullptr, nullptr},
      {"settle_time", &ReplayConfig::settle_time, nullptr, nullptr},
      {"settle_speed", &ReplayConfig::settle_speed, nullptr, nullptr},
      {"divergence_speed", &ReplayConfig::divergence_speed, nullptr, nullptr},
      {"divergence_distance", &ReplayConfig::divergence_distance, nullptr, nullptr},
      {"max_sim_time", &ReplayConfig::max_sim_time, nullptr, nullptr},
      {"max_tets", nullptr, nullptr, &ReplayConfig::max_tets},
  };
  return t;
}
}  // namespace

std::vector<std::string> setting_names() {
  std::vector<std::string> n = {"world", "implicit"};
  for (const auto& s : setting_table()) n.push_back(s.name);
  return n;
}

std::vector<std::pair<std::string, std::string>> setting_values(const ReplayConfig& c) {
  std::vector<std::pair<std::string, std::string>> out = {{"world", to_string(c.world)},
                                                          {"implicit", c.implicit ? "true" : "false"}};
  for (const auto& s : setting_table())
    out.emplace_back(s.name, s.d ? std::to_string(c.*(s.d)) : s.i ? std::to_string(c.*(s.i)) : std::to_string(c.*(s.z)));
  return out;
}

void apply_setting(ReplayConfig& c, const std::string& key, const std::string& value) {
  if (key == "world") {
    c.world = world_kind_from_string(value);
    return;
  }
  if (key == "implicit") {
    if (value == "true" || value == "1")
      c.implicit = true;
    else if (value == "false" || value == "0")
      c.implicit = false;
    else
      throw Error(format_error("validation", key, "expected true or false, got '" + value + "'"));
    return;
  }
  for (const auto& s : setting_table()) {
    if (key != s.name) continue;
    if (s.d) {
      double v = 0;
      if (!core::parse_double(value, v) || !std::isfinite(v))
        throw Error(format_error("validation", key, "'" + value + "' is not a finite number"));
      c.*(s.d) = v;
    } else {
      long long v = 0;
      if (!core::parse_int(value, v) || v < 0 || v > 100000000)
        throw Error(format_error("validation", key, "'" + value + "' is not an integer in [0, 1e8]"));
      if (s.i)
        c.*(s.i) = int(v);
      else
        c.*(s.z) = std::size_t(v);
    }
    validate_config(c);
    return;
  }
  std::string known;
  for (const auto& n : setting_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error(format_error("validation", key, "unknown setting (known: " + known + ")"));
}

ReplayResult replay(const core::World& world, const core::TrajectoryFile& traj, const ReplayConfig& cfg,
                    const ProgressCallback& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  validate_config(cfg);
  if (traj.scenario_sha256 != world.scenario_sha256)
    throw Error(format_error("trajectory", "scenario.sha256",
                             "trajectory was planned for another scenario ('" + traj.scenario_name + "', sha256 " +
                                 traj.scenario_sha256.substr(0, 12) + "…) than '" + world.config.name + "' (sha256 " +
                                 world.scenario_sha256.substr(0, 12) + "…); refusing to replay"));
  if (traj.waypoints.empty()) throw Error(format_error("trajectory", "waypoints", "no waypoints to replay"));
  for (std::size_t i = 0; i < traj.waypoints.size(); ++i) {
    const core::Pose& p = traj.waypoints[i].pose;
    if (!p.position.allFinite() || !p.orientation.coeffs().allFinite() || std::abs(p.orientation.norm() - 1.0) > 1e-3)
      throw Error(format_error("trajectory", "waypoints[" + std::to_string(i) + "]",
                               "position must be finite and orientation a unit quaternion"));
  }

  ReplayResult out;
  out.config = cfg;
  out.scenario_name = world.config.name;
  out.scenario_sha256 = world.scenario_sha256;
  out.variant = world.config.variant;
  out.planner = traj.planner;
  out.bullet_version = bullet_version();

  const double radius = std::max(world.robot.radius(), world.grid->spec().resolution);
  const Schedule sched = make_schedule(traj.waypoints, cfg, radius);
  const std::size_t settle_steps = std::size_t(std::ceil(cfg.settle_time / cfg.time_step - 1e-9));

  reset_bullet_seed();
  Scene scene(world, cfg, out);
  scene.place_robot(sched.at(0));

  const auto record = [&](std::size_t wp, std::size_t step) {
    WaypointMeasure m;
    m.index = wp;
    m.step = step;
    m.sim_time = double(step) * cfg.time_step;
    m.planned_cost = traj.waypoints[wp].cost;
    scene.measure(m);
    out.waypoints.push_back(m);
  };
  record(0, 0);

  ReplayProgress pr;
  pr.total_steps = sched.total + settle_steps;
  pr.waypoints = traj.waypoints.size();
  std::size_t step = 0, next_wp = 1;
  std::string why;
  const auto finish = [&](ReplayStatus st, const std::string& msg) {
    out.status = st;
    out.message = msg;
  };
  bool stopped = false;
  while (step < sched.total && !stopped) {
    if (!scene.step(sched.at(step + 1), why)) {
      out.diverged_step = (long long)step;
      finish(ReplayStatus::Diverged, "diverged at step " + std::to_string(step) + ": " + why);
      stopped = true;
      break;
    }
    ++step;
    while (next_wp < traj.waypoints.size() && sched.end_step[next_wp - 1] == step) record(next_wp++, step);
    if (step % std::size_t(cfg.substeps) == 0) {
      scene.collect_garbage();
      pr.step = step;
      pr.sim_time = double(step) * cfg.time_step;
      pr.waypoint = next_wp;
      if (progress && !progress(pr)) {
        finish(ReplayStatus::Cancelled, "cancelled at step " + std::to_string(step));
        stopped = true;
      }
    }
  }
  while (!stopped && next_wp < traj.waypoints.size()) record(next_wp++, step);  // zero-length tail segments

  if (!stopped) {
    // settle with the robot held at the goal
    const Eigen::Isometry3d goal = sched.at(sched.total);
    std::size_t s = 0;
    pr.phase = "settle";
    for (; s < settle_steps; ++s) {
      if (!scene.step(goal, why)) {
        out.diverged_step = (long long)step;
        finish(ReplayStatus::Diverged, "diverged at step " + std::to_string(step) + " while settling: " + why);
        stopped = true;
        break;
      }
      ++step;
      if ((s + 1) % std::size_t(cfg.substeps) == 0) {
        scene.collect_garbage();
        pr.step = step;
        pr.sim_time = double(step) * cfg.time_step;
        pr.waypoint = next_wp;
        if (progress && !progress(pr)) {
          finish(ReplayStatus::Cancelled, "cancelled at step " + std::to_string(step) + " while settling");
          stopped = true;
          break;
        }
        if (scene.max_node_speed() < cfg.settle_speed) {
          ++s;
          out.residual.settled = true;
          break;
        }
      }
    }
    if (!stopped) {
      out.residual.settle_time = double(s) * cfg.time_step;
      scene.residual(out.residual);
    }
  }

  // totals over the waypoints reached
  ReplayTotals& T = out.totals;
  for (std::size_t i = 0; i < out.waypoints.size(); ++i) {
    const WaypointMeasure& m = out.waypoints[i];
    const double total = m.robot_volume_lost_m3 + m.env_volume_lost_m3;
    T.volume_lost_sum_m3 += total;
    T.max_robot_volume_lost_m3 = std::max(T.max_robot_volume_lost_m3, m.robot_volume_lost_m3);
    T.max_env_volume_lost_m3 = std::max(T.max_env_volume_lost_m3, m.env_volume_lost_m3);
    T.max_penetration_m = std::max(T.max_penetration_m, m.penetration_m);
    T.max_inverted_tets = std::max(T.max_inverted_tets, m.robot_inverted_tets + m.env_inverted_tets);
    if (i > 0) {
      const WaypointMeasure& a = out.waypoints[i - 1];
      const double ds = sched.ds[m.index - 1];
      T.robot_sim_cost += 0.5 * (a.robot_volume_lost_m3 + m.robot_volume_lost_m3) * ds;
      T.env_sim_cost += 0.5 * (a.env_volume_lost_m3 + m.env_volume_lost_m3) * ds;
    }
  }
  T.sim_cost = T.robot_sim_cost + T.env_sim_cost;
  T.steps = step;
  T.sim_time = double(step) * cfg.time_step;
  T.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  T.real_time_factor = T.wall_time > 0.0 ? T.sim_time / T.wall_time : 0.0;
  return out;
}

}  // namespace pliant::sim_validator
