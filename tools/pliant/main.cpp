// main.cpp — the `pliant` command line: argument parsing and the one-line error policy.
// Every failure prints exactly one line "pliant: error: ..." on stderr and exits non-zero.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.h"
#include "pliant/core/error.h"
#include "pliant/core/text.h"

int main(int argc, char** argv) {
  using namespace pliant::tools;
  CLI::App app{"pliant — motion planning through and with deformable objects, no physical simulation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pliant ") + PLIANT_VERSION);

  InspectOptions io;
  auto* inspect = app.add_subcommand("inspect", "build a scenario and report grid, materials, robot, costs, timings");
  inspect->add_option("scenario", io.scenario, "scenario YAML file")->required();
  inspect->add_option("--slice", io.slice, "write a PNG of D / S / SDF for a grid slice, e.g. z=0.12 (metres)");
  inspect->add_option("--slice-out", io.slice_out, "PNG path for --slice (default: <name>_slice_<axis>.png)");
  inspect->add_option("--json", io.json_out, "also write the report as JSON to this file");
  inspect->add_flag("--no-sdf", io.no_sdf, "skip building the signed distance field");
  inspect->add_option("--variant", io.variant, "apply one of the scenario's variants (material overrides)");

  PlanOptions po;
  long long seed = 0;
  double time_limit = 0;
  auto* plan = app.add_subcommand("plan", "plan from start to goal and write a trajectory");
  plan->add_option("scenario", po.scenario, "scenario YAML file")->required();
  plan->add_option("--planner", po.planner, "planner name (default: the scenario's planner.name)");
  plan->add_option("--set", po.sets, "planner parameter key=value (repeatable)");
  auto* seed_opt = plan->add_option("--seed", seed, "random seed in [0, 2^53] (default: the scenario's planner.seed)")
                       ->check(CLI::Range(0LL, 1LL << 53));
  auto* tl_opt = plan->add_option("--time-limit", time_limit, "seconds (default: the scenario's planner.time_limit)");
  plan->add_option("-o,--output", po.output, "trajectory JSON file to write");
  plan->add_option("--variant", po.variant, "apply one of the scenario's variants (material overrides)");
  plan->add_option("--calibration", po.calibration,
                   "calibration.yaml (pliant calibrate): report calibrated cost in m^3 (default: the scenario's "
                   "calibration section)");

  CalibrateOptions co;
  double calib_time_limit = 0;
  auto* calibrate =
      app.add_subcommand("calibrate", "validate trajectories in Bullet and fit planned cost to measured volume loss");
  calibrate->add_option("scenario", co.scenario, "scenario YAML file")->required();
  calibrate->add_option("trajectories", co.trajectories, "trajectory files (default: plan seeds 1..--runs)");
  calibrate->add_option("--planner", co.planner, "planner for the runs (default: the scenario's planner.name)");
  calibrate->add_option("--planner-set", co.planner_sets, "planner parameter key=value (repeatable)");
  auto* runs_opt = calibrate->add_option("--runs", co.runs, "planner runs, seeds 1..N (default 10)");
  auto* ctl_opt = calibrate->add_option("--time-limit", calib_time_limit,
                                        "seconds per planner run (default: the scenario's planner.time_limit)");
  calibrate->add_option("--server", co.servers,
                        "HOST:PORT of a pliant-validator serve (repeatable; default: replay in-process)");
  calibrate->add_option("--holdout", co.holdout, "share of the samples held out to test the fit, [0, 1) (default 0.5)");
  calibrate->add_option("--method", co.method,
                        "scale applied: ratio_mean, totals_least_squares (default) or per_material");
  calibrate->add_option("--variant", co.variant, "apply one of the scenario's variants");
  calibrate->add_option("--set", co.sets, "validator setting key=value (repeatable; docs/protocol.md)");
  calibrate->add_option("--jobs", co.jobs, "planners / replay processes at once (default: one per core)");
  calibrate->add_option("-o,--output", co.output, "calibration.yaml to write")->required();
  calibrate->add_option("--plot", co.plot, "PNG prefix: PREFIX_scatter.png and PREFIX_trajectory.png");
  calibrate->add_option("--samples", co.samples, "write every sample (planned and measured per waypoint) as JSON");
  calibrate->add_flag("-q,--quiet", co.quiet, "no progress bar");

  SweepOptions so;
  auto* sweep = app.add_subcommand("sweep", "run astar over many values of p; path classes and the Pareto front");
  sweep->add_option("scenario", so.scenario, "scenario YAML file")->required();
  sweep->add_option("--p", so.p_range, "FROM:TO:STEP or a comma list (default 0:1:0.01)");
  sweep->add_option("--set", so.sets, "other astar parameter key=value (repeatable)");
  sweep->add_option("--variant", so.variant, "apply one of the scenario's variants");
  sweep->add_option("-o,--output", so.output, "output prefix: writes PREFIX.json and PREFIX.csv");
  sweep->add_option("--plot", so.plot, "write a PNG of length vs deformation with the path classes");
  sweep->add_option("--threads", so.threads, "worker threads (default: all cores)");
  sweep->add_flag("-q,--quiet", so.quiet, "no progress bar");

  auto* planners = app.add_subcommand("planners", "list registered planners and their parameters");

  BenchOptions bo;
  bo.config_dir = PLIANT_CONFIG_DIR;
  auto* bench = app.add_subcommand("bench", "benchmarks of the planners (results as a Markdown table)");
  bench->require_subcommand(1);
  auto* bench_astar = bench->add_subcommand("astar", "astar time per scenario and variant, and the full p sweep");
  bench_astar->add_option("scenarios", bo.scenarios, "scenario files (default: triple_wall, multi_cost, pr2_foam)");
  bench_astar->add_option("--repeat", bo.repeat, "runs per measurement, best is reported (default 3)");
  bench_astar->add_option("--config-dir", bo.config_dir, "folder of the bundled configs");

  SamplingBenchOptions sbo;
  auto* bench_sampling =
      bench->add_subcommand("sampling", "Table I analogue: trrt and gradient_trrt at nFailMax 10/20 and ompl_trrt");
  bench_sampling->add_option("scenario", sbo.scenario, "scenario file (e.g. configs/wall_6dof.yaml)")->required();
  bench_sampling->add_option("--runs", sbo.runs, "runs per configuration, seeds 1..N (default 30)");
  bench_sampling->add_option("--time-limit", sbo.time_limit, "seconds per run (default 60)");
  bench_sampling->add_option("--set", sbo.sets, "parameter key=value for every configuration (repeatable)");
  bench_sampling->add_option("--variant", sbo.variant, "apply one of the scenario's variants");
  bench_sampling->add_option("--only", sbo.only, "run only these planners (trrt, gradient_trrt, ompl_trrt)");
  bench_sampling->add_option("-o,--output", sbo.output,
                             "prefix: writes PREFIX.md, PREFIX.csv and PREFIX.log (OMPL log)");

  ValidateOptions vo;
  auto* validate = app.add_subcommand("validate", "replay a trajectory on a running pliant-validator (Bullet)");
  validate->add_option("trajectory", vo.trajectory, "trajectory JSON (pliant plan -o)")->required();
  validate->add_option("--server", vo.server,
                       "HOST:PORT of pliant-validator serve (default: the scenario's validation.server)");
  validate->add_option("--scenario", vo.scenario, "scenario path as the server sees it (default: the trajectory's)");
  validate->add_option("--variant", vo.variant, "scenario variant the trajectory was planned with");
  validate->add_option("--set", vo.sets, "simulation setting key=value (repeatable; docs/protocol.md)");
  validate->add_option("--timeout", vo.timeout, "seconds (default: the server's limit)");
  validate->add_option("-o,--output", vo.output, "validation result JSON to write");
  validate->add_flag("-q,--quiet", vo.quiet, "no progress on stderr");

  PipelineOptions plo;
  auto* pipeline = app.add_subcommand("pipeline", "plan, validate in Bullet, calibrate and report (Table I) in one go");
  pipeline->add_option("scenario", plo.scenario, "scenario YAML file")->required();
  pipeline->add_option("-o,--output", plo.output, "output directory (created)")->required();
  pipeline->add_option("--server", plo.servers,
                       "HOST:PORT of a pliant-validator serve (repeatable; default: start one on a free port)");
  pipeline->add_option("--variants", plo.variants, "all, or a comma list of the scenario's variants");
  pipeline->add_option("--runs", plo.runs, "seeded runs per sampling planner, seeds 1..N (default 10)");
  pipeline->add_option("--planners", plo.planners,
                       "comma list of planners for seeded runs (default: astar path classes on astar scenarios, "
                       "else trrt,gradient_trrt)");
  pipeline->add_option("--p", plo.p_range, "p values of the astar sweep, FROM:TO:STEP or a list (default 0:1:0.01)");
  pipeline->add_option("--holdout", plo.holdout, "share of trajectories held out of the fit, [0, 1) (default 0.5)");
  pipeline->add_option("--set", plo.sets, "simulation setting key=value (repeatable; docs/protocol.md)");
  pipeline->add_option("--workers", plo.workers, "replays at once on the local server (default 2)");
  pipeline->add_option("--timeout", plo.timeout, "seconds per validation (default: the server's limit)");
  pipeline->add_flag("-q,--quiet", plo.quiet, "no progress output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "pliant: error: %s (see pliant --help)\n", pliant::core::one_line(e.what()).c_str());
    return 2;
  }
  return pliant::core::run_reporting_errors(
      "pliant",
      [&]() -> int {
        if (*inspect) return run_inspect(io);
        if (*plan) {
          if (*seed_opt) po.seed = static_cast<unsigned long long>(seed);
          if (*tl_opt) po.time_limit = time_limit;
          return run_plan(po);
        }
        if (*planners) return run_planners();
        if (*calibrate) {
          co.runs_given = runs_opt->count() > 0;
          if (*ctl_opt) co.time_limit = calib_time_limit;
          return run_calibrate(co);
        }
        if (*validate) return run_validate(vo);
        if (*sweep) return run_sweep(so);
        if (*pipeline) return run_pipeline(plo);
        if (*bench_astar) return run_bench_astar(bo);
        if (*bench_sampling) return run_bench_sampling(sbo);
        return 0;
      },
      " (lower grid size or raise grid.max_memory_mb)");
}
