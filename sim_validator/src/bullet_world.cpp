// bullet_world.cpp — creation and destruction of the Bullet objects of one replay (bullet_world.h).
#include "bullet_world.h"

#include <BulletSoftBody/btDeformableGravityForce.h>
#include <BulletSoftBody/btDeformableNeoHookeanForce.h>

#include <algorithm>
#include <map>
#include <set>

namespace pliant::sim_validator::detail {

namespace {
/// btDeformableBodySolver with its Krylov solver limits exposed (they are protected in Bullet).
class TunedDeformableSolver : public btDeformableBodySolver {
 public:
  void set_krylov(int max_iterations) {
    m_cg.m_maxIterations = max_iterations;
    m_cr.m_maxIterations = max_iterations;
  }
};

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
}  // namespace

std::vector<Eigen::Vector3d> positions(const btSoftBody* b) {
  std::vector<Eigen::Vector3d> x(std::size_t(b->m_nodes.size()));
  for (int i = 0; i < b->m_nodes.size(); ++i) x[std::size_t(i)] = ei(b->m_nodes[i].m_x);
  return x;
}

BulletWorld::BulletWorld(const ReplayConfig& cfg, double voxel, double density)
    : cfg_(cfg), voxel_(voxel), density_(density) {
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
    w->getWorldInfo().m_sparsesdf.setDefaultVoxelsz(btScalar(voxel_));
    w->getWorldInfo().m_sparsesdf.Reset();
    w->setImplicit(cfg_.implicit);
    w->setLineSearch(false);
    fem_ = w.get();
    dyn_ = std::move(w);
  } else {
    constraint_solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
    auto w = std::make_unique<btSoftRigidDynamicsWorld>(dispatcher_.get(), broadphase_.get(), constraint_solver_.get(),
                                                        collision_config_.get());
    w->setGravity(g);
    btSoftBodyWorldInfo& wi = w->getWorldInfo();
    wi.m_gravity = g;
    wi.air_density = 0;
    wi.water_density = 0;
    wi.m_dispatcher = dispatcher_.get();
    wi.m_broadphase = broadphase_.get();
    wi.m_sparsesdf.Initialize();
    wi.m_sparsesdf.setDefaultVoxelsz(btScalar(voxel_));
    wi.m_sparsesdf.Reset();
    classic_ = w.get();
    dyn_ = std::move(w);
  }
}

BulletWorld::~BulletWorld() {
  if (fem_) {
    for (auto& s : soft_) fem_->removeSoftBodyForce(s->body);
    for (auto& s : soft_) fem_->removeSoftBody(s->body);
  } else if (classic_) {
    for (auto& s : soft_) classic_->removeSoftBody(s->body);
  }
  for (auto& s : soft_) delete s->body;
  for (auto& b : rigid_) dyn_->removeRigidBody(b.get());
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

btCollisionShape* BulletWorld::own(std::unique_ptr<btCollisionShape> shape) {
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

void BulletWorld::own(std::unique_ptr<btTriangleMesh> mesh) { triangle_meshes_.push_back(std::move(mesh)); }

void BulletWorld::collect_garbage() {
  if (fem_)
    fem_->getWorldInfo().m_sparsesdf.GarbageCollect();
  else
    classic_->getWorldInfo().m_sparsesdf.GarbageCollect();
}

btRigidBody* BulletWorld::add_rigid(btCollisionShape* shape, const btTransform& t, bool kinematic, int group,
                                    int mask) {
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

SoftBody& BulletWorld::add_soft(TetMesh mesh, const std::vector<Eigen::Vector3d>& world_nodes,
                                const std::vector<char>& pinned, bool robot, const std::string& material, int group,
                                int mask) {
  auto sp = std::make_unique<SoftBody>();
  SoftBody& s = *sp;
  s.robot = robot;
  s.material = material;
  s.mesh = std::move(mesh);
  s.pinned = pinned;
  s.pinned.resize(s.mesh.nodes.size(), 0);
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
  for (std::size_t i = 0; i < s.pinned.size(); ++i)
    if (s.pinned[i]) b->setMass(int(i), 0);
  b->getCollisionShape()->setMargin(btScalar(cfg_.margin * voxel_));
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
  // tearing bookkeeping
  s.torn.assign(s.mesh.tets.size(), 0);
  s.alive_tets.assign(s.mesh.nodes.size(), 0);
  s.dm_inv.reserve(s.mesh.tets.size());
  for (const auto& t : s.mesh.tets) {
    for (int n : t) ++s.alive_tets[std::size_t(n)];
    Eigen::Matrix3d dm;
    for (int c = 0; c < 3; ++c) dm.col(c) = s.mesh.nodes[std::size_t(t[c + 1])] - s.mesh.nodes[std::size_t(t[0])];
    s.dm_inv.push_back(dm.inverse());
  }
  soft_.push_back(std::move(sp));
  return *soft_.back();
}

// Bullet's inline btSoftBody::applyRepulsionForce shuffles soft-soft contacts with a file-static LCG
// `seed` (btSoftBody.h) that survives from one world to the next, so a second soft-on-soft replay in
// the same process would differ from the first. Taking the function's address emits it here (and only
// here: no other file of the library uses it); the library's calls bind to this copy (its symbol is
// weak and exported), which uses this translation unit's `seed`, reset at the start of every replay.
constexpr unsigned long kBulletSeed = 243703;
void reset_bullet_seed() {
  static void (btSoftBody::*volatile emit)(btScalar, bool) = &btSoftBody::applyRepulsionForce;
  (void)emit;
  seed = kBulletSeed;
}

}  // namespace pliant::sim_validator::detail
