// commands.cpp — implementations of `pliant inspect`, `pliant plan` and `pliant planners`.
#include "commands.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "local_replay.h"
#include "pliant/core/calibration.h"
#include "pliant/core/error.h"
#include "pliant/core/image.h"
#include "pliant/core/scenario.h"
#include "pliant/core/text.h"
#include "pliant/core/trajectory.h"
#include "pliant/planners/register.h"
#include "pliant/planners/sweep.h"
#include "plot.h"
#include "progress.h"

namespace pliant::tools {

using namespace pliant::core;
using nlohmann::json;

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string mb(double bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f MB", bytes / (1024.0 * 1024.0));
  return buf;
}

std::string fmt_cost(double c) {
  if (std::isnan(c)) return "NaN (infeasible)";
  if (std::isinf(c)) return "inf (forbidden)";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", c);
  return buf;
}

std::string fmt_material(const Material& m) {
  char buf[96];
  if (std::isnan(m.sensitivity))
    std::snprintf(buf, sizeof buf, "D=%.3g S=forbidden", m.deformability);
  else
    std::snprintf(buf, sizeof buf, "D=%.3g S=%.4g", m.deformability, m.sensitivity);
  return buf;
}

json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::unique_ptr<World> load_world(const std::string& path, const std::string& variant, double* seconds) {
  const auto t0 = Clock::now();
  ScenarioConfig cfg = load_scenario(path, variant);
  auto world = build_world(cfg);
  if (seconds) *seconds = since(t0);
  return world;
}

}  // namespace

