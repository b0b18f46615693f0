// bench_sampling.cpp — repeated seeded runs of the sampling planners through ompl::tools::Benchmark.
#include "pliant/planners/bench_sampling.h"

#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "pliant/core/error.h"
#include "pliant/core/trajectory.h"
#include "pliant/planners/sampling.h"
#include "sampling_internal.h"

namespace pliant::planners {

using namespace pliant::core;
namespace ob = ompl::base;
namespace og = ompl::geometric;

std::vector<SamplingBenchRun> run_sampling_bench(const SamplingBenchRequest& req) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const World& w = *req.world;
  auto cs = detail::make_cost_space(w, 1, 0.0);
  og::SimpleSetup ss(cs->si);
  ob::ScopedState<> start(cs->si->getStateSpace()), goal(cs->si->getStateSpace());
  detail::from_pose(start.get(), req.start);
  detail::from_pose(goal.get(), req.goal);
  ss.setStartAndGoalStates(start, goal, 1e-9);
  ss.setOptimizationObjective(std::make_shared<detail::CostObjective>(cs->si, cs, 0.0));

  ompl::tools::Benchmark bench(ss, req.experiment);
  std::map<std::string, std::string> label_of;  // OMPL planner name -> label
  for (const auto& c : req.configs) {
    // the pliant planner validates the parameters (typed, ranged) and holds them
    auto probe = make_sampling_planner(c.planner);
    for (const auto& [k, v] : c.params) probe->params().set(k, v);
    const detail::SamplingParams& p = detail::sampling_params(*probe);
    ob::PlannerPtr planner = detail::build_planner(c.planner, cs, p);
    std::string name = c.label;
    for (char& ch : name)
      if (ch == ' ' || ch == '=') ch = '_';
    planner->setName(name);
    label_of[name] = c.label;
    bench.addPlanner(planner);
  }

  std::vector<SamplingBenchRun> runs;
  std::map<std::string, unsigned> run_index;
  std::chrono::steady_clock::time_point t0;
  bench.setPreRunEvent([&](const ob::PlannerPtr& planner) {
    const unsigned r = ++run_index[planner->getName()];
    detail::seed_planner(planner, *cs, r);
    t0 = std::chrono::steady_clock::now();
  });
  bench.setPostRunEvent([&](const ob::PlannerPtr& planner, ompl::tools::Benchmark::RunProperties& props) {
    SamplingBenchRun run;
    run.label = label_of[planner->getName()];
    run.run = run_index[planner->getName()];
    run.seed = run.run;
    run.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto it = props.find("time REAL");
    if (it != props.end()) run.time = std::stod(it->second);
    const auto pdef = planner->getProblemDefinition();
    run.solved = pdef->hasExactSolution();
    run.nodes = detail::planner_stats(planner)["nodes"];
    run.cost_integral = std::numeric_limits<double>::quiet_NaN();
    if (run.solved) {
      auto path = pdef->getSolutionPath()->as<og::PathGeometric>();
      const std::vector<const ob::State*> states(path->getStates().begin(), path->getStates().end());
      const auto wps = detail::densify(*cs, states);
      const PathTotals t = compute_totals(wps, cs->robot_radius);
      run.cost_integral = t.cost_integral;
      run.length_m = t.length_m;
      double best = std::numeric_limits<double>::infinity();
      for (const auto& passage : w.config.passages)
        for (const auto& wp : wps) {
          const double d = (wp.pose.position - passage.position).norm();
          if (d < best) {
            best = d;
            run.passage = passage.name;
          }
        }
      props["cost integral REAL"] = std::to_string(run.cost_integral);
      props["dense length REAL"] = std::to_string(run.length_m);
      for (std::size_t i = 0; i < w.config.passages.size(); ++i)
        if (w.config.passages[i].name == run.passage) props["passage INTEGER"] = std::to_string(i);
    }
    if (req.progress) req.progress(run.label, run.run, run.solved, run.time);
    runs.push_back(run);
  });
  ompl::tools::Benchmark::Request r(req.time_limit, 8192.0, req.runs, 0.5, false, false, false);
  bench.benchmark(r);
  if (!req.ompl_log.empty() && !bench.saveResultsToFile(req.ompl_log.c_str()))
    throw Error(req.ompl_log + ": cannot write the OMPL benchmark log");
  return runs;
}

}  // namespace pliant::planners
