// calibration.cpp — material labels and per-material planned cost, calibration samples from
// validation results, the three fits (ratio mean, totals least squares, per-material NNLS), R² and
// the held-out split. The file format lives in calibration_io.cpp.
#include "pliant/core/calibration.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>

#include "pliant/core/error.h"
#include "pliant/core/voxelize.h"

namespace pliant::core {

using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Material labels

MaterialLabels label_materials(const World& world) {
  const GridSpec& spec = world.grid->spec();
  const std::size_t n = spec.size();
  const auto& env = world.config.environment;
  // label names: one per distinct material name (or object name for inline materials)
  std::vector<std::string> object_label(env.size());
  std::set<std::string> names;
  for (std::size_t i = 0; i < env.size(); ++i) {
    object_label[i] = env[i].material_name.empty() ? env[i].name : env[i].material_name;
    names.insert(object_label[i]);
  }
  const bool rigid_outside = world.cost.outside_policy() == OutsidePolicy::Rigid;
  names.insert("padding");
  if (rigid_outside) names.insert("outside");
  MaterialLabels labels;
  labels.names.assign(names.begin(), names.end());
  if (labels.names.size() >= MaterialLabels::kNone) throw Error("too many material labels");
  const auto index_of = [&](const std::string& name) {
    return std::uint16_t(std::lower_bound(labels.names.begin(), labels.names.end(), name) - labels.names.begin());
  };
  labels.voxel.assign(n, MaterialLabels::kNone);
  std::vector<float> best_d(n, 2.0f);  // deformability of the object the voxel is charged to so far
  for (std::size_t i = 0; i < env.size() && i < world.shapes.size(); ++i) {
    const std::vector<std::uint8_t> mask = voxelize_solid(world.shapes[i], spec);
    const float d = float(env[i].material.deformability);
    const std::uint16_t label = index_of(object_label[i]);
    for (std::size_t v = 0; v < n; ++v)
      if (mask[v] && d < best_d[v]) {  // most rigid wins, the first on a tie (as in build_world)
        best_d[v] = d;
        labels.voxel[v] = label;
      }
  }
  const std::uint16_t padding = index_of("padding");
  for (std::size_t v = 0; v < n; ++v)
    if (labels.voxel[v] == MaterialLabels::kNone &&
        (world.grid->deformability(v) != 1.0f || world.grid->sensitivity(v) != 0.0f))
      labels.voxel[v] = padding;
  if (rigid_outside) labels.outside = index_of("outside");
  return labels;
}

std::vector<double> material_costs(const World& world, const MaterialLabels& labels, const Eigen::Isometry3d& pose) {
  std::vector<double> out(labels.names.size(), 0.0);
  const GridSpec& spec = world.grid->spec();
  const RobotModel& robot = world.robot;
  const OutsidePolicy outside = world.cost.outside_policy();
  for (const auto& g : robot.groups()) {
    const Material& a = g.material;
    for (std::size_t i = g.begin; i < g.end; ++i) {
      const Eigen::Vector3i ijk = spec.world_to_index(pose * robot.point(i));
      if (!spec.contains_index(ijk)) {
        if (outside == OutsidePolicy::Free) continue;
        if (outside == OutsidePolicy::Infeasible || labels.outside == MaterialLabels::kNone) {
          for (double& c : out) c = kNaN;
          return out;
        }
        out[labels.outside] += eq1_cost(a.deformability, a.sensitivity, 0.0, 0.0);  // outside is rigid
        continue;
      }
      const std::size_t v = spec.linear(ijk);
      const double db = world.grid->deformability(v), sb = world.grid->sensitivity(v);
      if (db == 1.0 && sb == 0.0) continue;  // free space contributes nothing (docs/cost.md)
      const std::uint16_t label = labels.voxel[v];
      if (label == MaterialLabels::kNone) throw Error("material labels do not match the world grid");
      out[label] += eq1_cost(a.deformability, a.sensitivity, db, sb);
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Samples

namespace {

CalibrationSample sample_header(const TrajectoryFile& t, const std::string& id) {
  CalibrationSample s;
  s.id = id;
  s.planner = t.planner;
  s.seed = t.seed;
  return s;
}

[[noreturn]] void bad_result(const std::string& id, const std::string& field, const std::string& msg) {
  throw Error(format_error("validation of " + id, field, msg));
}

/// One text form for settings: strings as they are, other values as JSON writes them.
std::map<std::string, std::string> settings_text(const json& settings) {
  std::map<std::string, std::string> out;
  for (auto it = settings.begin(); it != settings.end(); ++it)
    out[it.key()] = it.value().is_string() ? it.value().get<std::string>() : it.value().dump();
  return out;
}

double result_number(const json& j, const char* key, const std::string& id, const std::string& field) {
  if (!j.is_object() || !j.contains(key)) bad_result(id, field + key, "required field is missing");
  if (!j.at(key).is_number()) bad_result(id, field + key, "expected a number, got " + j.at(key).dump());
  return j.at(key).get<double>();
}

}  // namespace

std::map<std::string, std::string> validator_settings_text(const std::string& validation_json) {
  json j;
  try {
    j = json::parse(validation_json);
  } catch (const json::parse_error& e) {
    throw Error(format_error("validation result", "", std::string("malformed JSON: ") + e.what()));
  }
  if (!j.is_object() || !j.contains("settings") || !j["settings"].is_object())
    throw Error(format_error("validation result", "settings", "required object is missing"));
  return settings_text(j["settings"]);
}

CalibrationSample failed_sample(const TrajectoryFile& trajectory, const std::string& id, const std::string& reason) {
  CalibrationSample s = sample_header(trajectory, id);
  s.status = "failed";
  s.reason = reason;
  return s;
}

CalibrationSample make_sample(const TrajectoryFile& trajectory, const std::string& validation_json, const World& world,
                              const std::string& id) {
  return make_sample(trajectory, validation_json, world, label_materials(world), id);
}

CalibrationSample make_sample(const TrajectoryFile& t, const std::string& validation_json, const World& world,
                              const MaterialLabels& labels, const std::string& id) {
  CalibrationSample s = sample_header(t, id);
  json j;
  try {
    j = json::parse(validation_json);
  } catch (const json::parse_error& e) {
    bad_result(id, "", std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("format", std::string()) != "pliant.validation")
    bad_result(id, "format", "not a pliant validation result");
  if (t.scenario_sha256 != world.scenario_sha256)
    throw Error(format_error(id, "scenario.sha256", "trajectory was planned for another scenario"));
  if (j.contains("scenario") && j["scenario"].is_object() &&
      j["scenario"].value("sha256", std::string()) != world.scenario_sha256)
    bad_result(id, "scenario.sha256", "result is for another scenario");
  if (j.contains("settings") && j["settings"].is_object()) s.validator_settings = settings_text(j["settings"]);
  const std::string status = j.value("status", std::string());
  if (status != "ok") {
    s.status = status.empty() ? "invalid" : status;
    s.reason = j.value("message", std::string(status.empty() ? "result has no status" : ""));
    if (j.contains("diverged_step") && j["diverged_step"].is_number())
      s.reason += " (Bullet step " + std::to_string(j["diverged_step"].get<long long>()) + ")";
    return s;
  }
  const auto invalid = [&](const std::string& why) {
    CalibrationSample bad = sample_header(t, id);
    bad.validator_settings = s.validator_settings;
    bad.status = "invalid";
    bad.reason = why;
    return bad;
  };
  if (!j.contains("waypoints") || !j["waypoints"].is_array()) bad_result(id, "waypoints", "expected an array");
  const json& wps = j["waypoints"];
  if (wps.size() != t.waypoints.size())
    return invalid("result has " + std::to_string(wps.size()) + " waypoints, the trajectory " +
                   std::to_string(t.waypoints.size()));
  std::vector<double> by_label(labels.names.size(), 0.0);
  for (std::size_t i = 0; i < wps.size(); ++i) {
    const std::string f = "waypoints[" + std::to_string(i) + "].";
    const double index = result_number(wps[i], "index", id, f);
    if (index < 0 || index >= double(t.waypoints.size()) || index != std::floor(index))
      bad_result(id, f + "index", "not a waypoint of the trajectory: " + fmt(index));
    const std::size_t k = std::size_t(index);
    const double m =
        result_number(wps[i], "robot_volume_lost_m3", id, f) + result_number(wps[i], "env_volume_lost_m3", id, f);
    const double p = t.waypoints[k].cost;
    if (!std::isfinite(p)) return invalid("planned cost of waypoint " + std::to_string(k) + " is not finite");
    if (!std::isfinite(m) || m < 0)
      return invalid("measured volume loss of waypoint " + std::to_string(k) + " is " + fmt(m));
    s.waypoint_index.push_back(k);
    s.planned.push_back(p);
    s.measured_m3.push_back(m);
    s.planned_total += p;
    s.measured_total_m3 += m;
    const std::vector<double> c = material_costs(world, labels, t.waypoints[k].pose.isometry());
    for (std::size_t l = 0; l < c.size(); ++l) by_label[l] += c[l];
  }
  for (std::size_t l = 0; l < by_label.size(); ++l) {
    if (!std::isfinite(by_label[l]))
      return invalid("per-material planned cost is not finite (" + labels.names[l] + ")");
    if (by_label[l] != 0.0) s.planned_by_material[labels.names[l]] = by_label[l];
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Fits

double r_squared(const std::vector<double>& predicted, const std::vector<double>& measured) {
  if (predicted.size() != measured.size() || measured.size() < 2) return kNaN;
  const double mean = std::accumulate(measured.begin(), measured.end(), 0.0) / double(measured.size());
  double ss_res = 0, ss_tot = 0;
  for (std::size_t i = 0; i < measured.size(); ++i) {
    ss_res += (measured[i] - predicted[i]) * (measured[i] - predicted[i]);
    ss_tot += (measured[i] - mean) * (measured[i] - mean);
  }
  if (!(ss_tot > 0)) return kNaN;
  return 1.0 - ss_res / ss_tot;
}

double fit_through_origin(const std::vector<double>& planned, const std::vector<double>& measured) {
  if (planned.size() != measured.size()) throw Error("least squares: sizes differ");
  if (!all_finite(planned) || !all_finite(measured))
    throw Error("least squares: a planned or measured value is not finite");
  double pm = 0, pp = 0;
  for (std::size_t i = 0; i < planned.size(); ++i) {
    pm += planned[i] * measured[i];
    pp += planned[i] * planned[i];
  }
  if (!(pp > 0)) throw Error("least squares: every planned total is 0 (nothing to scale)");
  return pm / pp;
}

double fit_ratio_mean(const std::vector<double>& planned, const std::vector<double>& measured,
                      std::size_t* pairs_used) {
  if (planned.size() != measured.size()) throw Error("ratio mean: sizes differ");
  if (!all_finite(planned) || !all_finite(measured))
    throw Error("ratio mean: a planned or measured value is not finite");
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < planned.size(); ++i)
    if (planned[i] > 0) {
      sum += measured[i] / planned[i];
      ++n;
    }
  if (pairs_used) *pairs_used = n;
  if (n == 0) throw Error("ratio mean: no waypoint has a planned cost > 0");
  return sum / double(n);
}

// Eigen 3.4 (Debian bookworm) has no NNLS (it arrived in Eigen's unsupported modules after 3.4), so
// this is Lawson & Hanson's active-set algorithm (Solving Least Squares Problems, 1974, ch. 23) on
// Eigen's column-pivoting QR. The problems here have one column per material: a handful.
Eigen::VectorXd nnls(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  const Eigen::Index n = a.cols();
  if (n == 0) throw Error("nnls: no columns");
  if (a.rows() != b.size()) throw Error("nnls: sizes differ");
  if (!a.allFinite() || !b.allFinite()) throw Error("nnls: a value is not finite");
  const double tol = 1e-12 * std::max(1.0, a.cwiseAbs().maxCoeff()) * std::max(1.0, b.cwiseAbs().maxCoeff()) *
                     double(std::max<Eigen::Index>(a.rows(), n));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> passive(std::size_t(n), false);
  const auto solve_passive = [&](Eigen::VectorXd& z) {
    std::vector<Eigen::Index> cols;
    for (Eigen::Index j = 0; j < n; ++j)
      if (passive[std::size_t(j)]) cols.push_back(j);
    Eigen::MatrixXd ap(a.rows(), Eigen::Index(cols.size()));
    for (std::size_t c = 0; c < cols.size(); ++c) ap.col(Eigen::Index(c)) = a.col(cols[c]);
    const Eigen::VectorXd zp = ap.colPivHouseholderQr().solve(b);
    z = Eigen::VectorXd::Zero(n);
    for (std::size_t c = 0; c < cols.size(); ++c) z[cols[c]] = zp[Eigen::Index(c)];
  };
  for (int outer = 0; outer < 3 * int(n) + 10; ++outer) {
    const Eigen::VectorXd w = a.transpose() * (b - a * x);
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!passive[std::size_t(j)] && w[j] > tol && (best < 0 || w[j] > w[best])) best = j;
    if (best < 0) break;  // Karush–Kuhn–Tucker conditions hold
    passive[std::size_t(best)] = true;
    for (int inner = 0; inner < 3 * int(n) + 10; ++inner) {
      Eigen::VectorXd z;
      solve_passive(z);
      bool feasible = true;
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[std::size_t(j)] && z[j] <= 0) feasible = false;
      if (feasible) {
        x = z;
        break;
      }
      double alpha = 1.0;  // step from x towards z until the first passive variable reaches 0
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[std::size_t(j)] && z[j] <= 0) alpha = std::min(alpha, x[j] / (x[j] - z[j]));
      x += alpha * (z - x);
      for (Eigen::Index j = 0; j < n; ++j)
        if (passive[std::size_t(j)] && x[j] <= tol) {
          passive[std::size_t(j)] = false;
          x[j] = 0.0;
        }
    }
  }
  return x;
}

std::vector<bool> holdout_split(const std::vector<std::string>& ids, double fraction) {
  if (!(fraction >= 0.0 && fraction < 1.0))
    throw Error(format_error("holdout", fmt(fraction), "the held-out fraction must be in [0, 1)"));
  const std::size_t n = ids.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ids[a] < ids[b]; });
  for (std::size_t i = 1; i < n; ++i)
    if (ids[order[i]] == ids[order[i - 1]]) throw Error(format_error("samples", ids[order[i]], "duplicate sample id"));
  const std::size_t held = std::size_t(std::llround(fraction * double(n)));
  if (n > 0 && held >= n)
    throw Error(format_error(
        "holdout", fmt(fraction),
        "holding out " + std::to_string(held) + " of " + std::to_string(n) + " usable samples leaves none to fit on"));
  std::vector<bool> out(n, false);
  for (std::size_t j = 0; j < held; ++j) out[order[std::size_t((double(j) + 0.5) * double(n) / double(held))]] = true;
  return out;
}

const char* to_string(CalibrationMethod m) {
  switch (m) {
    case CalibrationMethod::RatioMean:
      return "ratio_mean";
    case CalibrationMethod::TotalsLeastSquares:
      return "totals_least_squares";
    case CalibrationMethod::PerMaterial:
      return "per_material";
  }
  return "?";
}

CalibrationMethod calibration_method_from_string(const std::string& s) {
  for (auto m : {CalibrationMethod::RatioMean, CalibrationMethod::TotalsLeastSquares, CalibrationMethod::PerMaterial})
    if (s == to_string(m)) return m;
  throw Error("unknown calibration method '" + s + "' (known: ratio_mean, totals_least_squares, per_material)");
}

const FitStats& CalibrationResult::fit(CalibrationMethod m) const {
  switch (m) {
    case CalibrationMethod::RatioMean:
      return ratio_mean;
    case CalibrationMethod::PerMaterial:
      return per_material;
    case CalibrationMethod::TotalsLeastSquares:
      break;
  }
  return totals_least_squares;
}

namespace {

/// Prediction of a fit for a sample's totals.
double predict_with(const FitStats& f, bool per_material, double fallback_scale, double planned_total,
                    const std::map<std::string, double>& by_material) {
  if (!per_material) return f.scale * planned_total;
  double sum = 0;
  for (const auto& [label, p] : by_material) {
    auto it = f.material_scales.find(label);
    sum += (it != f.material_scales.end() ? it->second : fallback_scale) * p;
  }
  return sum;
}

/// R² on training and relative errors on held-out samples.
void evaluate(FitStats& f, bool per_material, double fallback, const std::vector<const CalibrationSample*>& train,
              const std::vector<const CalibrationSample*>& held) {
  std::vector<double> pred, meas;
  for (const auto* s : train) {
    pred.push_back(predict_with(f, per_material, fallback, s->planned_total, s->planned_by_material));
    meas.push_back(s->measured_total_m3);
  }
  f.r2 = r_squared(pred, meas);
  f.train = train.size();
  f.heldout = held.size();
  double sum = 0, worst = 0;
  std::size_t counted = 0;
  for (const auto* s : held) {
    if (s->measured_total_m3 == 0.0) {
      ++f.heldout_zero_measured;
      continue;
    }
    const double p = predict_with(f, per_material, fallback, s->planned_total, s->planned_by_material);
    const double e = std::abs(p - s->measured_total_m3) / s->measured_total_m3;
    sum += e;
    worst = std::max(worst, e);
    ++counted;
  }
  if (counted) {
    f.heldout_mean_rel_error = sum / double(counted);
    f.heldout_max_rel_error = worst;
  }
}

}  // namespace

double CalibrationResult::predict_total(double planned_total,
                                        const std::map<std::string, double>& planned_by_material) const {
  FitStats f;
  f.scale = scale;
  f.material_scales = material_scales;
  return predict_with(f, method == CalibrationMethod::PerMaterial, scale, planned_total, planned_by_material);
}

CalibrationResult run_calibration(const CalibrationRequest& req) {
  CalibrationResult r;
  r.method = req.method;
  r.holdout_fraction = req.holdout_fraction;
  r.samples = req.samples.size();
  std::vector<const CalibrationSample*> usable;
  for (const auto& s : req.samples) {
    if (s.usable()) {
      if (!std::isfinite(s.planned_total) || !std::isfinite(s.measured_total_m3) || !all_finite(s.planned) ||
          !all_finite(s.measured_m3))
        throw Error(format_error("samples", s.id, "planned or measured value is not finite"));
      usable.push_back(&s);
    } else {
      r.excluded.push_back({s.id, s.status, s.reason});
    }
  }
  if (usable.empty()) {
    std::string why = "no usable sample (" + std::to_string(req.samples.size()) + " given, " +
                      std::to_string(r.excluded.size()) + " failed or diverged";
    if (!r.excluded.empty()) why += "; " + r.excluded[0].id + ": " + r.excluded[0].status + ": " + r.excluded[0].reason;
    throw Error(format_error("samples", "", why + ")"));
  }
  std::vector<std::string> ids;
  for (const auto* s : usable) ids.push_back(s->id);
  const std::vector<bool> held = holdout_split(ids, req.holdout_fraction);
  std::vector<const CalibrationSample*> train, test;
  for (std::size_t i = 0; i < usable.size(); ++i) (held[i] ? test : train).push_back(usable[i]);
  const auto by_id = [](const CalibrationSample* a, const CalibrationSample* b) { return a->id < b->id; };
  std::sort(train.begin(), train.end(), by_id);
  std::sort(test.begin(), test.end(), by_id);
  for (const auto* s : train) r.train_ids.push_back(s->id);
  for (const auto* s : test) r.heldout_ids.push_back(s->id);

  // (a) the paper's mean of per-waypoint ratios
  {
    std::vector<double> p, m;
    for (const auto* s : train) {
      p.insert(p.end(), s->planned.begin(), s->planned.end());
      m.insert(m.end(), s->measured_m3.begin(), s->measured_m3.end());
    }
    try {
      r.ratio_mean.scale = fit_ratio_mean(p, m, &r.ratio_mean.pairs);
      r.ratio_mean.available = true;
      evaluate(r.ratio_mean, false, 0.0, train, test);
    } catch (const Error& e) {
      r.ratio_mean.note = e.what();
    }
  }
  // (b) least squares through the origin on totals
  {
    std::vector<double> p, m;
    for (const auto* s : train) {
      p.push_back(s->planned_total);
      m.push_back(s->measured_total_m3);
    }
    try {
      r.totals_least_squares.scale = fit_through_origin(p, m);
      r.totals_least_squares.available = true;
      evaluate(r.totals_least_squares, false, 0.0, train, test);
    } catch (const Error& e) {
      r.totals_least_squares.note = e.what();
    }
  }
  // (c) one non-negative scale per material label with planned cost in training
  {
    std::set<std::string> labels;
    for (const auto* s : train)
      for (const auto& kv : s->planned_by_material)
        if (kv.second != 0.0) labels.insert(kv.first);
    if (labels.empty()) {
      r.per_material.note = "no training sample has per-material planned cost";
    } else if (!r.totals_least_squares.available) {
      r.per_material.note = r.totals_least_squares.note;
    } else {
      const std::vector<std::string> cols(labels.begin(), labels.end());
      Eigen::MatrixXd a(Eigen::Index(train.size()), Eigen::Index(cols.size()));
      Eigen::VectorXd b(Eigen::Index(train.size()));
      for (std::size_t i = 0; i < train.size(); ++i) {
        b[Eigen::Index(i)] = train[i]->measured_total_m3;
        for (std::size_t c = 0; c < cols.size(); ++c) {
          auto it = train[i]->planned_by_material.find(cols[c]);
          a(Eigen::Index(i), Eigen::Index(c)) = it == train[i]->planned_by_material.end() ? 0.0 : it->second;
        }
      }
      const Eigen::VectorXd x = nnls(a, b);
      for (std::size_t c = 0; c < cols.size(); ++c) r.per_material.material_scales[cols[c]] = x[Eigen::Index(c)];
      r.per_material.available = true;
      evaluate(r.per_material, true, r.totals_least_squares.scale, train, test);
    }
  }
  const FitStats& chosen = r.fit(r.method);
  if (!chosen.available) throw Error(format_error("method", to_string(r.method), "cannot be fitted: " + chosen.note));
  if (r.method == CalibrationMethod::PerMaterial) {
    r.scale = r.totals_least_squares.scale;
    r.material_scales = chosen.material_scales;
  } else {
    r.scale = chosen.scale;
  }
  return r;
}

std::vector<double> calibrated_waypoint_costs(const CalibrationResult& calibration, const World& world,
                                              const std::vector<Waypoint>& waypoints) {
  std::vector<double> out;
  out.reserve(waypoints.size());
  if (calibration.method != CalibrationMethod::PerMaterial) {
    for (const auto& w : waypoints) out.push_back(std::isfinite(w.cost) ? calibration.scale * w.cost : kNaN);
    return out;
  }
  const MaterialLabels labels = label_materials(world);
  for (const auto& w : waypoints) {
    const std::vector<double> c = material_costs(world, labels, w.pose.isometry());
    std::map<std::string, double> by;
    bool finite = std::isfinite(w.cost);
    for (std::size_t l = 0; l < c.size(); ++l) {
      finite &= std::isfinite(c[l]);
      if (c[l] != 0.0) by[labels.names[l]] = c[l];
    }
    out.push_back(finite ? calibration.predict_total(w.cost, by) : kNaN);
  }
  return out;
}

}  // namespace pliant::core
