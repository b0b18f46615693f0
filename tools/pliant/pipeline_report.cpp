// pipeline_report.cpp — calibration and report files of `pliant pipeline` (docs/formats.md,
// "Pipeline outputs"). Every number of summary.md is a mean (sample std) over the results.csv rows
// of its group whose status is ok; calibrated = the variant's calibration applied to planned.
#include "pipeline_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "calibration_plots.h"
#include "pliant/core/calibration.h"
#include "pliant/core/error.h"
#include "pliant/core/text.h"
#include "plot.h"

namespace pliant::tools {

using namespace pliant::core;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string num(double v, const char* fmt = "%.9g") {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

/// "mean (std)" of the values, sample standard deviation (0 for one value); "–" when empty.
std::string mean_std(const std::vector<double>& v) {
  std::vector<double> x;
  for (double d : v)
    if (std::isfinite(d)) x.push_back(d);
  if (x.empty() || x.size() != v.size()) return "–";
  double m = 0;
  for (double d : x) m += d;
  m /= double(x.size());
  double ss = 0;
  for (double d : x) ss += (d - m) * (d - m);
  const double sd = x.size() > 1 ? std::sqrt(ss / double(x.size() - 1)) : 0.0;
  return num(m, "%.4g") + " (" + num(sd, "%.3g") + ")";
}

/// The calibration of one variant.
struct VariantCalibration {
  std::string variant;
  bool ok = false;
  std::string error;  ///< why there is none
  CalibrationResult result;
  std::string file;  ///< calibration YAML written (relative to DIR)
  std::vector<std::string> plots;
};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

VariantCalibration calibrate_variant(const std::string& dir, const std::string& variant, bool only_variant,
                                     std::vector<PipelineEntry*>& rows, const PipelineReport& report) {
  VariantCalibration vc;
  vc.variant = variant;
  const World& world = *report.worlds.at(variant);
  const MaterialLabels labels = label_materials(world);
  std::vector<CalibrationSample> samples;
  std::vector<PipelineEntry*> sampled;
  std::map<std::string, std::string> settings;
  for (PipelineEntry* e : rows) {
    if (e->status == "failed") {
      samples.push_back(failed_sample(e->trajectory, e->id, e->reason));
    } else if (!e->validation_json.empty()) {
      samples.push_back(make_sample(e->trajectory, e->validation_json, world, labels, e->id));
      const CalibrationSample& s = samples.back();
      e->planned = e->trajectory.totals.deformation;  // also for results that are not usable
      if (s.usable()) e->simulated = s.measured_total_m3;
      if (!s.usable() && e->status == "ok") {
        e->status = s.status;
        e->reason = s.reason;
      }
      if (settings.empty() && s.usable()) settings = s.validator_settings;
    } else {
      continue;  // planning found no path: not a sample
    }
    sampled.push_back(e);
  }
  CalibrationRequest req;
  req.samples = samples;
  req.holdout_fraction = report.holdout;
  try {
    vc.result = run_calibration(req);
    vc.ok = true;
  } catch (const Error& err) {
    vc.error = one_line(err.what());
    return vc;
  }
  const std::set<std::string> held(vc.result.heldout_ids.begin(), vc.result.heldout_ids.end());
  for (std::size_t i = 0; i < sampled.size(); ++i) {
    if (!samples[i].usable()) continue;
    sampled[i]->calibrated = vc.result.predict_total(samples[i].planned_total, samples[i].planned_by_material);
    sampled[i]->heldout = held.count(sampled[i]->id) > 0;
  }
  CalibrationFile file;
  file.scenario_name = world.config.name;
  file.scenario_variant = variant;
  file.scenario_sha256 = calibration_scenario_sha256(world.config);
  file.validator_settings = settings;
  file.result = vc.result;
  const std::string stem = only_variant ? "calibration" : "calibration_" + variant;
  vc.file = stem + ".yaml";
  write_text_file_atomic((fs::path(dir) / vc.file).string(), calibration_to_yaml(file));
  std::vector<TrajectoryFile> trajectories;
  for (const PipelineEntry* e : sampled) trajectories.push_back(e->trajectory);
  write_plots((fs::path(dir) / stem).string(), file, samples, trajectories, world);
  vc.plots = {stem + "_scatter.png", stem + "_trajectory.png"};
  return vc;
}

}  // namespace

void write_pipeline_report(const std::string& dir, std::vector<PipelineEntry>& entries, const PipelineReport& report,
                           bool quiet) {
  // calibrate per variant, in the order the variants were planned
  std::vector<std::string> variants;
  for (const auto& e : entries)
    if (std::find(variants.begin(), variants.end(), e.variant) == variants.end()) variants.push_back(e.variant);
  std::vector<VariantCalibration> calibrations;
  for (const auto& v : variants) {
    std::vector<PipelineEntry*> rows;
    for (auto& e : entries)
      if (e.variant == v) rows.push_back(&e);
    calibrations.push_back(calibrate_variant(dir, v, variants.size() == 1, rows, report));
  }

  // results.csv and results.json, one row per trajectory (or planning run without a path)
  std::ostringstream csv;
  csv << "id,variant,planner,class,seed,p,plan_time_s,planned_cost,calibrated_cost_m3,simulated_cost_m3,status,"
         "heldout,server,attempts\n";
  json rows = json::array(), excluded = json::array();
  for (const auto& e : entries) {
    const std::string cls = report.sweep ? e.group : "";
    csv << csv_field(e.id) << ',' << csv_field(e.variant) << ',' << e.planner << ',' << cls << ','
        << (e.has_seed ? std::to_string(e.seed) : "") << ',' << (e.p >= 0 ? num(e.p) : "") << ','
        << num(e.trajectory.plan_time) << ',' << num(e.planned) << ',' << num(e.calibrated) << ',' << num(e.simulated)
        << ',' << e.status << ',' << (e.heldout ? 1 : 0) << ',' << e.server << ',' << e.attempts << '\n';
    json r = {{"id", e.id},
              {"variant", e.variant},
              {"planner", e.planner},
              {"class", cls},
              {"seed", e.has_seed ? json(e.seed) : json(nullptr)},
              {"p", e.p >= 0 ? json(e.p) : json(nullptr)},
              {"plan_time_s", e.trajectory.plan_time},
              {"planned_cost", jnum(e.planned)},
              {"calibrated_cost_m3", jnum(e.calibrated)},
              {"simulated_cost_m3", jnum(e.simulated)},
              {"status", e.status},
              {"reason", e.reason},
              {"heldout", e.heldout},
              {"server", e.server},
              {"attempts", e.attempts},
              {"replay_wall_time_s", e.wall_time},
              {"trajectory", e.trajectory.waypoints.empty() ? json(nullptr) : json("trajectories/" + e.id + ".json")},
              {"validation", e.validation_json.empty() ? json(nullptr) : json("validations/" + e.id + ".json")}};
    rows.push_back(r);
    if (e.status != "ok") excluded.push_back({{"id", e.id}, {"status", e.status}, {"reason", e.reason}});
  }
  json cal = json::array();
  for (const auto& c : calibrations) {
    json j = {{"variant", c.variant}, {"available", c.ok}};
    if (!c.ok) {
      j["error"] = c.error;
    } else {
      const FitStats& f = c.result.fit(c.result.method);
      j["file"] = c.file;
      j["plots"] = c.plots;
      j["method"] = to_string(c.result.method);
      j["scale"] = jnum(c.result.scale);
      j["unit"] = c.result.unit;
      j["r2"] = jnum(f.r2);
      j["train"] = c.result.train_ids.size();
      j["heldout"] = c.result.heldout_ids.size();
      j["heldout_mean_rel_error"] = jnum(f.heldout_mean_rel_error);
      j["heldout_max_rel_error"] = jnum(f.heldout_max_rel_error);
    }
    cal.push_back(j);
  }
  json top = {{"format", "pliant.pipeline"},
              {"version", 1},
              {"scenario",
               {{"path", fs::absolute(report.scenario.path).lexically_normal().string()},
                {"name", report.scenario.name},
                {"sha256", report.worlds.begin()->second->scenario_sha256}}},
              {"mode", report.sweep ? "astar_path_classes" : "sampling_runs"},
              {"servers", report.servers},
              {"holdout", report.holdout},
              {"timing", {{"plan_s", report.plan_s}, {"validate_s", report.validate_s}}},
              {"calibration", cal},
              {"rows", rows},
              {"excluded", excluded}};
  write_text_file_atomic((fs::path(dir) / "results.json").string(), top.dump(2) + "\n");
  write_text_file_atomic((fs::path(dir) / "results.csv").string(), csv.str());

  // summary.md: Table I — one row per (variant, planner or path class), over its ok rows
  std::ostringstream md;
  md << "# " << report.scenario.name << ": plan → validate → calibrate\n\n";
  md << "Rows: " << (report.sweep ? "A* path classes of the p sweep" : "seeded runs of each planner")
     << ". Each cell is mean (sample std) over the trajectories of the row whose validation is ok "
        "(results.csv); planned cost is Σ Eq. 1 cost over the waypoints, calibrated cost = scale × planned (m³), "
        "simulated cost = Σ volume lost over the waypoints in Bullet (m³).\n\n";
  md << "| variant | " << (report.sweep ? "path class" : "planner")
     << " | n | planning time s | planned cost | calibrated cost m³ | simulated cost m³ |\n";
  md << "|---|---|---|---|---|---|---|\n";
  std::vector<std::pair<std::string, std::string>> groups;
  for (const auto& e : entries)
    if (e.status == "ok" && std::find(groups.begin(), groups.end(), std::make_pair(e.variant, e.group)) == groups.end())
      groups.push_back({e.variant, e.group});
  for (const auto& [variant, group] : groups) {
    std::vector<double> t, p, c, s;
    for (const auto& e : entries)
      if (e.status == "ok" && e.variant == variant && e.group == group) {
        t.push_back(e.trajectory.plan_time);
        p.push_back(e.planned);
        c.push_back(e.calibrated);
        s.push_back(e.simulated);
      }
    md << "| " << (variant.empty() ? "–" : variant) << " | " << group << " | " << t.size() << " | " << mean_std(t)
       << " | " << mean_std(p) << " | " << mean_std(c) << " | " << mean_std(s) << " |\n";
  }
  md << "\n## Calibration\n\n";
  for (const auto& c : calibrations) {
    const std::string name = c.variant.empty() ? report.scenario.name : c.variant;
    if (!c.ok) {
      md << "* " << name << ": no calibration — " << c.error << "\n";
      continue;
    }
    const FitStats& f = c.result.fit(c.result.method);
    md << "* " << name << ": `" << c.file << "`, " << to_string(c.result.method) << " scale "
       << num(c.result.scale, "%.6g") << " " << c.result.unit << " per cost unit, R² " << num(f.r2, "%.4f") << " ("
       << c.result.train_ids.size() << " trained, " << c.result.heldout_ids.size() << " held out: mean relative error "
       << (std::isfinite(f.heldout_mean_rel_error) ? num(100 * f.heldout_mean_rel_error, "%.1f") + " %" : "–")
       << ", max " << (std::isfinite(f.heldout_max_rel_error) ? num(100 * f.heldout_max_rel_error, "%.1f") + " %" : "–")
       << ")";
    for (const auto& pl : c.plots) md << ", ![](" << pl << ")";
    md << "\n";
  }
  md << "\n## Excluded runs\n\n";
  if (excluded.empty()) md << "None.\n";
  for (const auto& e : entries)
    if (e.status != "ok")
      md << "* `" << e.id << "` — " << e.status << (e.reason.empty() ? "" : ": " + e.reason) << "\n";
  write_text_file_atomic((fs::path(dir) / "summary.md").string(), md.str());

  if (!quiet) {
    std::size_t ok = 0;
    for (const auto& e : entries) ok += e.status == "ok";
    std::printf("results      %zu ok, %zu excluded; %s/summary.md results.csv results.json\n", ok, excluded.size(),
                dir.c_str());
    for (const auto& c : calibrations)
      if (c.ok)
        std::printf("calibration  %s%s scale %.6g %s, held-out mean error %.1f %%\n", c.file.c_str(),
                    c.variant.empty() ? "" : (" (" + c.variant + ")").c_str(), c.result.scale, c.result.unit.c_str(),
                    100 * c.result.fit(c.result.method).heldout_mean_rel_error);
      else
        std::printf("calibration  %s: none (%s)\n", c.variant.empty() ? "-" : c.variant.c_str(), c.error.c_str());
  }
}

}  // namespace pliant::tools
