// scenario_build.cpp — turns a parsed scenario into the voxel world: meshes → solids → materials
// (with sensitivity profiles and virtual padding) → robot points → Eq. 1 cost field.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "pliant/core/error.h"
#include "pliant/core/mesh_io.h"
#include "pliant/core/scenario.h"
#include "pliant/core/text.h"
#include "pliant/core/voxelize.h"

namespace pliant::core {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Shape make_shape(const ShapeSpec& s) {
  if (s.kind == "box") return Shape::box(s.size);
  if (s.kind == "sphere") return Shape::sphere(s.radius);
  if (s.kind == "cylinder") return Shape::cylinder(s.radius, s.height);
  if (s.kind == "mesh") {
    MeshLoadOptions opt;
    opt.scale = s.scale;
    return Shape::from_mesh(load_mesh(s.mesh_resolved, opt));
  }
  throw Error("unknown shape kind '" + s.kind + "'");
}

/// Sub-lattice of `spec` covering `box` (world), clipped to the grid. Returns offset in voxels.
bool sub_spec(const GridSpec& spec, const Eigen::AlignedBox3d& box, GridSpec& sub, Eigen::Vector3i& offset) {
  Eigen::Vector3i lo, hi;
  for (int a = 0; a < 3; ++a) {
    const double l = std::floor((box.min()[a] - spec.origin[a]) / spec.resolution);
    const double h = std::ceil((box.max()[a] - spec.origin[a]) / spec.resolution);
    lo[a] = int(std::clamp(l, 0.0, double(spec.dims[a])));
    hi[a] = int(std::clamp(h, 0.0, double(spec.dims[a])));
    if (hi[a] <= lo[a]) return false;
  }
  sub = spec;
  sub.origin = spec.origin + lo.cast<double>() * spec.resolution;
  sub.dims = hi - lo;
  offset = lo;
  return true;
}

inline float max_nan(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) return std::numeric_limits<float>::quiet_NaN();
  return std::max(a, b);
}

}  // namespace

Eigen::Isometry3d Pose::isometry() const {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = orientation.normalized().toRotationMatrix();
  iso.translation() = position;
  return iso;
}

Pose Pose::from_isometry(const Eigen::Isometry3d& iso) {
  Pose p;
  p.position = iso.translation();
  p.orientation = Eigen::Quaterniond(iso.linear()).normalized();
  if (p.orientation.w() < 0) p.orientation.coeffs() *= -1.0;
  return p;
}

double SensitivityProfile::at(double depth_inside) const {
  const double t = std::clamp(depth_inside / depth, 0.0, 1.0);
  return surface + (core - surface) * t;
}

GridSpec GridConfig::spec() const {
  GridSpec s;
  s.origin = origin;
  s.resolution = resolution;
  s.dims = dims;
  return s;
}

std::size_t estimate_world_memory(const ScenarioConfig& config) {
  const std::size_t n = config.grid.spec().size();
  const std::size_t groups = config.robot.has_core ? 2 : 1;
  // D + S (8 B), union occupancy (1 B), interior/pad scratch (9 B), cost tables (4 B per material),
  // combined SDF (4 B)
  return n * (8 + 1 + 9 + 4 * groups + 4);
}

RobotModel build_robot(const RobotSpec& spec, double resolution) {
  const Shape shell = make_shape(spec.shape);
  const BodyPoints body = voxelize_body(shell, resolution);
  std::vector<Material> mats(body.points.size(), spec.material);
  if (spec.has_core) {
    ShapeInstance core;
    core.shape = make_shape(spec.core_shape);
    core.pose = spec.core_pose.isometry();
    for (std::size_t i = 0; i < body.points.size(); ++i)
      if (point_inside(core, body.points[i])) mats[i] = spec.core_material;
  }
  return RobotModel(body.points, mats, resolution);
}

std::string scenario_content_sha256(const ScenarioConfig& config, const std::string& yaml_bytes) {
  std::string hash_input = yaml_bytes;
  for (const auto& obj : config.environment)
    if (obj.shape.kind == "mesh") hash_input += "\n" + sha256_hex(read_file(obj.shape.mesh_resolved));
  if (config.robot.shape.kind == "mesh") hash_input += "\n" + sha256_hex(read_file(config.robot.shape.mesh_resolved));
  if (config.robot.has_core && config.robot.core_shape.kind == "mesh")
    hash_input += "\n" + sha256_hex(read_file(config.robot.core_shape.mesh_resolved));
  return sha256_hex(hash_input);
}

