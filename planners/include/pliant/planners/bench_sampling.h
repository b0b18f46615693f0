// bench_sampling.h — the Table I analogue: repeated runs of the 6-DOF planners on one scenario,
// driven by OMPL's ompl::tools::Benchmark (so the log feeds ompl_benchmark_statistics / Planner
// Arena), with pliant's own per-run records (cost integral, passage taken).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pliant/core/scenario.h"

namespace pliant::planners {

/// @brief One planner configuration of the benchmark.
struct SamplingBenchConfig {
  std::string label;                          ///< e.g. "trrt nFailMax=10"
  std::string planner;                        ///< trrt | gradient_trrt | ompl_trrt
  std::map<std::string, std::string> params;  ///< pliant parameter names, as for create_planner
};

struct SamplingBenchRequest {
  const core::World* world = nullptr;
  core::Pose start, goal;
  std::vector<SamplingBenchConfig> configs;
  unsigned runs = 30;
  double time_limit = 60.0;  ///< per run, seconds
  std::string ompl_log;      ///< OMPL benchmark log path ("" = none)
  std::string experiment = "pliant";
  std::function<void(const std::string& label, unsigned run, bool solved, double seconds)> progress;
};

struct SamplingBenchRun {
  std::string label;
  unsigned run = 0;
  unsigned long long seed = 0;
  bool solved = false;
  double time = 0.0;           ///< seconds
  double cost_integral = 0.0;  ///< Table I's "planned cost" (∫ cost ds over the dense path)
  double length_m = 0.0;
  double nodes = 0.0;
  std::string passage;  ///< nearest named passage, "" if none defined / unsolved
};

/// @brief Run every configuration `runs` times (seeds 1..runs).
std::vector<SamplingBenchRun> run_sampling_bench(const SamplingBenchRequest& request);

}  // namespace pliant::planners
