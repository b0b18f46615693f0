// pipeline.cpp — `pliant pipeline SCENARIO -o DIR`: plan → validate → calibrate → report in one
// command (docs/formats.md "Pipeline outputs"). 3-DOF scenes (scenario planner astar): the path
// classes of the p sweep, per variant; otherwise N seeded runs of each sampling planner. The
// trajectories are validated through the validation pool (a local pliant-validator on a free
// loopback port unless --server is given), calibrated with core/calibration.h, and reported as
// results.json / results.csv / summary.md (the paper's Table I form).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "pipeline_report.h"
#include "pliant/core/error.h"
#include "pliant/core/scenario.h"
#include "pliant/core/text.h"
#include "pliant/core/trajectory.h"
#include "pliant/planners/register.h"
#include "pliant/planners/sweep.h"
#include "pliant/sim_validator/pool.h"
#include "progress.h"

namespace pliant::tools {

using namespace pliant::core;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

/// The pliant-validator next to this executable: the build tree's ../sim_validator/tools/, or the
/// same bin directory when installed; PLIANT_VALIDATOR overrides.
std::string find_validator() {
  if (const char* env = std::getenv("PLIANT_VALIDATOR"); env && *env) {
    std::error_code ec;
    if (!fs::is_regular_file(env, ec))
      throw Error(format_error("PLIANT_VALIDATOR", env, "no such file (the pliant-validator executable)"));
    return env;
  }
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (const fs::path& p : {self.parent_path() / "pliant-validator",
                              self.parent_path().parent_path() / "sim_validator" / "tools" / "pliant-validator"})
      if (fs::is_regular_file(p, ec)) return p.string();
  throw Error(format_error(
      "--server", "",
      "no pliant-validator found next to " + self.string() + "; give --server HOST:PORT or set PLIANT_VALIDATOR"));
}

/// Deepest folder holding the scenario and every mesh it references (the local server's asset root).
std::string asset_root_for(const ScenarioConfig& cfg) {
  std::vector<fs::path> files = {fs::canonical(cfg.path)};
  for (const auto& ob : cfg.environment)
    if (ob.shape.kind == "mesh") files.push_back(fs::canonical(ob.shape.mesh_resolved));
  if (cfg.robot.shape.kind == "mesh") files.push_back(fs::canonical(cfg.robot.shape.mesh_resolved));
  if (cfg.robot.has_core && cfg.robot.core_shape.kind == "mesh")
    files.push_back(fs::canonical(cfg.robot.core_shape.mesh_resolved));
  fs::path root = files.front().parent_path();
  for (const auto& f : files) {
    fs::path common;
    auto a = root.begin(), b = f.begin();
    for (; a != root.end() && b != f.end() && *a == *b; ++a, ++b) common /= *a;
    root = common;
  }
  return root.string();
}

/// What to plan, resolved and checked before anything is built or written.
struct Plan {
  std::vector<ScenarioConfig> variants;  ///< one config per variant ("" = the scenario as written)
  bool sweep = false;                    ///< astar path classes (else seeded sampling runs)
  std::vector<std::string> planners;
  std::vector<double> p_values;
  std::map<std::string, std::string> settings;  ///< simulation settings for every validation
};

Plan resolve(const PipelineOptions& o) {
  Plan plan;
  std::error_code ec;
  if (!fs::is_regular_file(o.scenario, ec)) throw Error(o.scenario + ": file not found");
  const ScenarioConfig base = load_scenario(o.scenario);
  if (o.variants.empty()) {
    plan.variants.push_back(base);
  } else {
    const std::vector<std::string> names = o.variants == "all" ? base.variants : split_list(o.variants);
    if (names.empty())
      throw Error(format_error("--variants", o.variants,
                               o.variants == "all" ? "the scenario defines no variants" : "no variant named"));
    for (const auto& n : names) plan.variants.push_back(load_scenario(o.scenario, n));  // unknown names throw
  }
  plan.sweep = o.planners.empty() && base.planner.name == "astar";
  if (plan.sweep) {
    plan.p_values = planners::parse_p_range(o.p_range);
  } else {
    plan.planners = split_list(o.planners.empty() ? "trrt,gradient_trrt" : o.planners);
    if (plan.planners.empty()) throw Error(format_error("--planners", o.planners, "no planner named"));
    for (const auto& name : plan.planners) (void)create_planner(name, {});  // unknown names throw
  }
  if (o.runs < 1 || o.runs > 100000)
    throw Error(format_error("--runs", std::to_string(o.runs), "must be in [1, 100000]"));
  if (!(o.holdout >= 0.0 && o.holdout < 1.0))
    throw Error(format_error("--holdout", std::to_string(o.holdout), "must be in [0, 1)"));
  if (o.workers < 1 || o.workers > 256)
    throw Error(format_error("--workers", std::to_string(o.workers), "must be in [1, 256]"));
  if (!(o.timeout >= 0.0) || !std::isfinite(o.timeout))
    throw Error(format_error("--timeout", std::to_string(o.timeout), "must be a finite number >= 0"));
  plan.settings = parse_key_values(o.sets);
  return plan;
}

/// Create DIR (and its trajectories/ and validations/ folders); an existing file there is an error.
void make_output_dir(const std::string& dir) {
  std::error_code ec;
  if (dir.empty()) throw Error(format_error("-o", "", "give the output directory"));
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw Error(format_error("-o", dir, "exists and is not a directory"));
  for (const char* sub : {"trajectories", "validations"}) {
    fs::create_directories(fs::path(dir) / sub, ec);
    if (ec) throw Error(format_error("-o", dir, "cannot create directory: " + ec.message()));
  }
}

TrajectoryFile trajectory_of(const World& world, const ScenarioConfig& cfg, const std::string& planner,
                             std::vector<std::pair<std::string, std::string>> params, unsigned long long seed,
                             const PlanResult& res, double build_s) {
  TrajectoryFile t;
  t.planner = planner;
  t.params = std::move(params);
  t.seed = seed;
  t.status = res.status;
  t.message = res.message;
  t.plan_time = res.plan_time;
  t.build_time = build_s;
  t.scenario_path = fs::absolute(cfg.path).lexically_normal().string();
  t.scenario_name = cfg.name;
  t.scenario_sha256 = world.scenario_sha256;
  t.stats = res.stats;
  t.waypoints = res.waypoints;
  t.totals = compute_totals(res.waypoints, world.robot.radius());
  return t;
}

/// The astar path classes of one variant's p sweep (each class's lowest-p run is its trajectory).
void plan_sweep(const Plan& plan, const ScenarioConfig& cfg, const World& world, double build_s,
                std::vector<PipelineEntry>& out, bool quiet) {
  planners::SweepRequest req;
  req.world = &world;
  req.start = cfg.start;
  req.goal = cfg.goal;
  req.p_values = plan.p_values;
  for (const auto& [k, v] : cfg.planner.params)
    if (k != "p") req.params[k] = v;
  req.time_limit = cfg.planner.time_limit;
  const planners::SweepResult r = planners::run_sweep(req);
  if (!quiet)
    std::printf("sweep        %s: %zu values of p, %zu path classes, %.2f s\n",
                cfg.variant.empty() ? cfg.name.c_str() : cfg.variant.c_str(), r.runs.size(), r.classes.size(),
                r.wall_time);
  for (const auto& c : r.classes) {
    const planners::SweepRun* first = nullptr;
    for (const auto& run : r.runs)
      if (run.path_class == c.id && run.p == c.p_min) first = &run;
    PipelineEntry e;
    e.variant = cfg.variant;
    e.group = "C" + std::to_string(c.id);
    e.planner = "astar";
    e.id = (cfg.variant.empty() ? "" : cfg.variant + "_") + e.group;
    e.p = c.p_min;
    PlanResult res;
    res.status = PlanStatus::Solved;
    res.waypoints = c.waypoints;
    res.plan_time = first ? first->plan_time : 0.0;
    res.stats = {{"length_steps", c.length_steps}, {"p_min", c.p_min}, {"p_max", c.p_max}};
    auto params = std::vector<std::pair<std::string, std::string>>(req.params.begin(), req.params.end());
    char p[32];
    std::snprintf(p, sizeof p, "%.17g", c.p_min);
    params.push_back({"p", p});
    e.trajectory = trajectory_of(world, cfg, "astar", params, cfg.planner.seed, res, build_s);
    out.push_back(std::move(e));
  }
  for (const auto& run : r.runs)
    if (run.status != PlanStatus::Solved) {
      PipelineEntry e;
      e.variant = cfg.variant;
      char g[48];
      std::snprintf(g, sizeof g, "p=%g", run.p);
      e.group = g;
      e.planner = "astar";
      e.id = (cfg.variant.empty() ? "" : cfg.variant + "_") + "unsolved_" + g;
      e.p = run.p;
      e.status = to_string(run.status);
      e.reason = "astar at " + e.group + ": " + e.status;
      e.trajectory.plan_time = run.plan_time;
      out.push_back(std::move(e));
    }
}

/// N seeded runs (seeds 1..N) of each sampling planner on one variant.
void plan_runs(const Plan& plan, const PipelineOptions& o, const ScenarioConfig& cfg, const World& world,
               double build_s, std::vector<PipelineEntry>& out) {
  for (const auto& name : plan.planners) {
    std::map<std::string, std::string> params;
    if (name == cfg.planner.name) params = cfg.planner.params;  // scenario params belong to its planner
    for (unsigned seed = 1; seed <= o.runs; ++seed) {
      auto planner = create_planner(name, params);
      PlanRequest req;
      req.world = &world;
      req.start = cfg.start;
      req.goal = cfg.goal;
      req.seed = seed;
      req.time_limit = cfg.planner.time_limit;
      const PlanResult res = planner->solve(req);
      PipelineEntry e;
      e.variant = cfg.variant;
      e.group = name;
      e.planner = name;
      e.seed = seed;
      e.has_seed = true;
      e.id = (cfg.variant.empty() ? "" : cfg.variant + "_") + name + "_s" + std::to_string(seed);
      e.trajectory = trajectory_of(world, cfg, name, planner->params().values(), seed, res, build_s);
      if (res.status != PlanStatus::Solved) {
        e.status = to_string(res.status);
        e.reason = name + " seed " + std::to_string(seed) + ": " + e.status +
                   (res.message.empty() ? "" : ": " + one_line(res.message));
      }
      if (!o.quiet)
        std::printf("plan         %-28s %s  %.3f s  cost %.6g\n", e.id.c_str(), to_string(res.status), res.plan_time,
                    e.trajectory.totals.deformation);
      out.push_back(std::move(e));
    }
  }
}

}  // namespace

