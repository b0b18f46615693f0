// commands.h — the `pliant` subcommands, kept out of main.cpp so CLI11 is compiled in one TU only.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pliant::tools {

struct InspectOptions {
  std::string scenario;
  std::string slice;        ///< "z=0.1" (world metres), empty = none
  std::string slice_out;    ///< PNG path (default: <scenario name>_slice_<axis>.png)
  std::string json_out;     ///< write the report as JSON
  bool no_sdf = false;
};

struct PlanOptions {
  std::string scenario;
  std::string planner;                  ///< empty = scenario's planner.name
  std::vector<std::string> sets;        ///< key=value
  std::optional<unsigned long long> seed;
  std::optional<double> time_limit;
  std::string output;                   ///< trajectory JSON path, empty = none
};

int run_inspect(const InspectOptions& o);
int run_plan(const PlanOptions& o);
int run_planners();

}  // namespace pliant::tools
