// scene_build.cpp — building the simulated scene from a pliant world: rigid environment objects become
// static Bullet shapes (inset by the collision margin), soft ones FEM bodies of their voxels (cropped to
// the robot's reach, pinned where they rest on rigid parts or were cut), and the robot a kinematic rigid
// body or a tet mesh towed by its rigid core.
#include <LinearMath/btGeometryUtil.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>

#include "pliant/core/error.h"
#include "pliant/core/mesh_io.h"
#include "pliant/core/voxelize.h"
#include "scene.h"
#include "settings_table.h"

namespace pliant::sim_validator::detail {

using core::Error;
using core::format_error;

namespace {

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

using Box = std::pair<Eigen::Vector3i, Eigen::Vector3i>;  ///< voxel corners [lo, hi)

/// Greedy merge of the set voxels of `mask` into axis-aligned boxes: grow along x, then y, then z
/// while every voxel is set and unclaimed.
std::vector<Box> greedy_boxes(const std::vector<std::uint8_t>& mask, const core::GridSpec& spec) {
  std::vector<std::uint8_t> used(mask.size(), 0);
  std::vector<Box> boxes;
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

/// True when no voxel of `mask` lies just outside face (axis a, side lo/hi) of box b.
bool face_exposed(const Box& b, int a, bool high, const std::vector<std::uint8_t>& mask, const core::GridSpec& spec) {
  const int u = (a + 1) % 3, w = (a + 2) % 3;
  Eigen::Vector3i p;
  p[a] = high ? b.second[a] : b.first[a] - 1;
  for (p[u] = b.first[u]; p[u] < b.second[u]; ++p[u])
    for (p[w] = b.first[w]; p[w] < b.second[w]; ++p[w])
      if (spec.contains_index(p) && mask[spec.linear(p)]) return false;
  return true;
}

/// Voxels the robot's points pass through along the schedule (sampled every half voxel of motion,
/// r·Δθ included), dilated by `margin` voxels (box dilation).
std::vector<std::uint8_t> swept_mask(const core::World& world, const Schedule& sched, double margin) {
  const core::GridSpec& spec = world.grid->spec();
  std::vector<std::uint8_t> m(spec.size(), 0);
  const core::RobotModel& robot = world.robot;
  const double radius = std::max(robot.radius(), spec.resolution);
  const auto mark = [&](const Eigen::Isometry3d& pose) {
    for (std::size_t i = 0; i < robot.size(); ++i) {
      const Eigen::Vector3i k = spec.world_to_index(pose * robot.point(i));
      if (spec.contains_index(k)) m[spec.linear(k)] = 1;
    }
  };
  mark(sched.poses.front().isometry());
  for (std::size_t s = 0; s + 1 < sched.poses.size(); ++s) {
    const core::Pose& a = sched.poses[s];
    const core::Pose& b = sched.poses[s + 1];
    const double len = (b.position - a.position).norm() +
                       radius * a.orientation.normalized().angularDistance(b.orientation.normalized());
    const int n = std::max(1, int(std::ceil(len / (0.5 * spec.resolution))));
    for (int k = 1; k <= n; ++k) {
      const double u = double(k) / n;
      Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
      iso.linear() = a.orientation.normalized().slerp(u, b.orientation.normalized()).toRotationMatrix();
      iso.translation() = a.position + u * (b.position - a.position);
      mark(iso);
    }
  }
  const int r = int(std::ceil(margin));
  std::vector<std::uint8_t> tmp(m.size());
  for (int axis = 0; axis < 3; ++axis) {
    const int n = spec.dims[axis];
    for (std::size_t v = 0; v < m.size(); ++v) {
      const Eigen::Vector3i k = spec.unlinear(v);
      std::uint8_t on = 0;
      Eigen::Vector3i q = k;
      for (int d = std::max(0, k[axis] - r); d <= std::min(n - 1, k[axis] + r) && !on; ++d) {
        q[axis] = d;
        on = m[spec.linear(q)];
      }
      tmp[v] = on;
    }
    m.swap(tmp);
  }
  return m;
}

/// The scenario's name for an environment object's material: the first entry of `materials` equal to
/// it, otherwise the object's own name (an inline material).
std::string material_name(const core::ScenarioConfig& sc, const core::EnvironmentObject& obj) {
  for (const auto& [name, mat] : sc.materials)
    if (mat == obj.material) return name;
  return obj.name;
}

}  // namespace

double scaled_density(const ReplayConfig& cfg, double voxel) {
  if (cfg.density > 0.0) return cfg.density;
  const double e = cfg.young_modulus, nu = cfg.poisson_ratio;
  const double p_modulus = e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));  // λ + 2μ
  return p_modulus * (cfg.time_step / voxel) * (cfg.time_step / voxel);
}

