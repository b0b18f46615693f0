// commands.h — the `pliant` subcommands, kept out of main.cpp so CLI11 is compiled in one TU only.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pliant::core {
class Planner;
struct PlanRequest;
struct PlanResult;
struct TrajectoryFile;
struct World;
}  // namespace pliant::core

namespace pliant::tools {

struct InspectOptions {
  std::string scenario;
  std::string variant;
  std::string slice;      ///< "z=0.1" (world metres), empty = none
  std::string slice_out;  ///< PNG path (default: <scenario name>_slice_<axis>.png)
  std::string json_out;   ///< write the report as JSON
  bool no_sdf = false;
};

struct PlanOptions {
  std::string scenario;
  std::string variant;
  std::string planner;            ///< empty = scenario's planner.name
  std::vector<std::string> sets;  ///< key=value
  std::optional<unsigned long long> seed;
  std::optional<double> time_limit;
  std::string output;       ///< trajectory JSON path, empty = none
  std::string calibration;  ///< calibration.yaml (overrides the scenario's calibration section), empty = none
};

struct SweepOptions {
  std::string scenario;
  std::string variant;
  std::string p_range = "0:1:0.01";
  std::vector<std::string> sets;
  std::string output;  ///< prefix: writes PREFIX.json and PREFIX.csv
  std::string plot;    ///< PNG path, empty = none
  unsigned threads = 0;
  bool quiet = false;
};

struct BenchOptions {
  std::vector<std::string> scenarios;  ///< empty = the bundled paper scenarios
  std::string config_dir;              ///< where the bundled configs live
  int repeat = 3;
};

struct SamplingBenchOptions {
  std::string scenario;
  std::string variant;
  unsigned runs = 30;
  double time_limit = 60.0;
  std::vector<std::string> sets;  ///< applied to every configuration
  std::string output;             ///< prefix: PREFIX.md, PREFIX.csv, PREFIX.log (OMPL)
  std::vector<std::string> only;  ///< run only these planners (trrt, gradient_trrt, ompl_trrt)
};

/// @brief `pliant validate TRAJ --server HOST:PORT`: replay a trajectory on a pliant-validator.
struct ValidateOptions {
  std::string trajectory;
  std::string server;             ///< HOST:PORT
  std::string scenario;           ///< scenario path as the server sees it (default: the trajectory's)
  std::string variant;            ///< variant the trajectory was planned with
  std::vector<std::string> sets;  ///< simulation settings key=value
  double timeout = 0.0;           ///< seconds, 0 = the server's limit
  std::string output;             ///< validation result JSON
  bool quiet = false;
};

/// @brief `pliant pipeline SCENARIO -o DIR`: plan → validate → calibrate → report (docs/formats.md).
struct PipelineOptions {
  std::string scenario;
  std::string output;                ///< DIR
  std::vector<std::string> servers;  ///< HOST:PORT each; empty = start a local pliant-validator
  std::string variants;              ///< "" = the scenario as written, "all", or "a,b"
  unsigned runs = 10;                ///< sampling runs per planner (seeds 1..N)
  std::string planners;              ///< "a,b": seeded runs of these planners ("" = astar path classes on
                                     ///< astar scenarios, else trrt,gradient_trrt)
  std::string p_range = "0:1:0.01";  ///< p values of the astar sweep
  double holdout = 0.5;              ///< share of trajectories held out of the calibration fit
  std::vector<std::string> sets;     ///< simulation settings key=value
  unsigned workers = 2;              ///< replays at once on the local server
  double timeout = 0.0;              ///< seconds per validation, 0 = the server's limit
  bool quiet = false;
};

/// @brief `pliant calibrate SCENARIO [TRAJ...]`: validate trajectories and fit planned cost to measured loss.
struct CalibrateOptions {
  std::string scenario;
  std::string variant;
  std::vector<std::string> trajectories;  ///< given trajectory files (else planned: seeds 1..runs)
  std::string planner;                    ///< empty = the scenario's planner.name
  std::vector<std::string> planner_sets;  ///< planner parameter key=value
  unsigned runs = 10;
  bool runs_given = false;
  std::optional<double> time_limit;  ///< per planner run (default: the scenario's planner.time_limit)
  std::vector<std::string> servers;  ///< HOST:PORT of pliant-validator serve; empty = in-process replays
  std::vector<std::string> sets;     ///< validator settings key=value
  double holdout = 0.5;              ///< held-out fraction
  std::string method = "totals_least_squares";
  unsigned jobs = 0;    ///< planners / replay processes at once (0 = one per core)
  std::string output;   ///< calibration.yaml
  std::string plot;     ///< PNG prefix: PREFIX_scatter.png, PREFIX_trajectory.png
  std::string samples;  ///< samples JSON
  bool quiet = false;
};

int run_inspect(const InspectOptions& o);
int run_calibrate(const CalibrateOptions& o);
int run_plan(const PlanOptions& o);
int run_planners();
int run_sweep(const SweepOptions& o);
int run_bench_astar(const BenchOptions& o);
int run_validate(const ValidateOptions& o);
int run_bench_sampling(const SamplingBenchOptions& o);
int run_pipeline(const PipelineOptions& o);

/// @brief The trajectory file of one planner run (shared by `plan` and `calibrate`).
core::TrajectoryFile make_trajectory_file(const std::string& scenario_path, const core::World& world,
                                          const std::string& planner_name, const core::Planner& planner,
                                          const core::PlanRequest& request, const core::PlanResult& result,
                                          double build_s);

}  // namespace pliant::tools
