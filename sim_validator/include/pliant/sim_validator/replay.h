// replay.h — replay a planned trajectory in a Bullet soft-body simulation (paper §IV-D) and measure
// tetrahedral volume loss. Rigid environment objects become static Bullet shapes, soft ones FEM soft
// bodies built from their voxels (pinned where they rest on rigid parts), the robot a tet mesh of its
// voxels towed by a small kinematic core (or a kinematic rigid body when it is hard). No Bullet type
// appears in this header; the simulation lives in replay.cpp.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pliant/core/scenario.h"
#include "pliant/core/trajectory.h"

namespace pliant::sim_validator {

/// @brief Which Bullet soft-body world runs the replay.
enum class WorldKind {
  Fem,      ///< btDeformableMultiBodyDynamicsWorld, Neo-Hookean FEM (default)
  Classic,  ///< btSoftRigidDynamicsWorld, edge-length links only ("mangles"; for comparison)
};
const char* to_string(WorldKind w);
/// @brief Parse "fem" | "classic". @throws core::Error naming the value.
WorldKind world_kind_from_string(const std::string& s);

/// @brief Simulation settings. The first block comes from the scenario's `validation` section; the
/// rest are validator defaults. Every field is listed once, with its range and meaning, in the
/// setting table of settings.cpp, which drives parsing, range checks, defaults, ServerInfo and the
/// result JSON (docs/protocol.md prints the same table).
struct ReplayConfig {
  WorldKind world = WorldKind::Fem;
  double time_step = 1.0 / 240.0;  ///< seconds per Bullet step
  int substeps = 4;                ///< Bullet steps per frame (progress and garbage collection per frame)
  double speed = 0.2;              ///< towing speed along the path, m/s (measures are taken at rest)
  double young_modulus = 5.0e4;    ///< Pa
  double poisson_ratio = 0.3;      ///< [0, 0.499]

