// calibration.h — scaling planned Eq. 1 cost into measured volume loss (paper §IV-B.4, §IV-D).
// A calibration sample pairs one trajectory (planned Eq. 1 cost per waypoint) with its validation
// result (measured tetrahedral volume loss per waypoint, m³). Three fits turn samples into scales:
// the paper's mean of per-waypoint ratios, least squares through the origin on trajectory totals,
// and one non-negative scale per environment material. The calibration file (calibration.yaml,
// docs/formats.md) records the scales, the fit statistics and the scenario and validator settings
// it is valid for.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "pliant/core/scenario.h"
#include "pliant/core/trajectory.h"

namespace pliant::core {

// ---------------------------------------------------------------------------------------------
// Planned cost per environment material

/// @brief Which environment material each voxel's Eq. 1 cost is charged to.
/// A voxel inside one or more environment objects belongs to the most rigid of them (smallest
/// deformability, the first in file order on a tie), as build_world resolves overlaps; its label is
/// the object's material name as written in the scenario (`foam`, `rigid`), or the object's name
/// when the material is given inline. A voxel with material but inside no object is virtual padding
/// (label `padding`). Robot points outside the grid under `grid.outside: rigid` are charged to
/// `outside`. Free voxels have no label.
struct MaterialLabels {
  static constexpr std::uint16_t kNone = 0xffff;
  std::vector<std::string> names;    ///< label index -> name (sorted, unique)
  std::vector<std::uint16_t> voxel;  ///< per voxel: label index, or kNone
  std::uint16_t outside = kNone;     ///< label of robot points outside the grid (rigid policy)
};

/// @brief Label every voxel of the world (voxelizes each environment object on the world grid).
MaterialLabels label_materials(const World& world);

/// @brief Eq. 1 cost of the robot at `pose`, summed per material label (scalar reference: point by
/// point in double precision from the grid's D and S). The entries add up to CostField::evaluate(pose)
/// up to float rounding; NaN entries mark infeasible points.
std::vector<double> material_costs(const World& world, const MaterialLabels& labels, const Eigen::Isometry3d& pose);

// ---------------------------------------------------------------------------------------------
// Samples

/// @brief One trajectory with its validation. Totals are sums over waypoints: `planned_total` in
/// Eq. 1 cost units (the trajectory's totals.deformation), `measured_total_m3` in m³ (the result's
/// totals.volume_lost_sum_m3); a calibrated total k·planned_total is therefore in m³ too.
struct CalibrationSample {
  std::string id;  ///< unique name; the held-out split sorts by it
  std::string planner;
  unsigned long long seed = 0;
  /// "ok" (usable) | "diverged" | "cancelled" (replay statuses) | "failed" (no result: server
  /// error, crashed replay) | "invalid" (non-finite planned cost, incomplete result).
  std::string status = "ok";
  std::string reason;                                     ///< why the sample is not usable; empty when ok
  std::vector<std::size_t> waypoint_index;                ///< trajectory waypoint of each entry below
  std::vector<double> planned;                            ///< Eq. 1 cost per waypoint (from the trajectory)
  std::vector<double> measured_m3;                        ///< robot + environment volume lost per waypoint, m³
  double planned_total = 0.0;                             ///< Σ planned
  double measured_total_m3 = 0.0;                         ///< Σ measured_m3
  std::map<std::string, double> planned_by_material;      ///< Σ over waypoints of material_costs, by label
  std::map<std::string, std::string> validator_settings;  ///< the result's `settings` (validator_settings_text)
  bool usable() const { return status == "ok"; }
};

/// @brief The `settings` object of a validation result JSON as name -> text: strings as they are,
/// numbers and booleans as JSON writes them (shortest round-trip form, e.g. 0.004166666666666667).
/// Settings are compared in this form. @throws Error when the JSON has no settings object.
std::map<std::string, std::string> validator_settings_text(const std::string& validation_json);

/// @brief Pair a trajectory with its validation result JSON (format "pliant.validation"): waypoint i
/// of the result (field `index`) is trajectory waypoint `index`; measured = robot_volume_lost_m3 +
/// env_volume_lost_m3. A result whose status is not ok gives a sample with that status and the
/// result's message as reason; a planned cost that is not finite gives status "invalid".
/// @throws Error (naming `id`) when the JSON is malformed, not a validation result, or for another scenario.
CalibrationSample make_sample(const TrajectoryFile& trajectory, const std::string& validation_json, const World& world,
                              const MaterialLabels& labels, const std::string& id);
/// @brief Same, labelling the world's materials first (use the other overload for many samples).
CalibrationSample make_sample(const TrajectoryFile& trajectory, const std::string& validation_json, const World& world,
                              const std::string& id);
/// @brief A sample whose validation produced no result (status "failed", the reason as given).
CalibrationSample failed_sample(const TrajectoryFile& trajectory, const std::string& id, const std::string& reason);

// ---------------------------------------------------------------------------------------------
// Fits (building blocks; run_calibration combines them)

/// @brief R² = 1 − SS_res / SS_tot with SS_res = Σ (measured − predicted)², SS_tot = Σ (measured −
/// mean(measured))². NaN when there are fewer than 2 values or SS_tot is 0 (undefined).
double r_squared(const std::vector<double>& predicted, const std::vector<double>& measured);

/// @brief Least squares through the origin: k = Σ p·m / Σ p². @throws Error when Σ p² is 0 or a value is not finite.
double fit_through_origin(const std::vector<double>& planned, const std::vector<double>& measured);

/// @brief The paper's calibration (§IV-B.4): mean of measured/planned over the pairs with planned > 0.
/// @throws Error when no pair has planned > 0 or a value is not finite.
double fit_ratio_mean(const std::vector<double>& planned, const std::vector<double>& measured,
                      std::size_t* pairs_used = nullptr);

/// @brief Non-negative least squares: argmin ‖A x − b‖₂ subject to x ≥ 0 (Lawson–Hanson active set).
/// @throws Error when A has no columns, the sizes disagree or a value is not finite.
Eigen::VectorXd nnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b);

