// planner.h — the planner interface, typed named parameters and the by-name registry.
// Planners are created by name with string-valued parameters (from YAML or `--set key=value`),
// as in OpenRAVE; each parameter is declared once with its type, default, range and doc, the way
// OMPL's declareParam does, so config files, the CLI and benchmarks all pick them up.
// Sampling planners (issue 4) are ompl::base::Planner subclasses wrapped by an adapter of this
// interface; runtime plugins will register through one extern "C" entry point (see docs/architecture.md).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pliant/core/scenario.h"

namespace pliant::core {

/// @brief Outcome of a planner call (status enum on the hot path, no exceptions).
enum class PlanStatus { Solved, Timeout, IterationLimit, NoPath, InvalidStart, InvalidGoal };
const char* to_string(PlanStatus s);
PlanStatus plan_status_from_string(const std::string& s);

/// @brief One declared planner parameter.
struct ParamInfo {
  std::string name;
  std::string type;  ///< "double", "int", "bool", "string"
  std::string default_value;
  std::string range;  ///< "lo:hi" for numbers, "a|b|c" for choices, empty = any
  std::string description;
};

/// @brief Typed, named, ranged parameters bound to a planner's members.
class ParamSet {
 public:
  void declare_double(const std::string& name, double* target, double def, double lo, double hi,
                      const std::string& description);
  void declare_int(const std::string& name, long long* target, long long def, long long lo, long long hi,
                   const std::string& description);
  void declare_bool(const std::string& name, bool* target, bool def, const std::string& description);
  void declare_choice(const std::string& name, std::string* target, const std::string& def,
                      const std::vector<std::string>& choices, const std::string& description);

  /// @brief Set from text. @throws Error naming the parameter and value (unknown name lists the valid ones).
  void set(const std::string& name, const std::string& value);
  bool has(const std::string& name) const;
  std::string get(const std::string& name) const;
  const std::vector<ParamInfo>& info() const { return info_; }
  /// @brief Current values as text, in declaration order.
  std::vector<std::pair<std::string, std::string>> values() const;

 private:
  struct Entry {
    std::function<void(const std::string&)> set;
    std::function<std::string()> get;
  };
  std::vector<ParamInfo> info_;
  std::map<std::string, Entry> entries_;
  std::string owner_;
  friend class Planner;
};

/// @brief A planning query on a built world.
struct PlanRequest {
  const World* world = nullptr;
  Pose start, goal;
  unsigned long long seed = 1;
  double time_limit = 60.0;  ///< seconds of wall time
};

struct Waypoint {
  Pose pose;
  double cost = 0.0;  ///< Eq. 1 cost of the robot at this pose
};

/// @brief Result of a planner call: waypoints plus counters the planner chooses to report.
struct PlanResult {
  PlanStatus status = PlanStatus::NoPath;
  std::string message;
  std::vector<Waypoint> waypoints;
  double plan_time = 0.0;               ///< seconds
  std::map<std::string, double> stats;  ///< e.g. expansions, states_evaluated, nodes
};

/// @brief Base of every planner. Subclasses declare parameters in their constructor.
class Planner {
 public:
  explicit Planner(std::string name) : name_(std::move(name)) { params_.owner_ = name_; }
  virtual ~Planner() = default;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  const std::string& name() const { return name_; }
  ParamSet& params() { return params_; }
  const ParamSet& params() const { return params_; }
  /// @brief Plan. Must be deterministic for the same request (seed included).
  virtual PlanResult solve(const PlanRequest& request) = 0;

 protected:
  ParamSet params_;

 private:
  std::string name_;
};

/// @brief Registry entry.
struct PlannerInfo {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<Planner>()> factory;
};

/// @brief Add a planner to the process-wide registry (replaces one of the same name).
void register_planner(PlannerInfo info);
/// @brief All registered planners, sorted by name.
std::vector<PlannerInfo> registered_planners();
/// @brief Create a planner by name and apply parameters. @throws Error for unknown names/params.
std::unique_ptr<Planner> create_planner(const std::string& name, const std::map<std::string, std::string>& params = {});

/// @brief ABI version a runtime planner plugin must report (docs/architecture.md).
constexpr int kPlannerAbiVersion = 1;

}  // namespace pliant::core
