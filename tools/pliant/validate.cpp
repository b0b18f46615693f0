// validate.cpp — `pliant validate TRAJ --server HOST:PORT -o result.json`: send a trajectory to a
// running pliant-validator (docs/protocol.md), show its progress, write the validation result.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "pliant/core/error.h"
#include "pliant/core/text.h"
#include "pliant/core/trajectory.h"
#include "pliant/sim_validator/client.h"

namespace pliant::tools {

using core::Error;
using core::format_error;

int run_validate(const ValidateOptions& o) {
  if (!(o.timeout >= 0.0) || !std::isfinite(o.timeout))
    throw Error(format_error("--timeout", std::to_string(o.timeout), "must be a finite number >= 0"));
  std::error_code missing;
  if (!std::filesystem::is_regular_file(o.trajectory, missing)) throw Error(o.trajectory + ": file not found");
  const std::string trajectory_json = core::read_file(o.trajectory);
  const core::TrajectoryFile traj = core::trajectory_from_json(trajectory_json, o.trajectory);  // checked locally first
  std::string server = o.server;
  if (server.empty()) {  // the scenario's validation.server, when the scenario is readable here
    std::error_code ec;
    if (std::filesystem::is_regular_file(traj.scenario_path, ec))
      server = core::load_scenario(traj.scenario_path, o.variant).validation.server;
    if (server.empty())
      throw Error(format_error(
          "--server", "", "give the validator's HOST:PORT (or set validation.server in " + traj.scenario_path + ")"));
  }
  sim_validator::ValidateRequest req;
  req.trajectory_json = trajectory_json;
  req.scenario_path = o.scenario.empty() ? traj.scenario_path : o.scenario;
  req.variant = o.variant;
  for (const auto& [k, v] : core::parse_key_values(o.sets)) req.settings[k] = v;
  req.timeout_s = o.timeout;

  sim_validator::Client client(server);
  int last = -1;
  const auto progress = [&](const sim_validator::ValidateProgress& p) {
    if (o.quiet) return true;
    if (p.phase == "queued") {
      std::fprintf(stderr, "\rqueued on %s", server.c_str());
    } else if (p.total_steps > 0) {
      const int percent = int(100.0 * double(p.step) / double(p.total_steps));
      if (percent != last)
        std::fprintf(stderr, "\r%-6s %3d%%  waypoint %llu/%llu  sim %.2f s", p.phase.c_str(), percent,
                     (unsigned long long)p.waypoint, (unsigned long long)p.waypoints, p.sim_time);
      last = percent;
    }
    return true;
  };
  const sim_validator::ValidateResult r = client.validate(req, progress, o.timeout > 0.0 ? o.timeout + 5.0 : 0.0);
  if (!o.quiet && r.progress_messages > 0) std::fprintf(stderr, "\n");
  if (!r.ok()) throw Error(format_error("server " + server, r.code_name, r.error));
  if (!o.output.empty()) core::write_text_file_atomic(o.output, r.result_json);
  std::printf(
      "status %s  waypoints %llu  sim_cost %.6g m^3*m  max robot loss %.4g m^3  max env loss %.4g m^3  "
      "sim %.2f s  wall %.2f s\n",
      r.status.c_str(), (unsigned long long)r.waypoints, r.sim_cost, r.max_robot_volume_lost_m3,
      r.max_env_volume_lost_m3, r.sim_time, r.wall_time);
  if (r.status != "ok") {
    std::fprintf(stderr, "pliant: error: validation %s: %s\n", r.status.c_str(), r.message.c_str());
    return 3;
  }
  return 0;
}

}  // namespace pliant::tools