int run_pipeline(const PipelineOptions& o) {
  planners::register_builtin_planners();
  const auto t0 = Clock::now();
  const Plan plan = resolve(o);
  const std::string validator = o.servers.empty() ? find_validator() : std::string();
  make_output_dir(o.output);
  const fs::path dir(o.output);

  // 1. plan
  std::vector<PipelineEntry> entries;
  std::map<std::string, std::unique_ptr<World>> worlds;  // by variant, for the calibration
  for (const auto& cfg : plan.variants) {
    const auto tb = Clock::now();
    auto world = build_world(cfg);
    const double build_s = since(tb);
    check_endpoints(*world);
    if (plan.sweep)
      plan_sweep(plan, cfg, *world, build_s, entries, o.quiet);
    else
      plan_runs(plan, o, cfg, *world, build_s, entries);
    worlds[cfg.variant] = std::move(world);
  }
  std::vector<std::size_t> to_validate;
  for (std::size_t i = 0; i < entries.size(); ++i)
    if (entries[i].status.empty()) to_validate.push_back(i);
  if (to_validate.empty()) {
    std::fflush(stdout);
    std::string why = entries.empty() ? "no path class" : entries.front().reason;
    std::fprintf(stderr, "pliant: error: %s: no planner found a path (%s)\n", o.scenario.c_str(), why.c_str());
    return 3;
  }
  for (std::size_t i : to_validate)
    write_text_file_atomic((dir / "trajectories" / (entries[i].id + ".json")).string(),
                           trajectory_to_json(entries[i].trajectory));
  const double plan_s = since(t0);

  // 2. validate through the pool
  std::unique_ptr<sim_validator::LocalServer> local;
  sim_validator::PoolOptions pool;
  pool.servers = o.servers;
  if (pool.servers.empty()) {
    local = std::make_unique<sim_validator::LocalServer>(validator, asset_root_for(plan.variants.front()), o.workers);
    pool.servers.push_back(local->target());
  }
  if (o.timeout > 0.0) pool.deadline_s = o.timeout + 10.0;
  std::vector<sim_validator::PoolJob> jobs;
  for (std::size_t i : to_validate) {
    sim_validator::PoolJob job;
    job.id = entries[i].id;
    job.request.scenario_path = entries[i].trajectory.scenario_path;
    job.request.trajectory_json = trajectory_to_json(entries[i].trajectory);
    job.request.variant = entries[i].variant;
    job.request.settings = plan.settings;
    job.request.timeout_s = o.timeout;
    jobs.push_back(std::move(job));
  }
  if (!o.quiet)
    std::printf("validate     %zu trajectories on %zu server(s)%s\n", jobs.size(), pool.servers.size(),
                local ? (" (local " + local->target() + ")").c_str() : "");
  std::fflush(stdout);
  const bool tty = !o.quiet && isatty(2);
  const auto tv = Clock::now();
  const auto outcomes = sim_validator::validate_all(
      jobs, pool, [&](std::size_t done, std::size_t total, const sim_validator::PoolOutcome& last) {
        if (o.quiet) return;
        const std::string what = last.result.ok() ? last.result.status : last.result.code_name;
        if (tty)
          draw_progress_bar(done, total, last.id + " " + what + "          ");
        else
          std::fprintf(stderr, "[%zu/%zu] %s %s (%s)\n", done, total, last.id.c_str(), what.c_str(),
                       last.server.c_str());
      });
  const double validate_s = since(tv);
  for (std::size_t k = 0; k < to_validate.size(); ++k) {
    PipelineEntry& e = entries[to_validate[k]];
    const auto& out = outcomes[k];
    e.server = out.server;
    e.attempts = out.attempts;
    if (!out.result.ok()) {
      e.status = "failed";
      e.reason = out.result.code_name + ": " + one_line(out.result.error);
      continue;
    }
    e.status = out.result.status;
    e.reason = one_line(out.result.message);
    e.validation_json = out.result.result_json;
    e.wall_time = out.result.wall_time;
    write_text_file_atomic((dir / "validations" / (e.id + ".json")).string(), out.result.result_json);
  }
  local.reset();  // the local server is not needed any more
  // no validation produced a result (every request refused, every server gone): that is an error
  if (std::none_of(outcomes.begin(), outcomes.end(), [](const auto& out) { return out.result.ok(); })) {
    const auto& first = outcomes.front();
    throw Error(format_error(
        "validation", first.id,
        "no trajectory could be validated (" + first.result.code_name + ": " + one_line(first.result.error) + ")"));
  }

  // 3. calibrate, 4. report
  PipelineReport report;
  report.scenario = plan.variants.front();
  report.sweep = plan.sweep;
  report.holdout = o.holdout;
  report.servers = pool.servers;
  report.plan_s = plan_s;
  report.validate_s = validate_s;
  for (const auto& [variant, world] : worlds) report.worlds[variant] = world.get();
  write_pipeline_report(dir.string(), entries, report, o.quiet);
  if (!o.quiet) std::printf("total        %.1f s\n", since(t0));
  return 0;
}

}  // namespace pliant::tools
