// scenario_parse.cpp — strict YAML parsing of scenario files (docs/scenario.md).
// Every error names the file, the line, the key path and the offending value.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "pliant/core/error.h"
#include "pliant/core/scenario.h"
#include "pliant/core/text.h"
#include "yaml_field.h"

namespace pliant::core {

namespace {

namespace fs = std::filesystem;

using detail::Field;
using detail::required;

constexpr double kBig = 1e6;  // metres: anything beyond this is certainly a typo

Pose parse_pose(const Field& f) {
  f.expect_map({"position", "quaternion", "rpy_deg"});
  Pose p;
  p.position = required(f, "position").vec3(-kBig, kBig);
  if (f.has("quaternion") && f.has("rpy_deg")) f.fail("give either quaternion or rpy_deg, not both");
  if (f.has("quaternion")) {
    Field q = f.child("quaternion");
    if (!q.node.IsSequence() || q.node.size() != 4) q.fail("expected [w, x, y, z], got '" + q.text() + "'");
    Eigen::Quaterniond quat(q.item(0).number(-1e3, 1e3), q.item(1).number(-1e3, 1e3), q.item(2).number(-1e3, 1e3),
                            q.item(3).number(-1e3, 1e3));
    const double n = quat.norm();
    if (n < 1e-9) q.fail("quaternion has zero length");
    if (std::abs(n - 1.0) > 1e-3) q.fail("quaternion must be unit length (|q| = " + std::to_string(n) + ")");
    p.orientation = quat.normalized();
  } else if (f.has("rpy_deg")) {
    const Eigen::Vector3d rpy = f.child("rpy_deg").vec3(-3600, 3600) * (M_PI / 180.0);
    p.orientation = Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX());
  }
  return p;
}

double parse_sensitivity(const Field& f) {
  if (f.node.IsScalar()) {
    const std::string s = f.node.Scalar();
    if (s == "forbidden") return std::numeric_limits<double>::quiet_NaN();
    if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == "nan" || s == "NaN")
      f.fail("NaN is not allowed; write 'forbidden' to forbid deforming this material");
  }
  return f.number(0.0, std::numeric_limits<double>::infinity(), true);
}

Material parse_material_body(const Field& f) {
  f.expect_map({"deformability", "sensitivity"});
  Material m;
  m.deformability = required(f, "deformability").number(0.0, 1.0);
  m.sensitivity = parse_sensitivity(required(f, "sensitivity"));
  return m;
}

Material parse_material_ref(const Field& f, const std::map<std::string, Material>& named) {
  if (f.node.IsScalar()) {
    const std::string name = f.node.Scalar();
    auto it = named.find(name);
    if (it != named.end()) return it->second;
    if (name == "rigid") return Material::rigid();
    std::string known = "rigid";
    for (const auto& kv : named) known += ", " + kv.first;
    f.fail("unknown material '" + name + "' (known: " + known + ")");
  }
  return parse_material_body(f);
}

ShapeSpec parse_shape(const Field& parent, const std::string& base_dir, const std::set<std::string>& extra_keys) {
  ShapeSpec s;
  Field kind = required(parent, "shape");
  s.kind = kind.string();
  (void)extra_keys;
  if (s.kind == "box") {
    s.size = required(parent, "size").vec3(1e-9, kBig);
  } else if (s.kind == "sphere") {
    s.radius = required(parent, "radius").number(1e-9, kBig);
  } else if (s.kind == "cylinder") {
    s.radius = required(parent, "radius").number(1e-9, kBig);
    s.height = required(parent, "height").number(1e-9, kBig);
  } else if (s.kind == "mesh") {
    Field m = required(parent, "mesh");
    s.mesh = m.string();
    fs::path p(s.mesh);
    if (p.is_relative()) p = fs::path(base_dir) / p;
    s.mesh_resolved = p.lexically_normal().string();
    if (!fs::exists(s.mesh_resolved)) m.fail("mesh file not found: " + s.mesh_resolved);
    if (parent.has("scale")) s.scale = parent.child("scale").number(1e-9, 1e6);
  } else {
    kind.fail("unknown shape '" + s.kind + "' (expected box, sphere, cylinder or mesh)");
  }
  // keys that belong to other shape kinds are reported, not ignored
  const std::pair<const char*, bool> uses[] = {{"size", s.kind == "box"},
                                               {"radius", s.kind == "sphere" || s.kind == "cylinder"},
                                               {"height", s.kind == "cylinder"},
                                               {"mesh", s.kind == "mesh"},
                                               {"scale", s.kind == "mesh"}};
  for (const auto& [key, used] : uses)
    if (!used && parent.has(key)) parent.child(key).fail("not used by shape '" + s.kind + "'");
  return s;
}

}  // namespace