int run_inspect(const InspectOptions& o) {
  double build_s = 0;
  // parse the slice request before the (possibly long) build, so a typo fails fast
  std::optional<SliceRequest> slice;
  if (!o.slice.empty()) {
    const auto eq = o.slice.find('=');
    const std::string axis = o.slice.substr(0, eq);
    if (eq == std::string::npos || axis.size() != 1 || std::string("xyz").find(axis) == std::string::npos)
      throw Error(format_error("--slice", o.slice, "expected AXIS=VALUE with AXIS one of x, y, z (e.g. z=0.12)"));
    SliceRequest r;
    r.axis = int(std::string("xyz").find(axis));
    const std::string v = o.slice.substr(eq + 1);
    if (!parse_double(v, r.value) || !std::isfinite(r.value))
      throw Error(format_error("--slice", o.slice, "'" + v + "' is not a finite number"));
    slice = r;
  }
  auto world = load_world(o.scenario, o.variant, &build_s);
  const World& w = *world;
  const GridSpec& spec = w.grid->spec();
  check_endpoints(w);

  // voxel counts per distinct material
  std::map<std::pair<float, float>, std::size_t> per_material;
  std::size_t free_voxels = 0, nan_voxels = 0;
  for (std::size_t i = 0; i < w.grid->size(); ++i) {
    if (!w.grid->occupied(i)) {
      ++free_voxels;
      continue;
    }
    const float s = w.grid->sensitivity(i);
    if (std::isnan(s)) ++nan_voxels;
    ++per_material[{w.grid->deformability(i), std::isnan(s) ? -1.0f : s}];
  }
  double sdf_s = 0, sdf_min = 0, sdf_max = 0;
  const SignedDistanceField* sdf = nullptr;
  if (!o.no_sdf) {
    sdf = &w.sdf();
    sdf_s = w.times.sdf;  // measured by World::sdf() when it builds the field
    for (float v : sdf->data()) {
      sdf_min = std::min(sdf_min, double(v));
      sdf_max = std::max(sdf_max, double(v));
    }
  }
  const double c_start = w.cost.evaluate(w.config.start.isometry());
  const double c_goal = w.cost.evaluate(w.config.goal.isometry());

  std::printf("scenario     %s (%s)\n", w.config.name.c_str(), o.scenario.c_str());
  std::printf("sha256       %s\n", w.scenario_sha256.c_str());
  std::printf("grid         %d x %d x %d = %zu voxels, resolution %.4g m, origin [%.4g, %.4g, %.4g], outside=%s\n",
              spec.dims.x(), spec.dims.y(), spec.dims.z(), spec.size(), spec.resolution, spec.origin.x(),
              spec.origin.y(), spec.origin.z(), to_string(w.cost.outside_policy()));
  std::printf("memory       grid %s, cost tables %s, sdf %s\n", mb(double(w.grid->memory_bytes())).c_str(),
              mb(double(w.cost.memory_bytes())).c_str(), mb(sdf ? double(spec.size() * 4) : 0.0).c_str());
  std::printf("voxels       free %zu, occupied %zu\n", free_voxels, spec.size() - free_voxels);
  for (const auto& [m, count] : per_material) {
    Material mat{m.first, m.second < 0 ? std::nan("") : double(m.second)};
    if (per_material.size() <= 12) std::printf("  material   %-28s %zu\n", fmt_material(mat).c_str(), count);
  }
  if (per_material.size() > 12) std::printf("  (%zu distinct materials: padding or profiles)\n", per_material.size());
  std::printf("objects      %zu\n", w.objects.size());
  for (const auto& ob : w.objects)
    std::printf("  %-18s %-8s %-24s %zu voxels%s\n", ob.name.c_str(), ob.kind.c_str(),
                fmt_material(ob.material).c_str(), ob.voxels,
                ob.padding_voxels ? (", " + std::to_string(ob.padding_voxels) + " padding").c_str() : "");
  std::printf("robot        %zu points, radius %.4g m\n", w.robot.size(), w.robot.radius());
  for (const auto& g : w.robot.groups())
    std::printf("  material   %-28s %zu points\n", fmt_material(g.material).c_str(), g.end - g.begin);
  std::printf("start        [%.4g, %.4g, %.4g] cost %s\n", w.config.start.position.x(), w.config.start.position.y(),
              w.config.start.position.z(), fmt_cost(c_start).c_str());
  std::printf("goal         [%.4g, %.4g, %.4g] cost %s\n", w.config.goal.position.x(), w.config.goal.position.y(),
              w.config.goal.position.z(), fmt_cost(c_goal).c_str());
  if (sdf) std::printf("sdf          range [%.4g, %.4g] m\n", sdf_min, sdf_max);
  std::printf(
      "build        total %.3f s (meshes %.3f, voxelize %.3f, materials %.3f, robot %.3f, cost %.3f), sdf %.3f s\n",
      build_s, w.times.meshes, w.times.voxelize, w.times.materials, w.times.robot, w.times.cost_field, sdf_s);
  std::printf("cost kernel  %s\n", CostField::simd_available() ? "avx2" : "scalar");

  if (slice) {
    int layer = 0;
    const Image im = render_slice(*w.grid, sdf, *slice, &layer);
    std::string out = o.slice_out;
    if (out.empty()) out = w.config.name + "_slice_" + std::string(1, "xyz"[slice->axis]) + ".png";
    write_png(out, im);
    std::printf("slice        %c=%g (layer %d) -> %s (%dx%d: D | S | SDF)\n", "xyz"[slice->axis], slice -> value, layer,
                out.c_str(), im.width, im.height);
  }
  if (!o.json_out.empty()) {
    json j;
    j["format"] = "pliant.inspect";
    j["version"] = 1;
    j["scenario"] = {{"path", o.scenario}, {"name", w.config.name}, {"sha256", w.scenario_sha256}};
    j["grid"] = {{"dims", {spec.dims.x(), spec.dims.y(), spec.dims.z()}},
                 {"voxels", spec.size()},
                 {"resolution", spec.resolution},
                 {"origin", {spec.origin.x(), spec.origin.y(), spec.origin.z()}},
                 {"free", free_voxels},
                 {"occupied", spec.size() - free_voxels},
                 {"forbidden", nan_voxels}};
    json objs = json::array();
    for (const auto& ob : w.objects)
      objs.push_back(
          {{"name", ob.name}, {"kind", ob.kind}, {"voxels", ob.voxels}, {"padding_voxels", ob.padding_voxels}});
    j["objects"] = objs;
    j["robot"] = {{"points", w.robot.size()}, {"radius", w.robot.radius()}};
    j["start_cost"] = jnum(c_start);
    j["goal_cost"] = jnum(c_goal);
    j["timing"] = {{"build_s", build_s}, {"sdf_s", sdf_s}};
    if (sdf) j["sdf"] = {{"min", sdf_min}, {"max", sdf_max}};
    write_text_file_atomic(o.json_out, j.dump(2) + "\n");
  }
  return 0;
}

