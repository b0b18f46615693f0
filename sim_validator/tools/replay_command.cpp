// replay_command.cpp — `pliant-validator replay`: load the scenario, build the world, replay the
// trajectory in Bullet and write the validation result JSON atomically.
#include "replay_command.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "pliant/core/error.h"
#include "pliant/core/scenario.h"
#include "pliant/core/text.h"
#include "pliant/core/trajectory.h"
#include "pliant/sim_validator/replay.h"

namespace pliant::sim_validator::tools {

int run_replay(const ReplayOptions& o) {
  const core::ScenarioConfig sc = core::load_scenario(o.scenario, o.variant);
  ReplayConfig cfg = config_from_scenario(sc);
  for (const auto& [key, value] : core::parse_key_values(o.sets)) apply_setting(cfg, key, value);
  const core::TrajectoryFile traj = core::read_trajectory(o.trajectory);
  if (!o.output.empty()) {  // fail before a long simulation, not after it
    namespace fs = std::filesystem;
    const fs::path out(o.output);
    const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw core::Error(o.output + ": output directory does not exist");
    if (fs::is_directory(out, ec)) throw core::Error(o.output + ": is a directory, expected a file name");
  }
  const auto world = core::build_world(sc);
  int last_percent = -1;
  const ProgressCallback progress = [&](const ReplayProgress& p) {
    if (o.progress_fd >= 0) {
      char line[160];
      const int n = std::snprintf(line, sizeof line, "%zu %zu %.6f %zu %zu %s\n", p.step, p.total_steps, p.sim_time,
                                  p.waypoint, p.waypoints, p.phase);
      if (n > 0 && write(o.progress_fd, line, std::size_t(n)) < 0) return false;  // reader gone: stop
    }
    if (o.quiet || p.total_steps == 0) return true;
    const int percent = int(100.0 * double(p.step) / double(p.total_steps));
    if (percent / 10 != last_percent / 10) {
      std::fprintf(stderr, "\r%s %3d%%  waypoint %zu/%zu  sim %.2f s", p.phase, percent, p.waypoint, p.waypoints,
                   p.sim_time);
      last_percent = percent;
    }
    return true;
  };
  const ReplayResult r = replay(*world, traj, cfg, progress);
  if (!o.quiet) std::fprintf(stderr, "\n");
  if (!o.output.empty()) core::write_text_file_atomic(o.output, result_to_json(r));
  std::printf(
      "status %s  waypoints %zu  sim_cost %.6g m^3*m  max robot loss %.4g m^3  max env loss %.4g m^3  "
      "residual env %.4g m^3  steps %zu  sim %.2f s  wall %.2f s (%.1fx real time)\n",
      to_string(r.status), r.waypoints.size(), r.totals.sim_cost, r.totals.max_robot_volume_lost_m3,
      r.totals.max_env_volume_lost_m3, r.residual.env_volume_lost_m3, r.totals.steps, r.totals.sim_time,
      r.totals.wall_time, r.totals.real_time_factor);
  if (r.status != ReplayStatus::Ok) {
    std::fprintf(stderr, "pliant-validator: error: %s\n", r.message.c_str());
    return 3;
  }
  return 0;
}

int print_settings(bool markdown) {
  if (markdown) {
    std::printf("| key | type | range | unit | default | meaning |\n|---|---|---|---|---|---|\n");
    for (const SettingInfo& s : setting_table())
      std::printf("| `%s` | %s | %s | %s | %s | %s |\n", s.name.c_str(), s.type.c_str(), s.range.c_str(),
                  s.unit.c_str(), s.default_value.c_str(), s.doc.c_str());
  } else {
    for (const SettingInfo& s : setting_table())
      std::printf("%-20s %-8s %-18s %-8s %-22s %s\n", s.name.c_str(), s.type.c_str(), s.range.c_str(), s.unit.c_str(),
                  s.default_value.c_str(), s.doc.c_str());
  }
  return 0;
}

}  // namespace pliant::sim_validator::tools