/// @brief Deterministic held-out split: the ids are sorted, n_held = round(fraction · n) of them, evenly
/// spaced (sorted positions ⌊(j + ½)·n / n_held⌋, j = 0 … n_held − 1), are held out; the others train.
/// Independent of the input order. Returns true per input position for held-out samples.
/// @throws Error when fraction is outside [0, 1), ids repeat, or no sample would be left to train on.
std::vector<bool> holdout_split(const std::vector<std::string>& ids, double fraction);

// ---------------------------------------------------------------------------------------------
// A full calibration

enum class CalibrationMethod {
  RatioMean,           ///< "ratio_mean": mean of per-waypoint measured/planned ratios (the paper's)
  TotalsLeastSquares,  ///< "totals_least_squares": k = Σ P·M / Σ P² over trajectory totals (default)
  PerMaterial,         ///< "per_material": one non-negative scale per material label (NNLS on totals)
};
const char* to_string(CalibrationMethod m);
/// @throws Error listing the known names.
CalibrationMethod calibration_method_from_string(const std::string& s);

/// @brief Statistics of one fit, on trajectory totals. R² is computed on the training samples; relative
/// errors |predicted − M| / M on the held-out samples, skipping (and counting) those with M = 0.
struct FitStats {
  bool available = false;  ///< false: the fit could not be made (`note` says why)
  std::string note;
  double scale = std::numeric_limits<double>::quiet_NaN();  ///< single scale (not per_material)
  std::map<std::string, double> material_scales;            ///< per_material only
  double r2 = std::numeric_limits<double>::quiet_NaN();
  std::size_t train = 0;                  ///< training samples
  std::size_t pairs = 0;                  ///< ratio_mean: waypoints with planned > 0 that were averaged
  std::size_t heldout = 0;                ///< held-out samples
  std::size_t heldout_zero_measured = 0;  ///< held-out samples with M = 0, not in the relative errors
  double heldout_mean_rel_error = std::numeric_limits<double>::quiet_NaN();
  double heldout_max_rel_error = std::numeric_limits<double>::quiet_NaN();
};