TrajectoryFile make_trajectory_file(const std::string& scenario_path, const World& world,
                                    const std::string& planner_name, const Planner& planner, const PlanRequest& req,
                                    const PlanResult& res, double build_s) {
  TrajectoryFile t;
  t.planner = planner_name;
  t.params = planner.params().values();
  t.seed = req.seed;
  t.status = res.status;
  t.message = res.message;
  t.plan_time = res.plan_time;
  t.build_time = build_s;
  t.scenario_path = std::filesystem::absolute(scenario_path).lexically_normal().string();
  t.scenario_name = world.config.name;
  t.scenario_sha256 = world.scenario_sha256;
  t.stats = res.stats;
  t.waypoints = res.waypoints;
  t.totals = compute_totals(res.waypoints, world.robot.radius());
  return t;
}

namespace {

/// The calibration `plan` applies: --calibration, else the scenario's calibration section. A
/// calibration file is checked against this scenario (hash without its calibration section, variant,
/// validator settings) before planning.
struct PlanCalibration {
  std::string source;
  CalibrationResult result;
};

std::optional<PlanCalibration> plan_calibration(const std::string& option, const ScenarioConfig& cfg) {
  const std::string file = !option.empty() ? option : cfg.calibration.file_resolved;
  if (file.empty()) {
    if (!cfg.calibration.has_scale) return std::nullopt;
    if (cfg.calibration.unit != "m^3")
      throw Error(format_error(cfg.path, "calibration.unit",
                               "'" + cfg.calibration.unit + "': pliant plan reports calibrated cost in m^3 only"));
    PlanCalibration c;
    c.source = "scenario calibration.scale";
    c.result.method = CalibrationMethod::TotalsLeastSquares;
    c.result.scale = cfg.calibration.scale;
    return c;
  }
  const CalibrationFile f = read_calibration(file);
  CalibrationTarget target;
  target.scenario_path = cfg.path;
  target.scenario_sha256 = calibration_scenario_sha256(cfg);
  target.variant = cfg.variant;
  target.validator_settings = reported_settings(sim_validator::config_from_scenario(cfg));
  check_calibration(f, file, target);
  return PlanCalibration{file, f.result};
}

}  // namespace

