// settings.cpp — the validator's setting table: one row per ReplayConfig field with its type, range,
// unit and meaning. Parsing (`--set`, request settings, the scenario's `validation` section), range
// checks, defaults, ServerInfo and the result JSON all read this table.
#include <cmath>
#include <cstdio>
#include <type_traits>
#include <variant>

#include "pliant/core/error.h"
#include "pliant/core/text.h"
#include "pliant/sim_validator/replay.h"
#include "settings_table.h"

namespace pliant::sim_validator {

using core::Error;
using core::format_error;

const char* to_string(WorldKind w) { return w == WorldKind::Fem ? "fem" : "classic"; }

WorldKind world_kind_from_string(const std::string& s) {
  if (s == "fem") return WorldKind::Fem;
  if (s == "classic") return WorldKind::Classic;
  throw Error(format_error("validation", "world", "unknown world '" + s + "' (expected fem or classic)"));
}

namespace detail {

std::string shortest(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

const std::vector<Field>& fields() {
  using C = ReplayConfig;
  static const std::vector<Field> t = {
      {"world", "", "fem: Neo-Hookean FEM world; classic: edge-link soft bodies (mangle, for comparison)", 0, 0,
       &C::world},
      {"time_step", "s", "seconds per Bullet step", 1e-6, 0.1, &C::time_step},
      {"substeps", "", "Bullet steps per frame (progress, garbage collection)", 1, 1000, &C::substeps},
      {"solver_iterations", "", "cap of Bullet's Krylov iterations per FEM step (Bullet's own: 300)", 1, 10000,
       &C::solver_iterations},
      {"speed", "m/s", "towing speed along the path", 1e-6, 100, &C::speed},
      {"young_modulus", "Pa", "Young's modulus of every soft body", 1e-3, 1e12, &C::young_modulus},
      {"poisson_ratio", "", "Poisson's ratio of every soft body", 0, 0.499, &C::poisson_ratio},
      {"angular_speed", "rad/s", "rotation speed limit; 0 = speed / robot radius", 0, 1e3, &C::angular_speed},
      {"density", "kg/m^3", "soft-body density; 0 = automatic mass scaling (lightest stable)", 0, 1e7, &C::density},
      {"damping", "", "Neo-Hookean (Rayleigh) damping coefficient", 0, 10, &C::damping},
      {"damping_ratio", "", "mass-proportional damping, fraction of critical for the lowest mode (0 = off)", 0, 10,
       &C::damping_ratio},
      {"friction", "", "soft-body dynamic friction", 0, 1, &C::friction},
      {"margin", "voxels", "soft collision margin", 1e-3, 2, &C::margin},
      {"rigid_inset", "", "inset rigid shapes by the collision margin (contact at the planner's surfaces)", 0, 0,
       &C::rigid_inset},
      {"tearing", "", "tets stretched past tear_stretch leave the mesh; their rest volume counts as lost", 0, 0,
       &C::tearing},
      {"tear_stretch", "", "largest principal stretch above which a tet tears (foam elongation at break)", 1.01, 100,
       &C::tear_stretch},
      {"active_margin", "voxels", "simulate soft voxels within this distance of the swept robot; 0 = all", 0, 1e4,
       &C::active_margin},
      {"gravity", "m/s^2", "gravity along -z (the planner has none)", -1e3, 1e3, &C::gravity},
      {"implicit", "", "implicit (backward Euler) elasticity", 0, 0, &C::implicit},
      {"hold_time", "s", "at each waypoint, hold the robot until nodes are slower than settle_speed, at most this long",
       0, 60, &C::hold_time},
      {"hold_tolerance", "", "… or until the volume lost changes by less than this fraction per frame (0 = off)", 0, 1,
       &C::hold_tolerance},
      {"settle_time", "s", "seconds simulated after the path with the robot held at the goal", 0, 600, &C::settle_time},
      {"settle_speed", "m/s", "settling ends once every node is slower", 0, 1e3, &C::settle_speed},
      {"divergence_speed", "m/s", "a node faster than this means the replay diverged", 1e-3, 1e6, &C::divergence_speed},
      {"divergence_distance", "m", "a node this far outside the grid means the replay diverged", 1e-3, 1e6,
       &C::divergence_distance},
      {"max_sim_time", "s", "refuse paths whose tow takes longer (simulated seconds)", 1e-3, 1e6, &C::max_sim_time},
      {"max_tets", "", "refuse scenes with more tetrahedra", 6, 5e7, &C::max_tets},
  };
  return t;
}

const char* type_of(const Field& f) {
  switch (f.member.index()) {
    case 0:
      return "number";
    case 1:
    case 2:
      return "integer";
    case 3:
      return "bool";
    default:
      return "choice";
  }
}

std::string text_of(const Field& f, const ReplayConfig& c) {
  return std::visit(
      [&](auto m) -> std::string {
        using T = std::decay_t<decltype(c.*m)>;
        if constexpr (std::is_same_v<T, double>)
          return shortest(c.*m);
        else if constexpr (std::is_same_v<T, bool>)
          return c.*m ? "true" : "false";
        else if constexpr (std::is_same_v<T, WorldKind>)
          return to_string(c.*m);
        else
          return std::to_string(c.*m);
      },
      f.member);
}

}  // namespace detail

namespace {
using detail::Field;
using detail::fields;

void check_range(const Field& f, const ReplayConfig& c) {
  std::visit(
      [&](auto m) {
        using T = std::decay_t<decltype(c.*m)>;
        if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int> || std::is_same_v<T, std::size_t>) {
          const double v = double(c.*m);
          if (!std::isfinite(v) || v < f.lo || v > f.hi)
            throw Error(format_error("validation", f.name,
                                     "must be in [" + detail::shortest(f.lo) + ", " + detail::shortest(f.hi) + "]" +
                                         (*f.unit ? std::string(" ") + f.unit : std::string()) + ", got " +
                                         detail::text_of(f, c)));
        }
      },
      f.member);
}

void parse_into(const Field& f, ReplayConfig& c, const std::string& value) {
  std::visit(
      [&](auto m) {
        using T = std::decay_t<decltype(c.*m)>;
        if constexpr (std::is_same_v<T, double>) {
          double v = 0;
          if (!core::parse_double(value, v) || !std::isfinite(v))
            throw Error(format_error("validation", f.name, "'" + value + "' is not a finite number"));
          c.*m = v;
        } else if constexpr (std::is_same_v<T, bool>) {
          if (value == "true" || value == "1")
            c.*m = true;
          else if (value == "false" || value == "0")
            c.*m = false;
          else
            throw Error(format_error("validation", f.name, "expected true or false, got '" + value + "'"));
        } else if constexpr (std::is_same_v<T, WorldKind>) {
          c.*m = world_kind_from_string(value);
        } else {
          long long v = 0;
          if (!core::parse_int(value, v) || v < 0 || v > 100000000)
            throw Error(format_error("validation", f.name, "'" + value + "' is not an integer in [0, 1e8]"));
          c.*m = T(v);
        }
      },
      f.member);
}
}  // namespace

const std::vector<SettingInfo>& setting_table() {
  static const std::vector<SettingInfo> t = [] {
    std::vector<SettingInfo> out;
    const ReplayConfig defaults;
    for (const Field& f : fields()) {
      SettingInfo s;
      s.name = f.name;
      s.type = detail::type_of(f);
      s.unit = f.unit;
      s.doc = f.doc;
      s.default_value = detail::text_of(f, defaults);
      if (s.type == "choice")
        s.range = "fem or classic";
      else if (s.type == "bool")
        s.range = "true or false";
      else
        s.range = "[" + detail::shortest(f.lo) + ", " + detail::shortest(f.hi) + "]";
      out.push_back(s);
    }
    return out;
  }();
  return t;
}

void validate_config(const ReplayConfig& c) {
  for (const Field& f : fields()) check_range(f, c);
}

std::vector<std::string> setting_names() {
  std::vector<std::string> n;
  for (const Field& f : fields()) n.push_back(f.name);
  return n;
}

std::vector<std::pair<std::string, std::string>> setting_values(const ReplayConfig& c) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Field& f : fields()) out.emplace_back(f.name, detail::text_of(f, c));
  return out;
}

void apply_setting(ReplayConfig& c, const std::string& key, const std::string& value) {
  for (const Field& f : fields()) {
    if (key != f.name) continue;
    parse_into(f, c, value);
    check_range(f, c);
    return;
  }
  std::string known;
  for (const auto& n : setting_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error(format_error("validation", key, "unknown setting (known: " + known + ")"));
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

}  // namespace pliant::sim_validator
