// bench.cpp — `pliant bench astar`: planning time of the astar planner per bundled scenario and
// hard/soft variant (median over p ∈ {0, 0.01, 0.5, 1}), and the full 101-value p sweep.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <thread>

#include "commands.h"
#include "pliant/core/error.h"
#include "pliant/core/scenario.h"
#include "pliant/core/text.h"
#include "pliant/core/trajectory.h"
#include "pliant/planners/astar.h"
#include "pliant/planners/bench_sampling.h"
#include "pliant/planners/sweep.h"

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
  std::printf(
      "| scenario | variant | states | p=0 (s) | p=0.01 (s) | p=0.5 (s) | p=1 (s) | median (s) | expansions p=0.5 | "
      "sweep 101 p (s) |\n");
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

namespace {
struct Summary {
  double mean = NAN, stdev = NAN, median = NAN;
};
Summary summarize(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / double(v.size());
  double sq = 0;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.stdev = v.size() > 1 ? std::sqrt(sq / double(v.size() - 1)) : 0.0;
  std::sort(v.begin(), v.end());
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  return s;
}
std::string ms(const Summary& s, const char* fmt) {
  if (std::isnan(s.mean)) return "-";
  char a[64], b[64];
  std::snprintf(a, sizeof a, fmt, s.mean);
  std::snprintf(b, sizeof b, fmt, s.stdev);
  return std::string(a) + " (" + b + ")";
}
}  // namespace

int run_bench_sampling(const SamplingBenchOptions& o) {
  if (o.runs < 1) throw Error(format_error("--runs", std::to_string(o.runs), "must be at least 1"));
  if (!(o.time_limit > 0) || !std::isfinite(o.time_limit))
    throw Error(format_error("--time-limit", std::to_string(o.time_limit), "must be a positive number of seconds"));
  const auto sets = core::parse_key_values(o.sets);
  const ScenarioConfig cfg = load_scenario(o.scenario, o.variant);
  auto world = build_world(cfg);
  check_endpoints(*world);
  planners::SamplingBenchRequest req;
  req.world = world.get();
  req.start = cfg.start;
  req.goal = cfg.goal;
  req.runs = o.runs;
  req.time_limit = o.time_limit;
  req.experiment = cfg.name;
  if (!o.output.empty()) req.ompl_log = o.output + ".log";
  for (const auto& [planner, nfail] : std::vector<std::pair<std::string, int>>{
           {"trrt", 10}, {"trrt", 20}, {"gradient_trrt", 10}, {"gradient_trrt", 20}, {"ompl_trrt", 0}}) {
    if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), planner) == o.only.end()) continue;
    planners::SamplingBenchConfig c;
    c.planner = planner;
    c.params = sets;
    if (nfail > 0) {
      c.params["max_states_failed"] = std::to_string(nfail);
      c.label = planner + " nFailMax=" + std::to_string(nfail);
    } else {
      c.label = planner;
    }
    req.configs.push_back(c);
  }
  req.progress = [](const std::string& label, unsigned run, bool solved, double t) {
    std::fprintf(stderr, "%-26s run %3u  %s  %.3f s\n", label.c_str(), run, solved ? "solved" : "FAILED", t);
  };
  if (req.configs.empty())
    throw Error(format_error("--only", o.only.empty() ? "" : o.only.front(),
                             "no planner selected (trrt, gradient_trrt, ompl_trrt)"));
  const auto runs = planners::run_sampling_bench(req);

  std::ostringstream md, csv;
  md << "Scenario " << cfg.name << ", " << o.runs << " runs per planner (seeds 1.." << o.runs << "), time limit "
     << o.time_limit << " s, " << world->robot.size() << "-point robot. Mean (std); planned cost = ∫ Eq. 1 cost ds "
     << "over the path at half-voxel resolution.\n\n";
  md << "| planner | solved | time mean (std) s | time median s | planned cost mean (std) | cost median | nodes mean |";
  for (const auto& p : cfg.passages) md << " via " << p.name << " |";
  md << "\n|---|---|---|---|---|---|---|";
  for (std::size_t i = 0; i < cfg.passages.size(); ++i) md << "---|";
  md << "\n";
  csv << "label,run,seed,solved,time_s,cost_integral,length_m,nodes,passage\n";
  for (const auto& c : req.configs) {
    std::vector<double> times, costs, nodes;
    std::map<std::string, int> via;
    int solved = 0;
    for (const auto& r : runs) {
      if (r.label != c.label) continue;
      char line[512];
      std::snprintf(line, sizeof line, "%s,%u,%llu,%d,%.6f,%.6f,%.6f,%.0f,%s\n", r.label.c_str(), r.run, r.seed,
                    r.solved ? 1 : 0, r.time, r.cost_integral, r.length_m, r.nodes, r.passage.c_str());
      csv << line;
      times.push_back(r.time);
      nodes.push_back(r.nodes);
      if (!r.solved) continue;
      ++solved;
      costs.push_back(r.cost_integral);
      ++via[r.passage];
    }
    const Summary ts = summarize(times), cs = summarize(costs), ns = summarize(nodes);
    char med[64], cmed[64], nm[64];
    std::snprintf(med, sizeof med, "%.3f", ts.median);
    std::snprintf(cmed, sizeof cmed, "%.3f", cs.median);
    std::snprintf(nm, sizeof nm, "%.0f", ns.mean);
    md << "| " << c.label << " | " << solved << "/" << o.runs << " | " << ms(ts, "%.3f") << " | " << med << " | "
       << ms(cs, "%.3f") << " | " << (costs.empty() ? "-" : cmed) << " | " << nm << " |";
    for (const auto& p : cfg.passages) {
      char pct[32];
      std::snprintf(pct, sizeof pct, "%.0f %%", solved ? 100.0 * via[p.name] / solved : 0.0);
      md << " " << pct << " |";
    }
    md << "\n";
  }
  std::printf("%s", md.str().c_str());
  if (!o.output.empty()) {
    write_text_file_atomic(o.output + ".md", md.str());
    write_text_file_atomic(o.output + ".csv", csv.str());
    std::printf("\nwritten      %s.md %s.csv %s.log (OMPL benchmark log: ompl_benchmark_statistics %s.log -d %s.db)\n",
                o.output.c_str(), o.output.c_str(), o.output.c_str(), o.output.c_str(), o.output.c_str());
  }
  return 0;
}

}  // namespace pliant::tools
