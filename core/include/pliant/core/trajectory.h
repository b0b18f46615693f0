// trajectory.h — the trajectory/result file (JSON, docs/formats.md) and path measures.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pliant/core/planner.h"

namespace pliant::core {

/// @brief Path measures over waypoints.
struct PathTotals {
  std::size_t waypoints = 0;
  double length_m = 0.0;       ///< sum of translation distances
  double rotation_rad = 0.0;   ///< sum of rotation angles between consecutive waypoints
  double deformation = 0.0;    ///< sum of waypoint costs (Algorithm 1's DEFORM)
  double cost_integral = 0.0;  ///< trapezoid ∫ cost ds, ds = |Δp| + r·|Δθ| (r = robot radius)
  double max_cost = 0.0;
};
PathTotals compute_totals(const std::vector<Waypoint>& waypoints, double robot_radius);

/// @brief Calibrated cost of a trajectory (`pliant plan --calibration`): planned Eq. 1 cost in m³.
struct TrajectoryCalibration {
  std::string source;                    ///< the calibration file, or "scenario calibration.scale"
  std::string method;                    ///< ratio_mean | totals_least_squares | per_material | manual
  double scale = 0.0;                    ///< m³ per Eq. 1 cost unit (per_material: the totals least-squares scale)
  std::vector<double> waypoint_cost_m3;  ///< per waypoint (NaN where the cost is not finite)
  double total_m3 = 0.0;                 ///< Σ waypoint_cost_m3: calibrated totals.deformation
};

/// @brief Everything written to a trajectory file.
struct TrajectoryFile {
  std::string planner;
  std::vector<std::pair<std::string, std::string>> params;
  unsigned long long seed = 0;
  PlanStatus status = PlanStatus::NoPath;
  std::string message;
  double plan_time = 0.0;
  double build_time = 0.0;
  std::string scenario_path;
  std::string scenario_name;
  std::string scenario_sha256;
  std::map<std::string, double> stats;
  std::vector<Waypoint> waypoints;
  PathTotals totals;
  std::optional<TrajectoryCalibration> calibration;  ///< present when planned with a calibration
};

std::string trajectory_to_json(const TrajectoryFile& t);
/// @brief @throws Error naming the file and field.
TrajectoryFile trajectory_from_json(const std::string& text, const std::string& path);
/// @brief Write atomically (temp file + rename) so a failed write never leaves a half file.
void write_text_file_atomic(const std::string& path, const std::string& text);
TrajectoryFile read_trajectory(const std::string& path);

}  // namespace pliant::core