std::unique_ptr<World> build_world(const ScenarioConfig& config) {
  const GridSpec spec = config.grid.spec();
  const double need_mb = double(estimate_world_memory(config)) / (1024.0 * 1024.0);
  if (need_mb > config.grid.max_memory_mb) {
    std::ostringstream os;
    os << "grid of " << spec.dims.x() << "x" << spec.dims.y() << "x" << spec.dims.z() << " = " << spec.size()
       << " voxels needs " << std::llround(need_mb) << " MB, more than max_memory_mb = " << config.grid.max_memory_mb;
    throw Error(format_error(config.path, "grid", os.str()));
  }
  if (spec.size() >= (std::size_t(1) << 31)) throw Error(format_error(config.path, "grid", "more than 2^31 voxels"));

  auto world = std::make_unique<World>();
  world->config = config;
  const std::size_t n = spec.size();

  // 1. meshes and primitives
  auto t0 = Clock::now();
  std::error_code ec;
  for (const auto& obj : config.environment) {
    ShapeInstance inst;
    try {
      inst.shape = make_shape(obj.shape);
    } catch (const Error& e) {
      throw Error(format_error(config.path, "environment." + obj.name, e.what()));
    }
    inst.pose = obj.pose.isometry();
    world->shapes.push_back(inst);
  }
  world->scenario_sha256 = scenario_content_sha256(
      config, std::filesystem::is_regular_file(config.path, ec) ? read_file(config.path) : std::string());
  world->times.meshes = seconds_since(t0);

  // 2. solids, profiles and padding, object by object on the sub-grid each one touches
  auto grid = std::make_shared<VoxelGrid>(spec);
  world->occupancy.assign(n, 0);
  std::vector<float> in_d(n, 2.0f), in_s(n, 0.0f);    // interior material (D = 2 marks "none")
  std::vector<float> pad_d(n, 2.0f), pad_s(n, 0.0f);  // padding material
  double t_vox = 0, t_mat = 0;
  for (std::size_t oi = 0; oi < config.environment.size(); ++oi) {
    const auto& obj = config.environment[oi];
    const ShapeInstance& inst = world->shapes[oi];
    ObjectStats stats;
    stats.name = obj.name;
    stats.kind = obj.shape.kind;
    stats.material = obj.material;
    const double pad = obj.padding ? obj.padding->distance : 0.0;
    Eigen::AlignedBox3d box = inst.world_bounds();
    const Eigen::Vector3d grow = Eigen::Vector3d::Constant(pad + 2.0 * spec.resolution);
    box.min() -= grow;
    box.max() += grow;
    GridSpec sub;
    Eigen::Vector3i off;
    if (!sub_spec(spec, box, sub, off)) {
      world->objects.push_back(stats);
      continue;  // entirely outside the grid
    }
    auto tv = Clock::now();
    const std::vector<std::uint8_t> mask = voxelize_solid(inst, sub);
    t_vox += seconds_since(tv);
    auto tm = Clock::now();
    SignedDistanceField sdf;
    const bool need_sdf = obj.sensitivity_profile.has_value() || obj.padding.has_value();
    if (need_sdf) {
      SdfConfig cfg;
      cfg.exact_band = std::max(config.sdf_exact_band, pad / spec.resolution + 1.0);
      sdf = build_sdf(sub, mask, {inst}, cfg);
    }
    for (int k = 0; k < sub.dims.z(); ++k)
      for (int j = 0; j < sub.dims.y(); ++j)
        for (int i = 0; i < sub.dims.x(); ++i) {
          const std::size_t sv = sub.linear({i, j, k});
          const std::size_t v = spec.linear(Eigen::Vector3i(i, j, k) + off);
          if (mask[sv]) {
            world->occupancy[v] = 1;
            ++stats.voxels;
            const float d = float(obj.material.deformability);
            float s = float(obj.material.sensitivity);
            if (obj.sensitivity_profile && !std::isnan(s)) s = float(obj.sensitivity_profile->at(-double(sdf.at(sv))));
            if (in_d[v] == 2.0f) {
              in_d[v] = d;
              in_s[v] = s;
            } else {  // overlapping objects: the most rigid D and the highest S win
              in_d[v] = std::min(in_d[v], d);
              in_s[v] = max_nan(in_s[v], s);
            }
          } else if (obj.padding) {
            const double dist = sdf.at(sv);
            if (dist > 0.0 && dist < pad) {
              const double t = dist / pad;
              const float d = float(obj.padding->deformability + (1.0 - obj.padding->deformability) * t);
              const float s = float(obj.padding->sensitivity * (1.0 - t));
              pad_d[v] = std::min(pad_d[v], d);
              pad_s[v] = std::max(pad_s[v], s);
              ++stats.padding_voxels;
            }
          }
        }
    t_mat += seconds_since(tm);
    world->objects.push_back(stats);
  }
  auto tm = Clock::now();
  float* gd = grid->deformability_data().data();
  float* gs = grid->sensitivity_data().data();
  for (std::size_t v = 0; v < n; ++v) {
    if (in_d[v] <= 1.0f) {
      gd[v] = in_d[v];
      gs[v] = in_s[v];
    } else if (pad_d[v] <= 1.0f) {
      gd[v] = pad_d[v];
      gs[v] = pad_s[v];
    }
  }
  world->times.voxelize = t_vox;
  world->times.materials = t_mat + seconds_since(tm);
  world->grid = grid;

  // 3. robot and cost field
  auto tr = Clock::now();
  try {
    world->robot = build_robot(config.robot, spec.resolution);
  } catch (const Error& e) {
    throw Error(format_error(config.path, "robot", e.what()));
  }
  world->times.robot = seconds_since(tr);
  auto tc = Clock::now();
  world->cost = CostField(world->grid, world->robot, config.grid.outside);
  world->times.cost_field = seconds_since(tc);
  return world;
}