Scene::Scene(const core::World& world, const ReplayConfig& cfg, const Schedule& schedule, ReplayResult& info)
    : world_(world),
      cfg_(cfg),
      res_(world.grid->spec().resolution),
      inset_(cfg.rigid_inset ? cfg.margin * world.grid->spec().resolution : 0.0),
      bullet_(cfg, world.grid->spec().resolution, scaled_density(cfg, world.grid->spec().resolution)) {
  info.density = scaled_density(cfg, res_);
  build_environment(schedule, info);
  build_robot(info);
  // dynamic relaxation: critical damping of the lowest mode, ω₀ ≈ π c / L
  double extent = 0.0;
  for (const auto& sp : bullet_.soft()) {
    Eigen::AlignedBox3d box;
    for (const auto& n : sp->mesh.nodes) box.extend(n);
    extent = std::max(extent, box.sizes().maxCoeff());
  }
  if (extent > 0.0 && cfg.damping_ratio > 0.0) {
    const double e = cfg.young_modulus, nu = cfg.poisson_ratio;
    const double c = std::sqrt(e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu)) / info.density);
    info.mass_damping = 2.0 * cfg.damping_ratio * M_PI * c / extent;
    velocity_decay_ = std::exp(-info.mass_damping * cfg.time_step);
  }
}

btCollisionShape* Scene::make_shape(const core::Shape& s, double inset) {
  const btScalar m = btScalar(std::min(1e-4, 0.01 * res_));
  // never inset a shape by more than half its smallest half-extent
  const auto shrink = [&](double half) { return std::max(half - inset, 0.5 * half); };
  std::unique_ptr<btCollisionShape> shape;
  switch (s.kind) {
    case core::Shape::Kind::Box: {
      const Eigen::Vector3d h = 0.5 * s.size;
      shape = std::make_unique<btBoxShape>(
          btVector3(btScalar(shrink(h.x())), btScalar(shrink(h.y())), btScalar(shrink(h.z()))));
      shape->setMargin(m);
      break;
    }
    case core::Shape::Kind::Sphere:
      shape = std::make_unique<btSphereShape>(btScalar(shrink(s.radius)));
      break;
    case core::Shape::Kind::Cylinder:
      shape = std::make_unique<btCylinderShapeZ>(
          btVector3(btScalar(shrink(s.radius)), btScalar(shrink(s.radius)), btScalar(shrink(0.5 * s.height))));
      shape->setMargin(m);
      break;
    case core::Shape::Kind::Mesh: {
      if (mesh_is_convex(*s.mesh)) {
        btAlignedObjectArray<btVector3> vertices;
        for (const auto& v : s.mesh->vertices) vertices.push_back(bt(v));
        if (inset > 0.0) {
          // move every face plane inwards by `inset` and intersect the planes again
          btAlignedObjectArray<btVector3> planes, inner;
          btGeometryUtil::getPlaneEquationsFromVertices(vertices, planes);
          for (int i = 0; i < planes.size(); ++i) planes[i][3] += btScalar(inset);
          btGeometryUtil::getVerticesFromPlaneEquations(planes, inner);
          if (inner.size() >= 4) vertices = inner;
        }
        auto hull = std::make_unique<btConvexHullShape>();
        for (int i = 0; i < vertices.size(); ++i) hull->addPoint(vertices[i], false);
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
        bullet_.own(std::move(tm));
      }
      break;
    }
  }
  return bullet_.own(std::move(shape));
}

