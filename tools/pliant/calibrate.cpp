// calibrate.cpp — `pliant calibrate`: plan (or read) trajectories, validate them in Bullet (forked
// in-process replays or a pool of pliant-validator servers), fit planned Eq. 1 cost to measured volume
// loss (core/calibration.h) and write calibration.yaml, the samples and the plots.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "calibration_plots.h"
#include "commands.h"
#include "local_replay.h"
#include "pliant/core/calibration.h"
#include "pliant/core/error.h"
#include "pliant/core/text.h"
#include "pliant/core/trajectory.h"
#include "pliant/planners/register.h"
#include "pliant/sim_validator/pool.h"
#include "plot.h"

namespace pliant::tools {

using core::Error;
using core::format_error;
using nlohmann::json;

namespace {

void check_output_path(const std::string& path, const std::string& option) {
  namespace fs = std::filesystem;
  const fs::path out(path);
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(format_error(option, path, "output directory does not exist"));
  if (fs::is_directory(out, ec)) throw Error(format_error(option, path, "is a directory, expected a file name"));
}

/// A progress bar on stderr (only when it is a terminal).
struct Bar {
  bool on = false;
  std::mutex mutex;
  void show(const char* what, std::size_t done, std::size_t total) {
    if (!on || total == 0) return;
    std::lock_guard<std::mutex> lock(mutex);
    const int width = 40, fill = int(width * done / total);
    std::fprintf(stderr, "\r%-9s [%s%s] %zu/%zu", what, std::string(std::size_t(fill), '#').c_str(),
                 std::string(std::size_t(width - fill), ' ').c_str(), done, total);
    if (done == total) std::fprintf(stderr, "\n");
  }
};

/// Plan seeds 1..runs, `jobs` planners at a time (each its own planner object; the world is shared).
std::vector<core::TrajectoryFile> plan_runs(const std::string& scenario_path, const core::World& world,
                                            const std::string& name, const std::map<std::string, std::string>& params,
                                            unsigned runs, double time_limit, unsigned jobs, double build_s, Bar& bar) {
  std::vector<std::unique_ptr<core::Planner>> planners;
  for (unsigned i = 0; i < runs; ++i) planners.push_back(core::create_planner(name, params));
  std::vector<core::TrajectoryFile> out(runs);
  std::atomic<unsigned> next{0}, done{0};
  const auto worker = [&] {
    for (unsigned i; (i = next++) < runs;) {
      core::PlanRequest req;
      req.world = &world;
      req.start = world.config.start;
      req.goal = world.config.goal;
      req.seed = i + 1;
      req.time_limit = time_limit;
      const core::PlanResult res = planners[i]->solve(req);
      out[i] = make_trajectory_file(scenario_path, world, name, *planners[i], req, res, build_s);
      bar.show("planning", ++done, runs);
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < std::min(jobs, runs); ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  return out;
}

std::string sample_id(const std::string& planner, unsigned long long seed) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "-seed%04llu", seed);
  return planner + buf;
}

json samples_json(const core::CalibrationFile& file, const std::vector<core::CalibrationSample>& samples) {
  const core::CalibrationResult& r = file.result;
  json out;
  out["format"] = "pliant.calibration_samples";
  out["version"] = 1;
  out["scenario"] = {
      {"name", file.scenario_name}, {"variant", file.scenario_variant}, {"sha256", file.scenario_sha256}};
  out["method"] = core::to_string(r.method);
  out["scale"] = r.scale;
  json list = json::array();
  for (const auto& s : samples) {
    const bool train = std::count(r.train_ids.begin(), r.train_ids.end(), s.id) > 0;
    const bool held = std::count(r.heldout_ids.begin(), r.heldout_ids.end(), s.id) > 0;
    json j = {{"id", s.id},         {"planner", s.planner}, {"seed", s.seed},
              {"status", s.status}, {"reason", s.reason},   {"split", train ? "train" : held ? "heldout" : "excluded"}};
    if (s.usable()) {
      j["planned_total"] = s.planned_total;
      j["measured_total_m3"] = s.measured_total_m3;
      j["calibrated_total_m3"] = r.predict_total(s.planned_total, s.planned_by_material);
      j["planned_by_material"] = s.planned_by_material;
      json wps = json::array();
      for (std::size_t i = 0; i < s.planned.size(); ++i)
        wps.push_back({{"index", s.waypoint_index[i]}, {"planned", s.planned[i]}, {"measured_m3", s.measured_m3[i]}});
      j["waypoints"] = wps;
    }
    list.push_back(j);
  }
  out["samples"] = list;
  return out;
}

}  // namespace

int run_calibrate(const CalibrateOptions& o) {
  planners::register_builtin_planners();
  if (!(o.holdout >= 0.0 && o.holdout < 1.0))
    throw Error(format_error("--holdout", std::to_string(o.holdout), "must be in [0, 1)"));
  if (o.trajectories.empty() && o.runs == 0) throw Error(format_error("--runs", "0", "must be at least 1"));
  if (!o.trajectories.empty() && (o.runs_given || !o.planner.empty() || !o.planner_sets.empty()))
    throw Error(format_error("--runs", "", "give trajectory files or --planner/--runs/--planner-set, not both"));
  const core::CalibrationMethod method = [&] {
    try {
      return core::calibration_method_from_string(o.method);
    } catch (const Error& e) {
      throw Error(format_error("--method", o.method, e.what()));
    }
  }();
  const auto sets = core::parse_key_values(o.sets);
  const auto planner_sets = core::parse_key_values(o.planner_sets, "--planner-set");
  check_output_path(o.output, "-o");
  if (!o.samples.empty()) check_output_path(o.samples, "--samples");
  if (!o.plot.empty()) check_output_path(o.plot + "_scatter.png", "--plot");

  core::ScenarioConfig cfg = core::load_scenario(o.scenario, o.variant);
  sim_validator::ReplayConfig rc = sim_validator::config_from_scenario(cfg);
  for (const auto& [k, v] : sets) sim_validator::apply_setting(rc, k, v);
  sim_validator::validate_config(rc);
  const std::string name = o.planner.empty() ? cfg.planner.name : o.planner;
  std::map<std::string, std::string> params;
  if (o.trajectories.empty()) {
    if (name == cfg.planner.name) params = cfg.planner.params;
    for (const auto& kv : planner_sets) params[kv.first] = kv.second;
    (void)core::create_planner(name, params);  // unknown planner or parameter: fail before the build
  }
  const double time_limit = o.time_limit ? *o.time_limit : cfg.planner.time_limit;
  if (!(time_limit > 0) || !std::isfinite(time_limit))
    throw Error(format_error("--time-limit", std::to_string(time_limit), "must be a positive number of seconds"));
  const auto t0 = std::chrono::steady_clock::now();
  auto world = core::build_world(cfg);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  core::check_endpoints(*world);
  const std::string scenario_abs = std::filesystem::absolute(o.scenario).lexically_normal().string();
  const unsigned jobs = o.jobs ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  Bar bar;
  bar.on = !o.quiet && isatty(2);

  // 1. trajectories
  // Every trajectory is validated as its JSON text reads back (a file's bytes, or a planned run written
  // out), in-process as on a server, so both paths replay bit-identical waypoints.
  std::vector<core::TrajectoryFile> trajs;
  std::vector<std::string> ids, texts;
  if (!o.trajectories.empty()) {
    std::map<std::string, int> seen;
    for (const auto& path : o.trajectories) {
      std::error_code missing;
      if (!std::filesystem::is_regular_file(path, missing)) throw Error(path + ": file not found");
      texts.push_back(core::read_file(path));
      core::TrajectoryFile t = core::trajectory_from_json(texts.back(), path);
      if (t.scenario_sha256 != world->scenario_sha256)
        throw Error(format_error(path, "scenario.sha256",
                                 "trajectory was planned for another scenario ('" + t.scenario_name + "', " +
                                     t.scenario_sha256 + "), not " + o.scenario + " (" + world->scenario_sha256 + ")"));
      std::string id = std::filesystem::path(path).stem().string();
      if (seen[id]++) id += "-" + std::to_string(seen[id]);
      ids.push_back(id);
      trajs.push_back(std::move(t));
    }
  } else {
    trajs = plan_runs(scenario_abs, *world, name, params, o.runs, time_limit, jobs, build_s, bar);
    for (auto& t : trajs) {
      ids.push_back(sample_id(name, t.seed));
      texts.push_back(core::trajectory_to_json(t));
      t = core::trajectory_from_json(texts.back(), ids.back());
    }
  }

  // 2. validation of the solved trajectories
  const core::MaterialLabels labels = core::label_materials(*world);
  std::vector<core::CalibrationSample> samples(trajs.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < trajs.size(); ++i) {
    if (trajs[i].status == core::PlanStatus::Solved && !trajs[i].waypoints.empty()) {
      todo.push_back(i);
      continue;
    }
    samples[i] = core::failed_sample(trajs[i], ids[i], "");
    samples[i].status = "invalid";
    samples[i].reason = std::string("planner status ") + core::to_string(trajs[i].status) +
                        (trajs[i].message.empty() ? "" : ": " + trajs[i].message);
  }
  std::vector<core::TrajectoryFile> to_replay;
  for (std::size_t i : todo) to_replay.push_back(trajs[i]);
  if (o.servers.empty()) {
    const auto outcomes = replay_in_children(*world, to_replay, rc, jobs,
                                             [&](std::size_t d, std::size_t n) { bar.show("replaying", d, n); });
    for (std::size_t k = 0; k < todo.size(); ++k) {
      const std::size_t i = todo[k];
      samples[i] = outcomes[k].ok ? core::make_sample(trajs[i], outcomes[k].result_json, *world, labels, ids[i])
                                  : core::failed_sample(trajs[i], ids[i], outcomes[k].error);
    }
  } else {
    std::vector<sim_validator::PoolJob> pool_jobs;
    for (std::size_t k = 0; k < todo.size(); ++k) {
      sim_validator::PoolJob j;
      j.id = ids[todo[k]];
      j.request.scenario_path = scenario_abs;
      j.request.trajectory_json = texts[todo[k]];
      j.request.variant = o.variant;
      j.request.settings = sets;
      pool_jobs.push_back(std::move(j));
    }
    sim_validator::PoolOptions po;
    po.servers = o.servers;
    const auto outcomes = sim_validator::validate_all(
        pool_jobs, po,
        [&](std::size_t d, std::size_t n, const sim_validator::PoolOutcome&) { bar.show("validating", d, n); });
    for (std::size_t k = 0; k < todo.size(); ++k) {
      const std::size_t i = todo[k];
      const auto& r = outcomes[k].result;
      samples[i] = r.ok()
                       ? core::make_sample(trajs[i], r.result_json, *world, labels, ids[i])
                       : core::failed_sample(trajs[i], ids[i],
                                             (outcomes[k].server.empty() ? "" : "server " + outcomes[k].server + ": ") +
                                                 r.code_name + ": " + r.error + " (" +
                                                 std::to_string(outcomes[k].attempts) + " attempts)");
    }
  }

  // 3. every result must come from the same validator settings
  core::CalibrationFile file;
  const core::CalibrationSample* first = nullptr;
  for (const auto& s : samples) {
    if (s.validator_settings.empty()) continue;
    if (!first) {
      first = &s;
      continue;
    }
    for (const auto& [k, v] : first->validator_settings) {
      auto it = s.validator_settings.find(k);
      const std::string other = it == s.validator_settings.end() ? "(missing)" : it->second;
      if (other != v)
        throw Error(format_error("validator settings", k,
                                 "differ between samples " + first->id + " (" + v + ") and " + s.id + " (" + other +
                                     "): the servers run different validator settings"));
    }
  }
  file.validator_settings = first ? first->validator_settings : reported_settings(rc);
  file.scenario_name = cfg.name;
  file.scenario_variant = cfg.variant;
  file.scenario_sha256 = core::calibration_scenario_sha256(cfg);

  core::CalibrationRequest req;
  req.samples = samples;
  req.holdout_fraction = o.holdout;
  req.method = method;
  file.result = core::run_calibration(req);  // no usable sample: one error line naming the first excluded
  const core::CalibrationResult& r = file.result;
  for (const auto& e : r.excluded)
    std::fprintf(stderr, "pliant: warning: sample %s excluded (%s): %s\n", e.id.c_str(), e.status.c_str(),
                 e.reason.c_str());

  core::write_text_file_atomic(o.output, core::calibration_to_yaml(file));
  if (!o.samples.empty()) core::write_text_file_atomic(o.samples, samples_json(file, samples).dump(2) + "\n");
  if (!o.plot.empty()) write_plots(o.plot, file, samples, trajs, *world);

  std::printf("calibration  %s%s: %zu samples, %zu train, %zu held out, %zu excluded\n", cfg.name.c_str(),
              cfg.variant.empty() ? "" : (" / " + cfg.variant).c_str(), r.samples, r.train_ids.size(),
              r.heldout_ids.size(), r.excluded.size());
  std::printf("%-22s %-14s %-9s %-16s %s\n", "fit", "scale (m^3)", "R^2", "held-out mean", "held-out max");
  for (auto m : {core::CalibrationMethod::RatioMean, core::CalibrationMethod::TotalsLeastSquares,
                 core::CalibrationMethod::PerMaterial}) {
    const core::FitStats& f = r.fit(m);
    if (!f.available) {
      std::printf("%-22s not available: %s\n", core::to_string(m), f.note.c_str());
      continue;
    }
    std::string scale;
    char buf[64];
    if (m == core::CalibrationMethod::PerMaterial) {
      for (const auto& [k, v] : f.material_scales) {
        std::snprintf(buf, sizeof buf, "%s%s=%.4g", scale.empty() ? "" : " ", k.c_str(), v);
        scale += buf;
      }
    } else {
      std::snprintf(buf, sizeof buf, "%.6g", f.scale);
      scale = buf;
    }
    std::printf("%-22s %-14s %-9.4f %-16.4f %.4f%s\n", core::to_string(m), scale.c_str(), f.r2,
                f.heldout_mean_rel_error, f.heldout_max_rel_error, m == r.method ? "  (chosen)" : "");
  }
  std::printf("written      %s%s%s\n", o.output.c_str(), o.samples.empty() ? "" : (" " + o.samples).c_str(),
              o.plot.empty() ? "" : (" " + o.plot + "_scatter.png " + o.plot + "_trajectory.png").c_str());
  return 0;
}

}  // namespace pliant::tools
