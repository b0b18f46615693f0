// pipeline_report.h — the calibration and report stage of `pliant pipeline`: per-variant calibration
// (core/calibration.h), results.json, results.csv, summary.md (Table I form), calibration.yaml and plots.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "pliant/core/scenario.h"
#include "pliant/core/trajectory.h"

namespace pliant::tools {

/// @brief One planned trajectory (or one planning run without a path) of a pipeline run.
struct PipelineEntry {
  std::string id;       ///< file stem under trajectories/ and validations/, unique
  std::string variant;  ///< "" = the scenario as written
  std::string group;    ///< Table I row: path class "C3" (astar) or the planner name
  std::string planner;
  unsigned long long seed = 0;
  bool has_seed = false;  ///< sampling runs; astar classes have none
  double p = -1.0;        ///< astar: lowest p of the class
  core::TrajectoryFile trajectory;
  /// "" = to validate; then "ok" | "diverged" | "cancelled" (replay) | "failed" (no result) |
  /// a planner status ("no_path", "timeout", …) for runs that found no path (not validated)
  std::string status;
  std::string reason;           ///< why the row is excluded; empty for ok
  std::string validation_json;  ///< the validation result, when there is one
  std::string server;
  int attempts = 0;
  double wall_time = 0.0;  ///< replay wall time
  // filled by write_pipeline_report (NaN = none)
  double planned = std::numeric_limits<double>::quiet_NaN();     ///< Σ waypoint Eq. 1 cost (totals.deformation)
  double simulated = std::numeric_limits<double>::quiet_NaN();   ///< Σ waypoint volume lost, m³
  double calibrated = std::numeric_limits<double>::quiet_NaN();  ///< the variant's calibration of `planned`, m³
  bool heldout = false;                                          ///< held out of the calibration fit
};

/// @brief Everything else the report needs.
struct PipelineReport {
  core::ScenarioConfig scenario;                     ///< the scenario as written (no variant)
  std::map<std::string, const core::World*> worlds;  ///< by variant
  bool sweep = false;
  double holdout = 0.5;
  std::vector<std::string> servers;
  double plan_s = 0.0, validate_s = 0.0;
};

/// @brief Calibrate each variant and write results.json, results.csv, summary.md, calibration
/// file(s) and plots into `dir`. A variant that cannot be calibrated (no usable validation, every
/// planned cost 0) is reported in summary.md and results.json, not an error.
void write_pipeline_report(const std::string& dir, std::vector<PipelineEntry>& entries, const PipelineReport& report,
                           bool quiet);

}  // namespace pliant::tools