void Scene::build_environment(const Schedule& schedule, ReplayResult& info) {
  const core::GridSpec& spec = world_.grid->spec();
  const auto& env = world_.config.environment;
  std::vector<std::uint8_t> rigid_voxel(spec.size(), 0);
  std::vector<int> owner(spec.size(), -1);  // soft object claiming the voxel
  std::vector<std::vector<std::uint8_t>> masks(env.size());
  for (std::size_t i = 0; i < env.size(); ++i) {
    masks[i] = core::voxelize_solid(world_.shapes[i], spec);
    if (env[i].material.deformability != 0.0) continue;
    for (std::size_t v = 0; v < spec.size(); ++v) rigid_voxel[v] |= masks[i][v];
    const core::Shape& shape = world_.shapes[i].shape;
    if (shape.kind == core::Shape::Kind::Mesh && !mesh_is_convex(*shape.mesh)) {
      // Bullet's deformable-rigid contact (btSparseSdf) only measures convex shapes, and soft bodies
      // explode against a btBvhTriangleMeshShape: a concave mesh becomes the union of static boxes over
      // its voxels (greedily merged), the very solid the planner sees; faces on the union's surface are
      // inset, faces against another box of the union are not (no cracks).
      for (const Box& b : greedy_boxes(masks[i], spec)) {
        Eigen::Vector3d lo = spec.origin + b.first.cast<double>() * spec.resolution;
        Eigen::Vector3d hi = spec.origin + b.second.cast<double>() * spec.resolution;
        for (int a = 0; a < 3; ++a) {
          const double room = 0.25 * (hi[a] - lo[a]);
          if (face_exposed(b, a, false, masks[i], spec)) lo[a] += std::min(inset_, room);
          if (face_exposed(b, a, true, masks[i], spec)) hi[a] -= std::min(inset_, room);
        }
        auto box = std::make_unique<btBoxShape>(bt(Eigen::Vector3d(0.5 * (hi - lo))));
        box->setMargin(btScalar(std::min(1e-4, 0.01 * res_)));
        btTransform t;
        t.setIdentity();
        t.setOrigin(bt(Eigen::Vector3d(0.5 * (lo + hi))));
        rigid_shapes_.push_back({bullet_.own(std::move(box)), t});
        bullet_.add_rigid(rigid_shapes_.back().first, t, false, kGroupEnv, kAll);
        ++info.env_rigid_bodies;
      }
    } else {
      rigid_shapes_.push_back({make_shape(shape, inset_), bt(world_.shapes[i].pose)});
      bullet_.add_rigid(rigid_shapes_.back().first, rigid_shapes_.back().second, false, kGroupEnv, kAll);
      ++info.env_rigid_bodies;
    }
  }

  const bool crop = cfg_.active_margin > 0.0;
  const std::vector<std::uint8_t> active =
      crop ? swept_mask(world_, schedule, cfg_.active_margin) : std::vector<std::uint8_t>(spec.size(), 1);
  const double voxel_volume = spec.resolution * spec.resolution * spec.resolution;
  const auto corner_of = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3i((((p - spec.origin) / spec.resolution).array().round()).cast<int>());
  };
  // true when one of the 8 voxels around lattice corner c satisfies pred
  const auto around = [&](const Eigen::Vector3i& c, const auto& pred) {
    for (int dz = -1; dz <= 0; ++dz)
      for (int dy = -1; dy <= 0; ++dy)
        for (int dx = -1; dx <= 0; ++dx) {
          const Eigen::Vector3i v = c + Eigen::Vector3i(dx, dy, dz);
          if (spec.contains_index(v) && pred(spec.linear(v))) return true;
        }
    return false;
  };
  std::size_t tets = 0;
  for (std::size_t i = 0; i < env.size(); ++i) {
    if (env[i].material.deformability == 0.0) continue;
    std::vector<std::size_t> body;  // the object's soft voxels (not claimed by a rigid or earlier object)
    for (std::size_t v = 0; v < spec.size(); ++v) {
      if (!masks[i][v] || rigid_voxel[v] || owner[v] >= 0) continue;
      owner[v] = int(i);
      body.push_back(v);
    }
    if (body.empty()) continue;
    info.env_tets_total += body.size() * 6;
    env_rest_volume_ += double(body.size()) * voxel_volume;
    // How the whole body is held (docs/protocol.md): where it touches a rigid voxel (foam glued to
    // its backing); else on the grid boundary; else along its lowest layer of nodes.
    enum class Hold { Rigid, Boundary, Lowest } hold = Hold::Lowest;
    double zmin = std::numeric_limits<double>::infinity();
    for (std::size_t v : body) {
      const Eigen::Vector3i k = spec.unlinear(v);
      zmin = std::min(zmin, spec.origin.z() + k.z() * spec.resolution);
      for (int dz = -1; dz <= 1 && hold != Hold::Rigid; ++dz)
        for (int dy = -1; dy <= 1 && hold != Hold::Rigid; ++dy)
          for (int dx = -1; dx <= 1 && hold != Hold::Rigid; ++dx) {
            const Eigen::Vector3i q = k + Eigen::Vector3i(dx, dy, dz);
            if (spec.contains_index(q) && rigid_voxel[spec.linear(q)]) hold = Hold::Rigid;
          }
      if (hold == Hold::Lowest)
        for (int a = 0; a < 3; ++a)
          if (k[a] == 0 || k[a] == spec.dims[a] - 1) hold = Hold::Boundary;
    }
    std::vector<Eigen::Vector3i> lattice;
    for (std::size_t v : body)
      if (active[v]) lattice.push_back(spec.unlinear(v));
    if (lattice.empty()) continue;
    tets += lattice.size() * 6;
    if (tets > cfg_.max_tets)
      throw Error(
          format_error(world_.config.path, "environment." + env[i].name,
                       "soft environment needs more than max_tets = " + std::to_string(cfg_.max_tets) + " tetrahedra"));
    TetMesh mesh = tetrahedralize_voxels(lattice, spec.resolution);
    for (auto& n : mesh.nodes) n += spec.origin;
    std::vector<char> pinned(mesh.nodes.size(), 0);
    std::size_t npinned = 0;
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
      const Eigen::Vector3i c = corner_of(mesh.nodes[n]);
      bool pin = false;
      switch (hold) {
        case Hold::Rigid:
          pin = around(c, [&](std::size_t v) { return rigid_voxel[v] != 0; });
          break;
        case Hold::Boundary:
          for (int a = 0; a < 3; ++a) pin |= c[a] == 0 || c[a] == spec.dims[a];
          break;
        case Hold::Lowest:
          pin = mesh.nodes[n].z() < zmin + 0.5 * spec.resolution;
          break;
      }
      // the cut: a node shared with a dropped voxel of the same body is held where it is
      if (!pin && crop) pin = around(c, [&](std::size_t v) { return owner[v] == int(i) && !active[v]; });
      pinned[n] = pin ? 1 : 0;
      npinned += pin ? 1 : 0;
    }
    const std::vector<Eigen::Vector3d> nodes = mesh.nodes;
    SoftBody& s =
        bullet_.add_soft(std::move(mesh), nodes, pinned, false, material_name(world_.config, env[i]), kGroupEnv, kAll);
    ++info.env_soft_bodies;
    info.env_tets += s.mesh.tets.size();
    info.env_nodes += s.mesh.nodes.size();
    info.env_pinned_nodes += npinned;
    info.env_active_rest_volume_m3 += s.total_rest_volume;
  }
  info.env_rest_volume_m3 = env_rest_volume_;
  bounds_min_ = spec.origin - Eigen::Vector3d::Constant(cfg_.divergence_distance);
  bounds_max_ = spec.max_corner() + Eigen::Vector3d::Constant(cfg_.divergence_distance);
}

void Scene::build_robot(ReplayResult& info) {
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
    robot_body_ = bullet_.add_rigid(make_shape(shape, inset_), bt(start), true, kGroupCore, kAll);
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
  SoftBody& s = bullet_.add_soft(std::move(mesh), world_nodes, {}, true, "", kGroupRobot, kAll & ~kGroupCore);
  robot_soft_ = &s;
  // the kinematic core: a box over the core voxels (slightly shrunk so the surface nodes are free)
  robot_offset_ = Eigen::Isometry3d::Identity();
  robot_offset_.translation() = core_box.center();
  const Eigen::Vector3d half = 0.5 * core_box.sizes() - Eigen::Vector3d::Constant(0.05 * res);
  core::Shape core_shape = core::Shape::box(2.0 * half);
  robot_body_ =
      bullet_.add_rigid(make_shape(core_shape, 0.0), bt(start * robot_offset_), true, kGroupCore, kAll & ~kGroupRobot);
  for (int n : anchored) {
    if (bullet_.fem())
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

}  // namespace pliant::sim_validator::detail
