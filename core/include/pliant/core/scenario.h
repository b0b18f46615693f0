// scenario.h — the scenario file (YAML, docs/scenario.md) and the world built from it.
// Parsing is strict: unknown keys, NaN, negative or out-of-range values are errors naming the
// file, the line, the key path and the value. Building turns the description into the voxel
// environment, the robot point set and the Eq. 1 cost field.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "pliant/core/cost.h"
#include "pliant/core/grid.h"
#include "pliant/core/material.h"
#include "pliant/core/robot.h"
#include "pliant/core/sdf.h"
#include "pliant/core/shape.h"

namespace pliant::core {

/// @brief Position + unit quaternion (w, x, y, z).
struct Pose {
  Eigen::Vector3d position{0.0, 0.0, 0.0};
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Isometry3d isometry() const;
  static Pose from_isometry(const Eigen::Isometry3d& iso);
};

/// @brief S rises from `surface` at the object's surface to `core` at `depth` metres inside (linear).
struct SensitivityProfile {
  double surface = 0.0;
  double core = 0.0;
  double depth = 0.0;
  double at(double depth_inside) const;
};

/// @brief Virtual padding (paper §IV-C): the object is inflated by `distance`; at the surface the pad
/// has (deformability, sensitivity), decaying linearly to free space (D=1, S=0) at `distance`.
struct Padding {
  double distance = 0.0;
  double deformability = 0.5;
  double sensitivity = 1.0;
};

/// @brief Geometry reference as written in the scenario.
struct ShapeSpec {
  std::string kind = "box";  ///< box | sphere | cylinder | mesh
  Eigen::Vector3d size{0.0, 0.0, 0.0};
  double radius = 0.0;
  double height = 0.0;
  std::string mesh;           ///< path as written (relative to the scenario file)
  std::string mesh_resolved;  ///< absolute path
  double scale = 1.0;
};

struct EnvironmentObject {
  std::string name;
  ShapeSpec shape;
  Pose pose;
  Material material;
  std::string material_name;  ///< the material's name as written (`foam`, `rigid`); empty when inline
  std::optional<SensitivityProfile> sensitivity_profile;
  std::optional<Padding> padding;
};

struct RobotSpec {
  ShapeSpec shape;
  Material material;
  bool has_core = false;
  ShapeSpec core_shape;  ///< in the robot frame
  Pose core_pose;
  Material core_material = Material::rigid();
};

struct GridConfig {
  Eigen::Vector3d origin{0.0, 0.0, 0.0};
  Eigen::Vector3d size{0.0, 0.0, 0.0};  ///< or dims; dims = round(size / resolution)
  Eigen::Vector3i dims{0, 0, 0};
  double resolution = 0.008;
  OutsidePolicy outside = OutsidePolicy::Infeasible;
  double max_memory_mb = 2048.0;  ///< building a bigger world is refused
  GridSpec spec() const;
};

/// @brief Planner section: name, seed and free-form parameters (validated by the planner).
struct PlannerSection {
  std::string name = "direct";
  unsigned long long seed = 1;
  double time_limit = 60.0;
  std::map<std::string, std::string> params;  ///< values as text, parsed by the planner's ParamSet
};

/// @brief Validation section (consumed by the Bullet validator, issue 5).
struct ValidationSection {
  std::string server;         ///< host:port of a running pliant-validator, empty = none
  std::string world = "fem";  ///< fem | classic
  double time_step = 1.0 / 240.0;
  int substeps = 4;
  double speed = 0.2;  ///< m/s towing speed (measures are taken at rest: docs/protocol.md)
  double young_modulus = 5.0e4;
  double poisson_ratio = 0.3;
  /// The validator's further settings (damping, solver_iterations, settle_time, … — docs/protocol.md)
  /// as text; their ranges are checked by the validator when it applies them.
  std::map<std::string, std::string> settings;
};

/// @brief Calibration section: a calibration file made by `pliant calibrate` (checked against this
/// scenario and its validator settings when used), or a plain scale given by hand (unchecked).
struct CalibrationSection {
  std::string file;           ///< calibration.yaml as written, empty = none
  std::string file_resolved;  ///< absolute path (relative paths are against the scenario's folder)
  bool has_scale = false;     ///< `scale` was given
  double scale = 1.0;         ///< m³ per Eq. 1 cost unit
  std::string unit = "m^3";   ///< the measured unit (`pliant plan` reports calibrated cost for m^3 only)
};

/// @brief A named place a path may pass through (e.g. a hole), used to classify paths in benchmarks.
struct Passage {
  std::string name;
  Eigen::Vector3d position{0.0, 0.0, 0.0};
};

/// @brief A parsed scenario file.
struct ScenarioConfig {
  std::string path;  ///< file it was read from
  std::string name;
  std::string description;
  GridConfig grid;
  std::map<std::string, Material> materials;
  std::vector<EnvironmentObject> environment;
  RobotSpec robot;
  Pose start, goal;
  PlannerSection planner;
  ValidationSection validation;
  CalibrationSection calibration;
  double sdf_exact_band = 2.0;
  std::vector<Passage> passages;      ///< optional named passages (benchmark classification)
  std::vector<std::string> variants;  ///< names of the variants the file defines
  std::string variant;                ///< the variant applied ("" = none)
};

/// @brief Parse a scenario file, optionally applying one of its `variants` (material overrides).
/// @throws Error "file:line: key.path: problem (value)".
ScenarioConfig load_scenario(const std::string& path, const std::string& variant = "");
/// @brief Parse scenario text (`path` is used for messages and relative mesh paths).
ScenarioConfig parse_scenario(const std::string& text, const std::string& path, const std::string& variant = "");

/// @brief Build times of the stages of build_world, seconds.
struct BuildTimes {
  double meshes = 0, voxelize = 0, materials = 0, robot = 0, cost_field = 0, sdf = 0;
};

/// @brief Per-object statistics after building.
struct ObjectStats {
  std::string name;
  std::string kind;
  Material material;
  std::size_t voxels = 0;          ///< interior voxels
  std::size_t padding_voxels = 0;  ///< voxels changed by the padding
};

/// @brief Everything a planner needs: environment grid, robot, cost field, endpoints.
struct World {
  ScenarioConfig config;
  std::shared_ptr<const VoxelGrid> grid;
  RobotModel robot;
  CostField cost;
  std::vector<ShapeInstance> shapes;    ///< environment solids (for SDFs)
  std::vector<std::uint8_t> occupancy;  ///< union of object interiors
  std::vector<ObjectStats> objects;
  mutable BuildTimes times;     // sdf is filled when sdf() first builds it
  std::string scenario_sha256;  ///< hash of the YAML bytes and every mesh file
  /// @brief Combined SDF of all environment objects (built on first use; thread-safe).
  const SignedDistanceField& sdf() const;
  /// @brief SDF of one environment object over the whole grid.
  SignedDistanceField object_sdf(std::size_t index) const;

  mutable std::shared_ptr<SignedDistanceField> sdf_cache;
  mutable std::mutex sdf_mutex;  ///< guards the first build of sdf_cache
};

/// @brief Bytes build_world would allocate for this grid and robot (checked against max_memory_mb).
std::size_t estimate_world_memory(const ScenarioConfig& config);

/// @brief Build the world. Checks the memory limit before allocating. Does not check endpoints.
std::unique_ptr<World> build_world(const ScenarioConfig& config);

/// @brief Throw Error if start or goal is outside the grid or infeasible (NaN/inf cost).
void check_endpoints(const World& world);

/// @brief Build the robot's body point set (shell + optional core) at `resolution`.
RobotModel build_robot(const RobotSpec& spec, double resolution);

/// @brief Hex SHA-256 of bytes.
std::string sha256_hex(const std::string& bytes);

/// @brief The scenario content hash (docs/formats.md): SHA-256 of `yaml_bytes` followed, for every mesh
/// the scenario references (environment objects in order, then the robot, then its core), by "\n" and
/// the hex SHA-256 of the mesh file. build_world records it as World::scenario_sha256.
std::string scenario_content_sha256(const ScenarioConfig& config, const std::string& yaml_bytes);

}  // namespace pliant::core