ScenarioConfig parse_scenario(const std::string& text, const std::string& path, const std::string& variant) {
  const YAML::Node root = detail::load_yaml(text, path);
  const std::string base_dir = fs::path(path).parent_path().string();
  ScenarioConfig c;
  c.path = path;
  Field top{root, path, ""};
  if (!root.IsDefined() || root.IsNull()) top.fail("the file is empty");
  top.expect_map({"name", "description", "grid", "materials", "environment", "robot", "start", "goal", "planner",
                  "validation", "calibration", "sdf", "variants", "passages"});
  c.name = top.has("name") ? top.child("name").string() : fs::path(path).stem().string();
  if (top.has("description")) c.description = top.child("description").string();

  // grid
  {
    Field g = required(top, "grid");
    g.expect_map({"origin", "size", "dims", "resolution", "outside", "max_memory_mb"});
    c.grid.resolution = required(g, "resolution").number(1e-6, 10.0);
    if (g.has("origin")) c.grid.origin = g.child("origin").vec3(-kBig, kBig);
    if (g.has("size") == g.has("dims")) g.fail("give exactly one of size (metres) or dims (voxels)");
    if (g.has("size")) {
      c.grid.size = g.child("size").vec3(1e-9, kBig);
      for (int a = 0; a < 3; ++a) {
        const double n = std::round(c.grid.size[a] / c.grid.resolution);
        if (n < 1) g.child("size").fail("smaller than one voxel");
        if (n > 1e6) g.child("size").fail("more than 10^6 voxels along one axis");
        c.grid.dims[a] = int(n);
      }
    } else {
      Field d = g.child("dims");
      if (!d.node.IsSequence() || d.node.size() != 3) d.fail("expected a list of 3 integers, got '" + d.text() + "'");
      for (int a = 0; a < 3; ++a) c.grid.dims[a] = int(d.item(std::size_t(a)).integer(1, 1000000));
      c.grid.size = c.grid.dims.cast<double>() * c.grid.resolution;
    }
    if (g.has("outside")) {
      Field o = g.child("outside");
      const std::string v = o.string();
      if (v == "infeasible")
        c.grid.outside = OutsidePolicy::Infeasible;
      else if (v == "free")
        c.grid.outside = OutsidePolicy::Free;
      else if (v == "rigid")
        c.grid.outside = OutsidePolicy::Rigid;
      else
        o.fail("unknown policy '" + v + "' (expected infeasible, free or rigid)");
    }
    if (g.has("max_memory_mb")) c.grid.max_memory_mb = g.child("max_memory_mb").number(1.0, 1e7);
  }

  if (top.has("materials")) {
    Field m = top.child("materials");
    if (!m.node.IsMap()) m.fail("expected a mapping of name: {deformability, sensitivity}");
    std::set<std::string> seen;
    for (const auto& kv : m.node) {
      const std::string name = kv.first.as<std::string>();
      if (!seen.insert(name).second) Field{kv.first, m.file, m.path + "." + name}.fail("duplicate key");
      if (name == "rigid") m.child(name).fail("'rigid' is built in and cannot be redefined");
      c.materials[name] = parse_material_body(m.child(name));
    }
  }

  // variants: named material overrides, applied before objects and robot resolve their materials
  std::optional<Material> robot_override, core_override;
  if (top.has("variants")) {
    Field vs = top.child("variants");
    if (!vs.node.IsMap()) vs.fail("expected a mapping of variant name: {robot, core, materials}");
    for (const auto& kv : vs.node) {
      const std::string name = kv.first.as<std::string>();
      c.variants.push_back(name);
      Field v = vs.child(name);
      v.expect_map({"robot", "core", "materials"});
      std::map<std::string, Material> overrides;
      if (v.has("materials")) {
        Field m = v.child("materials");
        if (!m.node.IsMap()) m.fail("expected a mapping of material name: material");
        for (const auto& mk : m.node) {
          const std::string mname = mk.first.as<std::string>();
          if (!c.materials.count(mname))
            m.child(mname).fail("overrides material '" + mname + "', which is not defined");
          overrides[mname] = parse_material_ref(m.child(mname), c.materials);
        }
      }
      std::optional<Material> r, k;
      if (v.has("robot")) r = parse_material_ref(v.child("robot"), c.materials);
      if (v.has("core")) k = parse_material_ref(v.child("core"), c.materials);
      if (name == variant) {
        for (const auto& [mname, mat] : overrides) c.materials[mname] = mat;
        robot_override = r;
        core_override = k;
      }
    }
  }
  if (!variant.empty()) {
    if (std::find(c.variants.begin(), c.variants.end(), variant) == c.variants.end()) {
      std::string known;
      for (const auto& v : c.variants) known += (known.empty() ? "" : ", ") + v;
      throw Error(format_error(path, "variants",
                               "unknown variant '" + variant + "' (known: " + (known.empty() ? "none" : known) + ")"));
    }
    c.variant = variant;
  }

  if (top.has("environment")) {
    Field env = top.child("environment");
    if (!env.node.IsSequence()) env.fail("expected a list of objects");
    std::set<std::string> names;
    for (std::size_t i = 0; i < env.node.size(); ++i) {
      Field o = env.item(i);
      o.expect_map({"name", "shape", "size", "radius", "height", "mesh", "scale", "pose", "material",
                    "sensitivity_profile", "padding"});
      EnvironmentObject obj;
      obj.name = o.has("name") ? o.child("name").string() : "object" + std::to_string(i);
      if (!names.insert(obj.name).second) o.child("name").fail("duplicate object name '" + obj.name + "'");
      obj.shape = parse_shape(o, base_dir, {});
      if (o.has("pose")) obj.pose = parse_pose(o.child("pose"));
      obj.material = parse_material_ref(required(o, "material"), c.materials);
      if (o.child("material").node.IsScalar()) obj.material_name = o.child("material").node.Scalar();
      if (o.has("sensitivity_profile")) {
        Field p = o.child("sensitivity_profile");
        p.expect_map({"surface", "core", "depth"});
        SensitivityProfile prof;
        prof.surface = required(p, "surface").number(0.0, 1e30);
        prof.core = required(p, "core").number(0.0, 1e30);
        prof.depth = required(p, "depth").number(1e-9, kBig);
        obj.sensitivity_profile = prof;
      }
      if (o.has("padding")) {
        Field p = o.child("padding");
        p.expect_map({"distance", "deformability", "sensitivity"});
        Padding pad;
        pad.distance = required(p, "distance").number(1e-9, kBig);
        if (p.has("deformability")) pad.deformability = p.child("deformability").number(0.0, 1.0);
        if (p.has("sensitivity")) pad.sensitivity = p.child("sensitivity").number(0.0, 1e30);
        obj.padding = pad;
      }
      c.environment.push_back(std::move(obj));
    }
  }

  {
    Field r = required(top, "robot");
    r.expect_map({"shape", "size", "radius", "height", "mesh", "scale", "material", "core"});
    c.robot.shape = parse_shape(r, base_dir, {});
    c.robot.material = parse_material_ref(required(r, "material"), c.materials);
    if (r.has("core")) {
      Field k = r.child("core");
      k.expect_map({"shape", "size", "radius", "height", "mesh", "scale", "pose", "material"});
      c.robot.has_core = true;
      c.robot.core_shape = parse_shape(k, base_dir, {});
      if (k.has("pose")) c.robot.core_pose = parse_pose(k.child("pose"));
      if (k.has("material")) c.robot.core_material = parse_material_ref(k.child("material"), c.materials);
    }
  }

  if (robot_override) c.robot.material = *robot_override;
  if (core_override) c.robot.core_material = *core_override;
  c.start = parse_pose(required(top, "start"));
  c.goal = parse_pose(required(top, "goal"));

  if (top.has("planner")) {
    Field p = top.child("planner");
    p.expect_map({"name", "seed", "time_limit", "params"});
    if (p.has("name")) c.planner.name = p.child("name").string();
    if (p.has("seed")) c.planner.seed = (unsigned long long)p.child("seed").integer(0, (1LL << 53));
    if (p.has("time_limit")) c.planner.time_limit = p.child("time_limit").number(1e-6, 1e7);
    if (p.has("params")) {
      Field params = p.child("params");
      if (!params.node.IsMap()) params.fail("expected a mapping of parameter: value");
      for (const auto& kv : params.node) {
        const std::string key = kv.first.as<std::string>();
        Field v = params.child(key);
        if (!v.node.IsScalar()) v.fail("expected a scalar value, got '" + v.text() + "'");
        c.planner.params[key] = v.node.Scalar();
      }
    }
  }

  if (top.has("validation")) {
    Field v = top.child("validation");
    static const std::set<std::string> extra = {
        "angular_speed", "density",  "damping",     "solver_iterations", "friction",         "margin",
        "gravity",       "implicit", "settle_time", "settle_speed",      "divergence_speed", "divergence_distance",
        "max_sim_time",  "max_tets"};
    std::set<std::string> allowed = {"server", "world",         "time_step",    "substeps",
                                     "speed",  "young_modulus", "poisson_ratio"};
    allowed.insert(extra.begin(), extra.end());
    v.expect_map(allowed);
    for (const std::string& key : extra) {
      if (!v.has(key)) continue;
      Field f = v.child(key);
      if (key == "implicit") {
        const std::string b = f.string();
        if (b != "true" && b != "false") f.fail("expected true or false, got '" + b + "'");
        c.validation.settings[key] = b;
      } else {
        f.number(0.0, 1e12);  // finite, not NaN, not negative; the validator checks each range
        c.validation.settings[key] = f.node.Scalar();
      }
    }
    if (v.has("server")) c.validation.server = v.child("server").string();
    if (v.has("world")) {
      c.validation.world = v.child("world").string();
      if (c.validation.world != "fem" && c.validation.world != "classic")
        v.child("world").fail("unknown world '" + c.validation.world + "' (expected fem or classic)");
    }
    if (v.has("time_step")) c.validation.time_step = v.child("time_step").number(1e-6, 1.0);
    if (v.has("substeps")) c.validation.substeps = int(v.child("substeps").integer(1, 1000));
    if (v.has("speed")) c.validation.speed = v.child("speed").number(1e-6, 100.0);
    if (v.has("young_modulus")) c.validation.young_modulus = v.child("young_modulus").number(1e-3, 1e12);
    if (v.has("poisson_ratio")) c.validation.poisson_ratio = v.child("poisson_ratio").number(0.0, 0.499);
  }
  if (top.has("calibration")) {
    Field k = top.child("calibration");
    k.expect_map({"file", "scale", "unit"});
    if (k.has("file") && (k.has("scale") || k.has("unit")))
      k.fail("give either file (a calibration.yaml) or scale and unit, not both");
    if (k.has("file")) {
      Field f = k.child("file");
      c.calibration.file = f.string();
      fs::path p(c.calibration.file);
      if (p.is_relative()) p = fs::path(base_dir) / p;
      c.calibration.file_resolved = p.lexically_normal().string();
      if (!fs::is_regular_file(c.calibration.file_resolved))
        f.fail("calibration file not found: " + c.calibration.file_resolved);
    }
    if (k.has("scale")) {
      c.calibration.scale = k.child("scale").number(0.0, 1e30);
      c.calibration.has_scale = true;
    }
    if (k.has("unit")) c.calibration.unit = k.child("unit").string();
  }
  if (top.has("passages")) {
    Field ps = top.child("passages");
    if (!ps.node.IsSequence()) ps.fail("expected a list of {name, position}");
    for (std::size_t i = 0; i < ps.node.size(); ++i) {
      Field f = ps.item(i);
      f.expect_map({"name", "position"});
      Passage p;
      p.name = required(f, "name").string();
      p.position = required(f, "position").vec3(-kBig, kBig);
      for (const auto& q : c.passages)
        if (q.name == p.name) f.child("name").fail("duplicate passage name '" + p.name + "'");
      c.passages.push_back(p);
    }
  }
  if (top.has("sdf")) {
    Field s = top.child("sdf");
    s.expect_map({"exact_band"});
    if (s.has("exact_band")) c.sdf_exact_band = s.child("exact_band").number(0.0, 100.0);
  }
  return c;
}

ScenarioConfig load_scenario(const std::string& path, const std::string& variant) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": file not found");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a directory, expected a scenario .yaml file");
  return parse_scenario(read_file(path), path, variant);
}

}  // namespace pliant::core
