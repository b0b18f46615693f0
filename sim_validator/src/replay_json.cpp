// replay_json.cpp — the validation result JSON (format "pliant.validation", docs/formats.md).
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "pliant/sim_validator/replay.h"
#include "settings_table.h"

namespace pliant::sim_validator {

namespace {
using nlohmann::json;
json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

std::string result_to_json(const ReplayResult& r) {
  json j;
  j["format"] = "pliant.validation";
  j["version"] = 1;
  j["status"] = to_string(r.status);
  j["message"] = r.message;
  j["diverged_step"] = r.diverged_step >= 0 ? json(r.diverged_step) : json(nullptr);
  j["scenario"] = {{"name", r.scenario_name}, {"sha256", r.scenario_sha256}, {"variant", r.variant}};
  j["planner"] = r.planner;
  j["bullet"] = {{"version", r.bullet_version}, {"double_precision", bullet_double_precision()}};
  json settings = json::object();
  for (const detail::Field& f : detail::fields()) {
    const std::string type = detail::type_of(f), text = detail::text_of(f, r.config);
    if (type == "number")
      settings[f.name] = std::strtod(text.c_str(), nullptr);
    else if (type == "integer")
      settings[f.name] = std::stoll(text);
    else if (type == "bool")
      settings[f.name] = text == "true";
    else
      settings[f.name] = text;
  }
  j["settings"] = settings;
  j["robot"] = {{"hard", r.robot_hard},
                {"tets", r.robot_tets},
                {"nodes", r.robot_nodes},
                {"anchored_nodes", r.robot_anchored_nodes},
                {"rest_volume_m3", r.robot_rest_volume_m3}};
  j["density"] = r.density;
  j["mass_damping"] = r.mass_damping;
  j["environment"] = {{"soft_bodies", r.env_soft_bodies},
                      {"rigid_bodies", r.env_rigid_bodies},
                      {"tets", r.env_tets},
                      {"tets_total", r.env_tets_total},
                      {"active_rest_volume_m3", r.env_active_rest_volume_m3},
                      {"nodes", r.env_nodes},
                      {"pinned_nodes", r.env_pinned_nodes},
                      {"rest_volume_m3", r.env_rest_volume_m3}};
  json wps = json::array();
  for (const auto& m : r.waypoints)
    wps.push_back({{"index", m.index},
                   {"step", m.step},
                   {"sim_time", m.sim_time},
                   {"planned_cost", jnum(m.planned_cost)},
                   {"robot_volume_lost_m3", m.robot_volume_lost_m3},
                   {"robot_volume_lost_ratio", m.robot_volume_lost_ratio},
                   {"env_volume_lost_m3", m.env_volume_lost_m3},
                   {"env_volume_lost_ratio", m.env_volume_lost_ratio},
                   {"robot_volume_torn_m3", m.robot_volume_torn_m3},
                   {"env_volume_torn_m3", m.env_volume_torn_m3},
                   {"robot_torn_tets", m.robot_torn_tets},
                   {"env_torn_tets", m.env_torn_tets},
                   {"env_volume_lost_by_material", m.env_volume_lost_by_material},
                   {"robot_inverted_tets", m.robot_inverted_tets},
                   {"env_inverted_tets", m.env_inverted_tets},
                   {"penetration_m", m.penetration_m}});
  j["waypoints"] = wps;
  if (r.status == ReplayStatus::Ok) {
    const ResidualMeasure& s = r.residual;
    j["residual"] = {{"settle_time", s.settle_time},
                     {"settled", s.settled},
                     {"robot_volume_lost_m3", s.robot_volume_lost_m3},
                     {"robot_volume_lost_ratio", s.robot_volume_lost_ratio},
                     {"env_volume_lost_m3", s.env_volume_lost_m3},
                     {"env_volume_lost_ratio", s.env_volume_lost_ratio},
                     {"robot_volume_torn_m3", s.robot_volume_torn_m3},
                     {"env_volume_torn_m3", s.env_volume_torn_m3},
                     {"robot_inverted_tets", s.robot_inverted_tets},
                     {"env_inverted_tets", s.env_inverted_tets},
                     {"robot_max_displacement_m", s.robot_max_displacement_m},
                     {"env_max_displacement_m", s.env_max_displacement_m}};
  } else {
    j["residual"] = nullptr;
  }
  const ReplayTotals& t = r.totals;
  j["totals"] = {{"waypoints", r.waypoints.size()},
                 {"sim_cost", t.sim_cost},
                 {"robot_sim_cost", t.robot_sim_cost},
                 {"env_sim_cost", t.env_sim_cost},
                 {"volume_lost_sum_m3", t.volume_lost_sum_m3},
                 {"robot_volume_lost_sum_m3", t.robot_volume_lost_sum_m3},
                 {"env_volume_lost_sum_m3", t.env_volume_lost_sum_m3},
                 {"torn_volume_m3", t.torn_volume_m3},
                 {"max_robot_volume_lost_m3", t.max_robot_volume_lost_m3},
                 {"max_env_volume_lost_m3", t.max_env_volume_lost_m3},
                 {"max_penetration_m", t.max_penetration_m},
                 {"max_inverted_tets", t.max_inverted_tets},
                 {"steps", t.steps},
                 {"sim_time", t.sim_time},
                 {"wall_time", t.wall_time},
                 {"real_time_factor", t.real_time_factor}};
  return j.dump(2) + "\n";
}

}  // namespace pliant::sim_validator
