// trajectory.cpp — trajectory/result JSON (docs/formats.md), path totals, atomic file writes.
#include "pliant/core/trajectory.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>

#include "pliant/core/error.h"
#include "pliant/core/text.h"

namespace pliant::core {

using nlohmann::json;

PathTotals compute_totals(const std::vector<Waypoint>& wps, double robot_radius) {
  PathTotals t;
  t.waypoints = wps.size();
  for (std::size_t i = 0; i < wps.size(); ++i) {
    t.deformation += wps[i].cost;
    t.max_cost = std::max(t.max_cost, wps[i].cost);
    if (i == 0) continue;
    const double dl = (wps[i].pose.position - wps[i - 1].pose.position).norm();
    const double da = wps[i].pose.orientation.angularDistance(wps[i - 1].pose.orientation);
    t.length_m += dl;
    t.rotation_rad += da;
    t.cost_integral += 0.5 * (wps[i].cost + wps[i - 1].cost) * (dl + robot_radius * da);
  }
  return t;
}

namespace {
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

std::string trajectory_to_json(const TrajectoryFile& t) {
  json j;
  j["format"] = "pliant.trajectory";
  j["version"] = 1;
  json params = json::object();
  for (const auto& [k, v] : t.params) params[k] = v;
  j["planner"] = {{"name", t.planner}, {"params", params}};
  j["seed"] = t.seed;
  j["status"] = to_string(t.status);
  j["message"] = t.message;
  j["timing"] = {{"plan_s", t.plan_time}, {"build_s", t.build_time}};
  j["scenario"] = {{"path", t.scenario_path}, {"name", t.scenario_name}, {"sha256", t.scenario_sha256}};
  json stats = json::object();
  for (const auto& [k, v] : t.stats) stats[k] = num(v);
  j["stats"] = stats;
  json wps = json::array();
  for (std::size_t i = 0; i < t.waypoints.size(); ++i) {
    const auto& w = t.waypoints[i];
    const auto& q = w.pose.orientation;
    wps.push_back({{"position", {w.pose.position.x(), w.pose.position.y(), w.pose.position.z()}},
                   {"orientation", {q.w(), q.x(), q.y(), q.z()}},
                   {"cost", num(w.cost)}});
    if (t.calibration && i < t.calibration->waypoint_cost_m3.size())
      wps.back()["calibrated_cost_m3"] = num(t.calibration->waypoint_cost_m3[i]);
  }
  j["waypoints"] = wps;
  j["totals"] = {{"waypoints", t.totals.waypoints},
                 {"length_m", t.totals.length_m},
                 {"rotation_rad", t.totals.rotation_rad},
                 {"deformation", num(t.totals.deformation)},
                 {"cost_integral", num(t.totals.cost_integral)},
                 {"max_cost", num(t.totals.max_cost)}};
  if (t.calibration) {
    j["totals"]["calibrated_deformation_m3"] = num(t.calibration->total_m3);
    j["calibration"] = {{"source", t.calibration->source},
                        {"method", t.calibration->method},
                        {"scale", num(t.calibration->scale)},
                        {"unit", "m^3"}};
  }
  return j.dump(2) + "\n";
}

namespace {
[[noreturn]] void bad(const std::string& path, const std::string& field, const std::string& msg) {
  throw Error(format_error(path, field, msg));
}
const json& need(const json& j, const char* key, const std::string& path, const std::string& prefix) {
  if (!j.is_object() || !j.contains(key)) bad(path, prefix + key, "required field is missing");
  return j.at(key);
}
double need_number(const json& j, const std::string& path, const std::string& field) {
  if (!j.is_number()) bad(path, field, "expected a number, got " + j.dump());
  const double v = j.get<double>();
  if (!std::isfinite(v)) bad(path, field, "must be finite");
  return v;
}
}  // namespace

TrajectoryFile trajectory_from_json(const std::string& text, const std::string& path) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    bad(path, "", std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object()) bad(path, "", "expected a JSON object");
  if (need(j, "format", path, "") != "pliant.trajectory") bad(path, "format", "not a pliant trajectory file");
  if (need(j, "version", path, "") != 1) bad(path, "version", "unsupported version " + j["version"].dump());
  TrajectoryFile t;
  const json& pl = need(j, "planner", path, "");
  t.planner = need(pl, "name", path, "planner.").get<std::string>();
  if (pl.contains("params") && pl["params"].is_object())
    for (auto it = pl["params"].begin(); it != pl["params"].end(); ++it)
      t.params.emplace_back(it.key(), it.value().is_string() ? it.value().get<std::string>() : it.value().dump());
  t.seed = need(j, "seed", path, "").get<unsigned long long>();
  try {
    t.status = plan_status_from_string(need(j, "status", path, "").get<std::string>());
  } catch (const Error& e) {
    bad(path, "status", e.what());
  }
  if (j.contains("message") && j["message"].is_string()) t.message = j["message"].get<std::string>();
  if (j.contains("timing")) {
    t.plan_time = j["timing"].value("plan_s", 0.0);
    t.build_time = j["timing"].value("build_s", 0.0);
  }
  const json& sc = need(j, "scenario", path, "");
  t.scenario_path = need(sc, "path", path, "scenario.").get<std::string>();
  t.scenario_name = sc.value("name", std::string());
  t.scenario_sha256 = need(sc, "sha256", path, "scenario.").get<std::string>();
  if (j.contains("stats") && j["stats"].is_object())
    for (auto it = j["stats"].begin(); it != j["stats"].end(); ++it)
      t.stats[it.key()] = it.value().is_number() ? it.value().get<double>() : std::numeric_limits<double>::quiet_NaN();
  const json& wps = need(j, "waypoints", path, "");
  if (!wps.is_array()) bad(path, "waypoints", "expected an array");
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const std::string f = "waypoints[" + std::to_string(i) + "]";
    const json& w = wps[i];
    const json& p = need(w, "position", path, f + ".");
    const json& q = need(w, "orientation", path, f + ".");
    if (!p.is_array() || p.size() != 3) bad(path, f + ".position", "expected [x, y, z]");
    if (!q.is_array() || q.size() != 4) bad(path, f + ".orientation", "expected [w, x, y, z]");
    Waypoint wp;
    for (int a = 0; a < 3; ++a) wp.pose.position[a] = need_number(p[a], path, f + ".position");
    Eigen::Quaterniond quat(need_number(q[0], path, f + ".orientation"), need_number(q[1], path, f + ".orientation"),
                            need_number(q[2], path, f + ".orientation"), need_number(q[3], path, f + ".orientation"));
    if (std::abs(quat.norm() - 1.0) > 1e-6) bad(path, f + ".orientation", "quaternion is not unit length");
    wp.pose.orientation = quat.normalized();
    const json& c = need(w, "cost", path, f + ".");
    wp.cost = c.is_null() ? std::numeric_limits<double>::quiet_NaN() : need_number(c, path, f + ".cost");
    t.waypoints.push_back(wp);
  }
  if (j.contains("calibration")) {  // written by `pliant plan` with a calibration; older files have none
    const json& k = j["calibration"];
    TrajectoryCalibration cal;
    cal.source = need(k, "source", path, "calibration.").get<std::string>();
    cal.method = need(k, "method", path, "calibration.").get<std::string>();
    cal.scale = need_number(need(k, "scale", path, "calibration."), path, "calibration.scale");
    for (std::size_t i = 0; i < wps.size(); ++i) {
      const std::string f = "waypoints[" + std::to_string(i) + "].calibrated_cost_m3";
      const json& c = need(wps[i], "calibrated_cost_m3", path, "waypoints[" + std::to_string(i) + "].");
      cal.waypoint_cost_m3.push_back(c.is_null() ? std::numeric_limits<double>::quiet_NaN() : need_number(c, path, f));
      cal.total_m3 += cal.waypoint_cost_m3.back();
    }
    t.calibration = cal;
  }
  if (j.contains("totals") && j["totals"].is_object()) {
    const json& to = j["totals"];
    t.totals.waypoints = t.waypoints.size();
    auto g = [&](const char* k) { return to.contains(k) && to[k].is_number() ? to[k].get<double>() : 0.0; };
    t.totals.length_m = g("length_m");
    t.totals.rotation_rad = g("rotation_rad");
    t.totals.deformation = g("deformation");
    t.totals.cost_integral = g("cost_integral");
    t.totals.max_cost = g("max_cost");
  }
  return t;
}

void write_text_file_atomic(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(path + ": output directory does not exist");
  if (fs::is_directory(target, ec)) throw Error(path + ": is a directory, expected a file name");
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write file");
    out << text;
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      throw Error(path + ": write failed");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path + ": cannot replace file (" + ec.message() + ")");
  }
}

TrajectoryFile read_trajectory(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": file not found");
  return trajectory_from_json(read_file(path), path);
}

}  // namespace pliant::core
