// plot.h — PNG plots: a Pareto sweep (length vs deformation, path classes labelled) and calibration
// plots (trajectory totals with the fit line; calibrated planned vs measured along a trajectory).
#pragma once

#include <string>
#include <vector>

#include "pliant/core/calibration.h"
#include "pliant/core/image.h"
#include "pliant/planners/sweep.h"

namespace pliant::tools {

core::Image plot_pareto(const planners::SweepResult& sweep, const std::string& title);

/// @brief Scatter of the usable samples' totals, planned Eq. 1 cost (x) vs measured volume lost
/// (y, cm³), the fitted line y = scale·x; held-out samples are drawn as rings, training ones as discs.
core::Image plot_calibration_totals(const std::vector<core::CalibrationSample>& samples,
                                    const core::CalibrationResult& calibration, const std::string& title);

/// @brief One trajectory along its waypoints: calibrated planned cost (`calibrated_m3`, one per
/// sample entry, e.g. from core::calibrated_waypoint_costs) and measured volume lost, both in cm³.
core::Image plot_calibration_trajectory(const core::CalibrationSample& sample, const std::vector<double>& calibrated_m3,
                                        const std::string& title);

}  // namespace pliant::tools