int run_plan(const PlanOptions& o) {
  planners::register_builtin_planners();
  const auto sets = parse_key_values(o.sets);  // before building the world, so a typo fails fast
  ScenarioConfig cfg = load_scenario(o.scenario, o.variant);
  const std::optional<PlanCalibration> calibration = plan_calibration(o.calibration, cfg);
  const std::string name = o.planner.empty() ? cfg.planner.name : o.planner;
  std::map<std::string, std::string> params;
  if (name == cfg.planner.name) params = cfg.planner.params;  // scenario params belong to its planner
  for (const auto& kv : sets) params[kv.first] = kv.second;
  auto planner = create_planner(name, params);
  const auto t0 = Clock::now();
  auto world = build_world(cfg);
  const double build_s = since(t0);
  check_endpoints(*world);

  PlanRequest req;
  req.world = world.get();
  req.start = cfg.start;
  req.goal = cfg.goal;
  req.seed = o.seed ? *o.seed : cfg.planner.seed;
  req.time_limit = o.time_limit ? *o.time_limit : cfg.planner.time_limit;
  if (!(req.time_limit > 0) || !std::isfinite(req.time_limit))
    throw Error(format_error("--time-limit", std::to_string(req.time_limit), "must be a positive number of seconds"));
  PlanResult res = planner->solve(req);

  TrajectoryFile t = make_trajectory_file(o.scenario, *world, name, *planner, req, res, build_s);
  if (calibration) {
    TrajectoryCalibration c;
    c.source = calibration->source;
    c.method = calibration->source == "scenario calibration.scale" ? "manual" : to_string(calibration->result.method);
    c.scale = calibration->result.scale;
    c.waypoint_cost_m3 = calibrated_waypoint_costs(calibration->result, *world, t.waypoints);
    for (double v : c.waypoint_cost_m3) c.total_m3 += v;
    t.calibration = c;
  }
  if (!o.output.empty()) write_text_file_atomic(o.output, trajectory_to_json(t));

  std::printf("planner      %s (seed %llu)\n", name.c_str(), t.seed);
  std::printf("status       %s%s%s\n", to_string(res.status), res.message.empty() ? "" : ": ", res.message.c_str());
  std::printf("time         plan %.4f s, world build %.3f s\n", res.plan_time, build_s);
  if (res.status == PlanStatus::Solved) {
    std::printf("path         %zu waypoints, length %.4f m", t.totals.waypoints, t.totals.length_m);
    if (res.stats.count("length_steps")) std::printf(" (%.4f voxel steps)", res.stats.at("length_steps"));
    std::printf(", rotation %.3f rad, deformation %.6g, cost integral %.6g\n", t.totals.rotation_rad,
                t.totals.deformation, t.totals.cost_integral);
    if (t.calibration)
      std::printf("calibrated   %.6g m^3 (%s, scale %.6g m^3 per cost unit, %s)\n", t.calibration->total_m3,
                  t.calibration->method.c_str(), t.calibration->scale, t.calibration->source.c_str());
    if (res.stats.count("expansions"))
      std::printf("search       %.0f expansions, %.0f unique states evaluated\n", res.stats.at("expansions"),
                  res.stats.at("states_evaluated"));
  }
  if (!o.output.empty()) std::printf("trajectory   %s\n", o.output.c_str());
  if (res.status != PlanStatus::Solved) {
    std::fflush(stdout);
    std::fprintf(stderr, "pliant: error: %s: %s: %s%s\n", name.c_str(), to_string(res.status), res.message.c_str(),
                 o.output.empty() ? "" : (" (status written to " + o.output + ")").c_str());
    return 3;
  }
  return 0;
}

int run_planners() {
  planners::register_builtin_planners();
  for (const auto& info : registered_planners()) {
    std::printf("%s — %s\n", info.name.c_str(), info.description.c_str());
    auto p = info.factory();
    for (const auto& pi : p->params().info())
      std::printf("  %-16s %-7s default %-10s range %-16s %s\n", pi.name.c_str(), pi.type.c_str(),
                  pi.default_value.c_str(), pi.range.c_str(), pi.description.c_str());
  }
  return 0;
}