/// @brief A sample left out of the fits.
struct ExcludedSample {
  std::string id, status, reason;
};

/// @brief Input of run_calibration.
struct CalibrationRequest {
  std::vector<CalibrationSample> samples;
  double holdout_fraction = 0.5;  ///< share of the usable samples held out, [0, 1)
  CalibrationMethod method = CalibrationMethod::TotalsLeastSquares;
};

/// @brief Scales and fit statistics. Every fit is made on the training samples only; the chosen
/// method's scales are the ones applied (`scale`, and for per_material `material_scales`, with
/// `scale` = the totals least-squares scale for labels that had no planned cost in training).
struct CalibrationResult {
  CalibrationMethod method = CalibrationMethod::TotalsLeastSquares;
  std::string unit = "m^3";
  double scale = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, double> material_scales;
  FitStats ratio_mean, totals_least_squares, per_material;
  double holdout_fraction = 0.5;
  std::vector<std::string> train_ids, heldout_ids;  ///< sorted
  std::vector<ExcludedSample> excluded;
  std::size_t samples = 0;  ///< samples given, usable or not

  const FitStats& fit(CalibrationMethod m) const;
  /// @brief Calibrated value (m³) of a planned total, or of per-material planned totals for per_material.
  double predict_total(double planned_total, const std::map<std::string, double>& planned_by_material) const;
};

/// @brief Split, fit all three methods, evaluate them. Unusable samples are listed in `excluded`.
/// @throws Error when no sample is usable, a value is not finite, the chosen method cannot be fitted
/// (e.g. every planned total is 0), or the split leaves nothing to train on.
CalibrationResult run_calibration(const CalibrationRequest& request);

// ---------------------------------------------------------------------------------------------
// calibration.yaml

/// @brief Everything written to calibration.yaml (docs/formats.md).
struct CalibrationFile {
  std::string scenario_name;
  std::string scenario_variant;
  std::string scenario_sha256;                            ///< calibration_scenario_sha256 of the scenario calibrated
  std::map<std::string, std::string> validator_settings;  ///< the validation result's `settings`, as text
  CalibrationResult result;
  std::map<std::string, int> lines;  ///< key path -> 1-based line, filled by calibration_from_yaml
};

std::string calibration_to_yaml(const CalibrationFile& file);
/// @brief Strict parse: unknown keys, missing keys, NaN or negative scales are errors "FILE:LINE: key.path: problem".
CalibrationFile calibration_from_yaml(const std::string& text, const std::string& path);
CalibrationFile read_calibration(const std::string& path);

/// @brief SHA-256 a calibration is valid for: the scenario content hash (scenario_content_sha256) of
/// the scenario file with its top-level `calibration` entry removed — the bytes from the `calibration`
/// key up to the next top-level key (or the end of the file) — so that referring to a calibration
/// from the scenario does not invalidate it. Every other byte of the YAML and every mesh still counts.
std::string calibration_scenario_sha256(const ScenarioConfig& config);

/// @brief What a calibration is checked against when it is used.
struct CalibrationTarget {
  std::string scenario_path;
  std::string scenario_sha256;  ///< calibration_scenario_sha256 of the scenario in use
  std::string variant;
  std::map<std::string, std::string> validator_settings;  ///< the validator settings the scenario implies
};
/// @brief @throws Error "FILE:LINE: field: ..." naming both values when the scenario hash, the variant
/// or a validator setting differs.
void check_calibration(const CalibrationFile& file, const std::string& path, const CalibrationTarget& target);

/// @brief Calibrated cost (m³) of each waypoint: scale · cost, or for per_material Σ_label scale_label ·
/// material_costs (labels without a fitted scale use `scale`). NaN where the cost is not finite.
std::vector<double> calibrated_waypoint_costs(const CalibrationResult& calibration, const World& world,
                                              const std::vector<Waypoint>& waypoints);

}  // namespace pliant::core
