// calibration_plots.h — the two calibration plots of `pliant calibrate --plot` and `pliant pipeline`:
// measured vs planned totals with the fit line (held-out samples marked), and calibrated planned vs
// measured volume loss along the trajectory with the largest measured loss.
#pragma once

#include <string>
#include <vector>

#include "pliant/core/calibration.h"
#include "pliant/core/scenario.h"
#include "pliant/core/trajectory.h"

namespace pliant::tools {

/// @brief Write PREFIX_scatter.png and PREFIX_trajectory.png; `trajectories[i]` belongs to `samples[i]`.
void write_plots(const std::string& prefix, const core::CalibrationFile& file,
                 const std::vector<core::CalibrationSample>& samples,
                 const std::vector<core::TrajectoryFile>& trajectories, const core::World& world);

}  // namespace pliant::tools
