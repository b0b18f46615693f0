// bench.cpp — `pliant bench astar`: planning time of the astar planner per bundled scenario and
// hard/soft variant (median over p ∈ {0, 0.01, 0.5, 1}), and the full 101-value p sweep.
#include "commands.h"

#include "pliant/core/error.h"
#include "pliant/core/scenario.h"
#include "pliant/planners/astar.h"
#include "pliant/planners/sweep.h"

#include <algorithm>
#include <cstdio>
#include <thread>

namespace pliant::tools {

using namespace pliant::core;

int run_bench_astar(const BenchOptions& o) {
  if (o.repeat < 1) throw Error(format_error("--repeat", std::to_string(o.repeat), "must be at least 1"));
  std::vector<std::string> scenarios = o.scenarios;
  if (scenarios.empty())
    for (const char* s : {"triple_wall", "multi_cost", "pr2_foam"})
      scenarios.push_back(o.config_dir + "/" + s + ".yaml");
  const std::vector<double> ps = {0.0, 0.01, 0.5, 1.0};
  std::printf("astar planning time, best of %d runs per value; sweep = 101 values of p on %u threads\n\n", o.repeat,
              std::max(1u, std::thread::hardware_concurrency()));
  std::printf("| scenario | variant | states | p=0 (s) | p=0.01 (s) | p=0.5 (s) | p=1 (s) | median (s) | expansions p=0.5 | sweep 101 p (s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : scenarios) {
    const ScenarioConfig base = load_scenario(path);
    std::vector<std::string> variants = base.variants;
    if (variants.empty()) variants.push_back("");
    for (const std::string& v : variants) {
      const ScenarioConfig cfg = load_scenario(path, v);
      auto world = build_world(cfg);
      check_endpoints(*world);
      std::vector<double> times;
      double exp_mid = 0;
      for (double p : ps) {
        double best = 1e300;
        for (int r = 0; r < o.repeat; ++r) {
          planners::AStarPlanner a;
          a.params().set("p", std::to_string(p));
          PlanRequest req;
          req.world = world.get();
          req.start = cfg.start;
          req.goal = cfg.goal;
          const PlanResult res = a.solve(req);
          best = std::min(best, res.plan_time);
          if (p == 0.5) exp_mid = res.stats.at("expansions");
        }
        times.push_back(best);
      }
      std::vector<double> sorted = times;
      std::sort(sorted.begin(), sorted.end());
      const double median = 0.5 * (sorted[1] + sorted[2]);
      double sweep_best = 1e300;
      for (int r = 0; r < o.repeat; ++r) {
        planners::SweepRequest sr;
        sr.world = world.get();
        sr.start = cfg.start;
        sr.goal = cfg.goal;
        sr.p_values = planners::parse_p_range("0:1:0.01");
        sweep_best = std::min(sweep_best, planners::run_sweep(sr).wall_time);
      }
      std::printf("| %s | %s | %zu | %.4f | %.4f | %.4f | %.4f | %.4f | %.0f | %.3f |\n", cfg.name.c_str(),
                  v.empty() ? "-" : v.c_str(), world->grid->size(), times[0], times[1], times[2], times[3], median,
                  exp_mid, sweep_best);
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace pliant::tools