const SignedDistanceField& World::sdf() const {
  std::lock_guard<std::mutex> lock(sdf_mutex);
  if (!sdf_cache) {
    auto t0 = Clock::now();
    SdfConfig cfg;
    cfg.exact_band = config.sdf_exact_band;
    sdf_cache = std::make_shared<SignedDistanceField>(build_sdf(grid->spec(), occupancy, shapes, cfg));
    times.sdf = seconds_since(t0);
  }
  return *sdf_cache;
}

SignedDistanceField World::object_sdf(std::size_t index) const {
  if (index >= shapes.size()) throw Error("object index out of range");
  SdfConfig cfg;
  cfg.exact_band = config.sdf_exact_band;
  return build_sdf(grid->spec(), voxelize_solid(shapes[index], grid->spec()), {shapes[index]}, cfg);
}

void check_endpoints(const World& world) {
  const GridSpec& spec = world.grid->spec();
  const auto check = [&](const Pose& p, const char* field) {
    const Eigen::Isometry3d iso = p.isometry();
    std::ostringstream pos;
    pos << "[" << p.position.x() << ", " << p.position.y() << ", " << p.position.z() << "]";
    if (!spec.contains_world(p.position))
      throw Error(
          format_error(world.config.path, std::string(field) + ".position", pos.str() + " is outside the grid"));
    const double c = world.cost.evaluate(iso);
    if (std::isnan(c)) {
      bool outside = false;
      for (std::size_t i = 0; i < world.robot.size(); ++i) outside |= !spec.contains_world(iso * world.robot.point(i));
      if (outside && world.cost.outside_policy() != OutsidePolicy::Free)
        throw Error(format_error(world.config.path, std::string(field) + ".position",
                                 "robot at " + pos.str() + " sticks out of the grid (grid.outside = " +
                                     to_string(world.cost.outside_policy()) + ")"));
      throw Error(format_error(
          world.config.path, std::string(field),
          "robot at " + pos.str() + " is infeasible: rigid-rigid contact or forbidden material (Eq. 1 cost NaN)"));
    }
    if (std::isinf(c))
      throw Error(format_error(world.config.path, std::string(field),
                               "robot at " + pos.str() + " touches a material of infinite sensitivity"));
  };
  check(world.config.start, "start");
  check(world.config.goal, "goal");
}

}  // namespace pliant::core