int run_sweep(const SweepOptions& o) {
  planners::register_builtin_planners();
  const std::vector<double> ps = planners::parse_p_range(o.p_range);
  const auto sets = parse_key_values(o.sets);
  if (sets.count("p")) throw Error(format_error("--set", "p", "p is swept; use --p"));
  {  // validate the parameters before the build
    auto probe = create_planner("astar", sets);
    (void)probe;
  }
  const auto t0 = Clock::now();
  ScenarioConfig cfg = load_scenario(o.scenario, o.variant);
  auto world = build_world(cfg);
  const double build_s = since(t0);
  check_endpoints(*world);

  planners::SweepRequest req;
  req.world = world.get();
  req.start = cfg.start;
  req.goal = cfg.goal;
  req.p_values = ps;
  req.params = sets;
  req.threads = o.threads;
  req.time_limit = cfg.planner.time_limit;
  std::mutex bar_mutex;
  const bool tty = !o.quiet && isatty(2);
  if (tty)
    req.progress = [&](std::size_t done, std::size_t total) {
      std::lock_guard<std::mutex> lock(bar_mutex);
      draw_progress_bar(done, total);
    };
  const planners::SweepResult r = planners::run_sweep(req);

  const std::string title = cfg.name + (cfg.variant.empty() ? "" : " / " + cfg.variant);
  std::printf("sweep        %s: %zu values of p, %zu path classes, %.3f s (lattice costs %.3f s, build %.3f s)\n",
              title.c_str(), r.runs.size(), r.classes.size(), r.wall_time, r.lattice_time, build_s);
  std::printf("%-6s %-8s %-12s %-12s %-12s %s\n", "class", "pareto", "length", "length_m", "deformation", "p range");
  for (const auto& c : r.classes)
    std::printf("C%-5d %-8s %-12.4f %-12.4f %-12.6g %g..%g (%zu runs)\n", c.id, c.pareto ? "yes" : "no", c.length_steps,
                c.length_m, c.deformation, c.p_min, c.p_max, c.runs);
  std::size_t unsolved = 0;
  for (const auto& run : r.runs) unsolved += run.status != PlanStatus::Solved;
  if (unsolved) std::printf("unsolved     %zu runs (see the status column)\n", unsolved);
  const bool none_solved = unsolved == r.runs.size();

  if (!o.output.empty()) {
    json j;
    j["format"] = "pliant.sweep";
    j["version"] = 1;
    j["scenario"] = {{"path", std::filesystem::absolute(o.scenario).lexically_normal().string()},
                     {"name", cfg.name},
                     {"variant", cfg.variant},
                     {"sha256", world->scenario_sha256}};
    json params = json::object();
    for (const auto& [k, v] : sets) params[k] = v;
    j["planner"] = {{"name", "astar"}, {"params", params}};
    j["timing"] = {{"build_s", build_s}, {"lattice_s", r.lattice_time}, {"sweep_s", r.wall_time}};
    json runs = json::array();
    std::ostringstream csv;
    csv << "p,status,length_steps,length_m,deformation,expansions,plan_s,class,pareto\n";
    for (const auto& run : r.runs) {
      const bool pareto = run.path_class >= 0 && r.classes[std::size_t(run.path_class)].pareto;
      runs.push_back({{"p", run.p},
                      {"status", to_string(run.status)},
                      {"length_steps", run.length_steps},
                      {"length_m", run.length_m},
                      {"deformation", run.deformation},
                      {"expansions", run.expansions},
                      {"plan_s", run.plan_time},
                      {"class", run.path_class},
                      {"pareto", pareto}});
      char line[256];
      std::snprintf(line, sizeof line, "%.6g,%s,%.6f,%.6f,%.6f,%.0f,%.6f,%d,%d\n", run.p, to_string(run.status),
                    run.length_steps, run.length_m, run.deformation, run.expansions, run.plan_time, run.path_class,
                    pareto ? 1 : 0);
      csv << line;
    }
    j["runs"] = runs;
    json classes = json::array(), front = json::array();
    for (const auto& c : r.classes) {
      json wps = json::array();
      for (const auto& w : c.waypoints)
        wps.push_back(
            {{"position", {w.pose.position.x(), w.pose.position.y(), w.pose.position.z()}}, {"cost", w.cost}});
      classes.push_back({{"id", c.id},
                         {"length_steps", c.length_steps},
                         {"length_m", c.length_m},
                         {"deformation", c.deformation},
                         {"p_min", c.p_min},
                         {"p_max", c.p_max},
                         {"runs", c.runs},
                         {"pareto", c.pareto},
                         {"waypoints", wps}});
      if (c.pareto) front.push_back(c.id);
    }
    j["classes"] = classes;
    j["pareto_front"] = front;
    write_text_file_atomic(o.output + ".json", j.dump(2) + "\n");
    write_text_file_atomic(o.output + ".csv", csv.str());
    std::printf("written      %s.json %s.csv\n", o.output.c_str(), o.output.c_str());
  }
  if (!o.plot.empty()) {
    write_png(o.plot, plot_pareto(r, title));
    std::printf("plot         %s\n", o.plot.c_str());
  }
  if (none_solved) {
    std::fflush(stdout);
    std::fprintf(stderr, "pliant: error: sweep: no value of p found a path (%s)\n",
                 r.runs.empty() ? "no runs" : to_string(r.runs.front().status));
    return 3;
  }
  return 0;
}

}  // namespace pliant::tools