  double angular_speed = 0.0;  ///< rad/s; 0 = speed / robot radius
  /// kg/m³ of every soft body; 0 = automatic mass scaling, ρ = (λ + 2μ)·(time_step / voxel)², the
  /// lightest density at which explicit FEM steps stay stable (towing is quasi-static).
  double density = 0.0;
  double damping = 0.01;  ///< Neo-Hookean (Rayleigh, stiffness-proportional) damping coefficient
  /// Mass-proportional damping as a fraction of critical for the lowest elastic mode (dynamic
  /// relaxation): free node velocities decay as exp(−2ζω₀·t), ω₀ = π·c / L with c the P-wave speed
  /// and L the largest soft body's largest extent. Removes the ringing that mass scaling adds to a
  /// quasi-static tow; 0 = off.
  double damping_ratio = 1.0;
  int solver_iterations = 15;  ///< cap of Bullet's Krylov (CG/CR) iterations per FEM step
  double friction = 0.5;       ///< soft-body dynamic friction [0, 1]
  double margin = 0.25;        ///< soft collision margin, in voxels (toolchain: voxel scale)
  /// Inset every rigid shape (robot and environment) by the soft collision margin: Bullet keeps soft
  /// nodes `margin` away from a rigid surface, so without the inset a path at the planner's zero
  /// clearance would press the soft surface in by `margin` (docs/protocol.md, "Contact convention").
  bool rigid_inset = true;
  /// Tearing (environment bodies only): a tet whose largest principal stretch exceeds tear_stretch leaves the mesh: it
  /// exerts no more force and its whole rest volume counts as lost ("torn"). Nodes left with no intact tet stop
  /// colliding. Compression, even past inversion, is not a failure: Bullet's Neo-Hookean force
  /// restores inverted tets (docs/protocol.md, "Tearing").
  bool tearing = true;
  double tear_stretch = 2.0;  ///< largest principal stretch above which a tet tears (tension limit)
  /// Simulate only the soft voxels within this many voxels of the robot's swept volume (the rest of
  /// each soft body is dropped and the cut is pinned); 0 = whole bodies. docs/benchmarks.md measures
  /// the loss against whole-body replays.
  double active_margin = 0.0;
  double gravity = 0.0;   ///< m/s² along −z (the planner has no gravity; 0 by default)
  bool implicit = false;  ///< implicit (backward Euler) elasticity in the FEM world
  /// At every waypoint the robot is held until every node is slower than settle_speed, for at most
  /// this long, before the measures are taken (quasi-static measures); 0 = measure on the move.
  double hold_time = 0.25;
  /// … or until the volume lost changes by less than this fraction from one frame to the next.
  double hold_tolerance = 0.002;
  double settle_time = 0.5;          ///< seconds simulated after the path, robot held at the goal
  double settle_speed = 1.0e-3;      ///< settling ends early once every node is slower (m/s)
  double divergence_speed = 20.0;    ///< a node faster than this (m/s) ⇒ diverged
  double divergence_distance = 1.0;  ///< a node this far (m) outside the grid bounds ⇒ diverged
  double max_sim_time = 3600.0;      ///< refuse paths whose tow would take longer (simulated s)
  std::size_t max_tets = 200000;     ///< refuse scenes with more tetrahedra than this
};

/// @brief One row of the setting table: what `--set`, a request's settings map and the scenario's
/// `validation` section accept.
struct SettingInfo {
  std::string name;
  std::string type;           ///< "number" | "integer" | "bool" | "choice"
  std::string range;          ///< e.g. "[1e-06, 0.1]" or "fem or classic"
  std::string unit;           ///< "s", "m/s", "voxels", "" …
  std::string default_value;  ///< as text
  std::string doc;
};
/// @brief The setting table, in declaration order.
const std::vector<SettingInfo>& setting_table();

/// @brief Defaults with the scenario's `validation` section applied.
ReplayConfig config_from_scenario(const core::ScenarioConfig& scenario);
/// @brief @throws core::Error naming the field when a value is out of range or not finite.
void validate_config(const ReplayConfig& config);
/// @brief Set one field by name from text ("world", "time_step", …, bools as true|false), as given
/// by `--set key=value` or a request's settings map. @throws core::Error for an unknown key or a value
/// that is not a number / out of range (the message names the key and lists the known ones).
void apply_setting(ReplayConfig& config, const std::string& key, const std::string& value);
/// @brief Names accepted by apply_setting, in table order.
std::vector<std::string> setting_names();
/// @brief Every setting of `config` as (name, text), in table order; the text parses back to the
/// same value (shortest round-trip form).
std::vector<std::pair<std::string, std::string>> setting_values(const ReplayConfig& config);

/// @brief Measures taken when the tow reaches a waypoint.
struct WaypointMeasure {
  std::size_t index = 0;                 ///< waypoint index in the trajectory
  std::size_t step = 0;                  ///< Bullet steps done so far
  double sim_time = 0.0;                 ///< simulated seconds
  double planned_cost = 0.0;             ///< Eq. 1 cost from the trajectory file (NaN if null)
  double robot_volume_lost_m3 = 0.0;     ///< Σ over robot tets of max(0, V_rest − V)
  double robot_volume_lost_ratio = 0.0;  ///< … / robot rest volume
  double env_volume_lost_m3 = 0.0;       ///< same over every soft environment body (elastic + torn)
  double env_volume_lost_ratio = 0.0;    ///< … / soft environment rest volume (whole bodies)
  double robot_volume_torn_m3 = 0.0;     ///< part of robot_volume_lost_m3 from torn tets
  double env_volume_torn_m3 = 0.0;       ///< part of env_volume_lost_m3 from torn tets
  std::size_t robot_torn_tets = 0;
  std::size_t env_torn_tets = 0;
  std::size_t robot_inverted_tets = 0;  ///< intact tets with non-positive volume
  std::size_t env_inverted_tets = 0;
  double penetration_m = 0.0;  ///< deepest soft node inside a rigid shape or the other soft body
  /// env_volume_lost_m3 split by the environment material (its name in the scenario's `materials`,
  /// or the object's name for an inline material)
  std::map<std::string, double> env_volume_lost_by_material;
};

/// @brief State after the path, once the robot has been held at the goal for the settle time.
struct ResidualMeasure {
  double settle_time = 0.0;  ///< simulated seconds of settling actually run
  bool settled = false;      ///< every node came below settle_speed
  double robot_volume_lost_m3 = 0.0;
  double robot_volume_lost_ratio = 0.0;
  double env_volume_lost_m3 = 0.0;
  double env_volume_lost_ratio = 0.0;
  double robot_volume_torn_m3 = 0.0;
  double env_volume_torn_m3 = 0.0;
  std::size_t robot_inverted_tets = 0;
  std::size_t env_inverted_tets = 0;
  double robot_max_displacement_m = 0.0;  ///< largest node offset from its rest place in the robot frame
  double env_max_displacement_m = 0.0;    ///< largest soft environment node offset from rest
};

/// @brief Totals over the replay.
struct ReplayTotals {
  double sim_cost = 0.0;  ///< trapezoid ∫ (robot + env volume lost) ds, ds = |Δp| + r·Δθ (m³·m; Table I "Sim. cost")
  double robot_sim_cost = 0.0;            ///< same integral, robot only
  double env_sim_cost = 0.0;              ///< same integral, environment only
  double volume_lost_sum_m3 = 0.0;        ///< Σ over waypoints of (robot + env) volume lost
  double robot_volume_lost_sum_m3 = 0.0;  ///< Σ over waypoints, robot only
  double env_volume_lost_sum_m3 = 0.0;    ///< Σ over waypoints, environment only
  double torn_volume_m3 = 0.0;            ///< robot + env volume torn by the end of the replay
  double max_robot_volume_lost_m3 = 0.0;
  double max_env_volume_lost_m3 = 0.0;
  double max_penetration_m = 0.0;
  std::size_t max_inverted_tets = 0;  ///< robot + env, worst waypoint
  std::size_t steps = 0;              ///< Bullet steps (tow + settle)
  double sim_time = 0.0;              ///< simulated seconds (tow + settle)
  double wall_time = 0.0;             ///< seconds of computation
  double real_time_factor = 0.0;      ///< sim_time / wall_time
};

enum class ReplayStatus { Ok, Diverged, Cancelled };
const char* to_string(ReplayStatus s);

/// @brief Everything a replay reports (docs/formats.md, "Validation result").
struct ReplayResult {
  ReplayStatus status = ReplayStatus::Ok;
  std::string message;                     ///< why it diverged / was cancelled; empty when ok
  long long diverged_step = -1;            ///< Bullet step index where divergence was detected, −1 if none
  std::vector<WaypointMeasure> waypoints;  ///< one per waypoint reached
  ResidualMeasure residual;                ///< valid when status is ok
  ReplayTotals totals;
  ReplayConfig config;  ///< settings used
  std::string scenario_name;
  std::string scenario_sha256;
  std::string variant;
  std::string planner;      ///< from the trajectory file
  bool robot_hard = false;  ///< robot replayed as a kinematic rigid body
  std::size_t robot_tets = 0;
  std::size_t robot_nodes = 0;
  std::size_t robot_anchored_nodes = 0;
  double robot_rest_volume_m3 = 0.0;
  std::size_t env_soft_bodies = 0;
  std::size_t env_rigid_bodies = 0;
  std::size_t env_tets = 0;  ///< tets simulated (after active_margin cropping)
  std::size_t env_nodes = 0;
  std::size_t env_pinned_nodes = 0;
  std::size_t env_tets_total = 0;          ///< tets of the whole soft bodies
  double env_rest_volume_m3 = 0.0;         ///< rest volume of the whole soft bodies
  double env_active_rest_volume_m3 = 0.0;  ///< rest volume simulated
  double density = 0.0;                    ///< kg/m³ used (after automatic mass scaling)
  double mass_damping = 0.0;               ///< 1/s: the 2ζω₀ used (damping_ratio)
  int bullet_version = 0;                  ///< BT_BULLET_VERSION, e.g. 324
};

/// @brief What the replay reports while it runs (about once per frame).
struct ReplayProgress {
  std::size_t step = 0;
  std::size_t total_steps = 0;  ///< tow steps + settle steps (settling may end earlier)
  double sim_time = 0.0;
  std::size_t waypoint = 0;  ///< waypoints reached so far
  std::size_t waypoints = 0;
  const char* phase = "tow";  ///< "tow" | "settle"
};
/// @brief Return false to cancel the replay (status cancelled).
using ProgressCallback = std::function<bool(const ReplayProgress&)>;

/// @brief Replay `trajectory` in `world` and measure volume loss. Deterministic for the same inputs.
/// @throws core::Error when the trajectory belongs to another scenario (scenario.sha256 differs), has
/// no or non-finite waypoints, the config is out of range, or the scene exceeds max_tets / max_sim_time.
/// Divergence and cancellation are statuses, not exceptions.
ReplayResult replay(const core::World& world, const core::TrajectoryFile& trajectory, const ReplayConfig& config,
                    const ProgressCallback& progress = {});

/// @brief The result as the validation result JSON (format "pliant.validation", docs/formats.md).
std::string result_to_json(const ReplayResult& result);

/// @brief Bullet version compiled in (BT_BULLET_VERSION) and whether it uses double precision.
int bullet_version();
bool bullet_double_precision();

}  // namespace pliant::sim_validator
