// local_replay.h — in-process validation for `pliant calibrate`: Bullet replays, each in a forked
// child process, several at once. Bullet keeps file-static state (the soft-soft contact shuffle, see
// reset_bullet_seed in sim_validator/src/replay.cpp), so replays in threads of one process are not
// reproducible; a fresh child per replay is, and a crashing replay cannot take the run down.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pliant/core/scenario.h"
#include "pliant/core/trajectory.h"
#include "pliant/sim_validator/replay.h"

namespace pliant::tools {

/// @brief Outcome of one replay: the validation result JSON, or why there is none.
struct LocalReplayOutcome {
  bool ok = false;
  std::string result_json;  ///< format "pliant.validation" (any status) when ok
  std::string error;        ///< the replay's error (core::Error) or how the child ended, when not ok
};

/// @brief Called after each replay with (done, total).
using LocalReplayProgress = std::function<void(std::size_t, std::size_t)>;

/// @brief Replay every trajectory in `world` with `config`, `jobs` children at a time (0 = one per
/// core). Outcomes in trajectory order; the same inputs give the same results whatever `jobs` is.
std::vector<LocalReplayOutcome> replay_in_children(const core::World& world,
                                                   const std::vector<core::TrajectoryFile>& trajectories,
                                                   const sim_validator::ReplayConfig& config, unsigned jobs,
                                                   const LocalReplayProgress& progress = {});

/// @brief The validator settings `config` stands for, as a validation result reports them
/// (core::validator_settings_text of its `settings`): what a calibration is checked against.
std::map<std::string, std::string> reported_settings(const sim_validator::ReplayConfig& config);

}  // namespace pliant::tools
