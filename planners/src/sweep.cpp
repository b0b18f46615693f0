// sweep.cpp — parallel p sweep with shared lattice costs, path classes and the Pareto front.
#include "pliant/planners/sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>
#include <thread>

#include "pliant/core/error.h"
#include "pliant/core/text.h"
#include "pliant/core/trajectory.h"
#include "pliant/planners/astar.h"

namespace pliant::planners {

using namespace pliant::core;

std::vector<double> parse_p_range(const std::string& text) {
  const auto bad = [&](const std::string& why) { throw Error(format_error("--p", text, why)); };
  const auto num = [&](const std::string& s) {
    double v = 0;
    if (!parse_double(s, v) || !std::isfinite(v)) bad("'" + s + "' is not a finite number");
    if (v < 0.0 || v > 1.0) bad("p must be in [0, 1], got " + s);
    return v;
  };
  std::vector<double> out;
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    std::string part;
    while (std::getline(ss, part, ':')) parts.push_back(part);
    if (parts.size() != 3) bad("expected FROM:TO:STEP, e.g. 0:1:0.01");
    const double a = num(parts[0]), b = num(parts[1]);
    double step = 0;
    if (!parse_double(parts[2], step) || !(step > 0.0) || !std::isfinite(step)) bad("STEP must be a positive number");
    if (b < a) bad("TO must not be below FROM");
    const double count = std::floor((b - a) / step + 1e-9);
    if (count > 1e6) bad("more than 10^6 values");
    for (long long i = 0; i <= (long long)count; ++i) {
      // round to the step's decimal places so 0.07 is 0.07, not 0.07000000000000001
      const double v = a + double(i) * step;
      out.push_back(std::round(v * 1e9) / 1e9);
    }
  } else {
    std::stringstream ss(text);
    std::string part;
    while (std::getline(ss, part, ',')) out.push_back(num(part));
    if (out.empty()) bad("no values");
  }
  return out;
}

SweepResult run_sweep(const SweepRequest& req) {
  const auto t0 = std::chrono::steady_clock::now();
  SweepResult result;
  const unsigned threads = req.threads ? req.threads : std::max(1u, std::thread::hardware_concurrency());
  auto costs = std::make_shared<LatticeCosts>(*req.world, req.start);
  costs->fill_all(threads);
  result.lattice_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::size_t n = req.p_values.size();
  result.runs.resize(n);
  std::vector<std::vector<Waypoint>> paths(n);
  std::atomic<std::size_t> next{0}, done{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        AStarPlanner planner;
        for (const auto& [k, v] : req.params) planner.params().set(k, v);
        planner.params().set("p", std::to_string(req.p_values[i]));
        planner.set_lattice_costs(costs);
        PlanRequest pr;
        pr.world = req.world;
        pr.start = req.start;
        pr.goal = req.goal;
        pr.time_limit = req.time_limit;
        PlanResult r = planner.solve(pr);
        SweepRun& run = result.runs[i];
        run.p = req.p_values[i];
        run.status = r.status;
        run.expansions = r.stats["expansions"];
        run.plan_time = r.plan_time;
        if (r.status == PlanStatus::Solved) {
          run.length_steps = r.stats["length_steps"];
          run.deformation = r.stats["deformation"];
          run.length_m = compute_totals(r.waypoints, 0.0).length_m;
          paths[i] = std::move(r.waypoints);
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
      const std::size_t d = ++done;
      if (req.progress) req.progress(d, n);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  // path classes: paths of equal length and equal deformation (A* ties between geometrically
  // different but equally good paths are one class), numbered by increasing p
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return req.p_values[a] < req.p_values[b]; });
  const auto same = [](const PathClass& c, const SweepRun& r) {
    const auto eq = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); };
    return eq(c.length_steps, r.length_steps) && eq(c.deformation, r.deformation);
  };
  for (std::size_t i : order) {
    SweepRun& run = result.runs[i];
    if (run.status != PlanStatus::Solved) continue;
    int id = -1;
    for (auto& c : result.classes)
      if (same(c, run)) {
        id = c.id;
        break;
      }
    if (id < 0) {
      PathClass c;
      c.id = int(result.classes.size());
      c.length_steps = run.length_steps;
      c.length_m = run.length_m;
      c.deformation = run.deformation;
      c.p_min = c.p_max = run.p;
      c.waypoints = paths[i];
      result.classes.push_back(std::move(c));
      id = result.classes.back().id;
    }
    PathClass& c = result.classes[std::size_t(id)];
    c.p_min = std::min(c.p_min, run.p);
    c.p_max = std::max(c.p_max, run.p);
    ++c.runs;
    run.path_class = id;
  }
  for (auto& a : result.classes) {
    a.pareto = true;
    for (const auto& b : result.classes) {
      const double eps = 1e-9;
      const bool le = b.length_steps <= a.length_steps + eps && b.deformation <= a.deformation + eps;
      const bool lt = b.length_steps < a.length_steps - eps || b.deformation < a.deformation - eps;
      if (le && lt) {
        a.pareto = false;
        break;
      }
    }
  }
  result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace pliant::planners
