// replay_command.h — `pliant-validator replay`: one-shot replay of a trajectory, no server.
#pragma once

#include <string>
#include <vector>

namespace pliant::sim_validator::tools {

/// @brief Options of `pliant-validator replay SCENARIO TRAJ -o result.json`.
struct ReplayOptions {
  std::string scenario;
  std::string trajectory;
  std::string output;             ///< result JSON path, empty = none
  std::string variant;            ///< scenario variant the trajectory was planned with
  std::vector<std::string> sets;  ///< key=value overrides of the validation settings
  bool quiet = false;
  int progress_fd = -1;  ///< write "step total sim_time waypoint waypoints phase" lines here
};

/// @brief Run the replay; returns the exit status (0 ok, 3 diverged or cancelled).
/// @throws core::Error for bad input (printed by main as one line).
int run_replay(const ReplayOptions& o);
/// @brief Print the setting table (plain or as Markdown).
int print_settings(bool markdown);

}  // namespace pliant::sim_validator::tools
