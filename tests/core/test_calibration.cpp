// test_calibration.cpp — calibration fits on synthetic pairs with known scales (exact and noisy),
// NNLS against brute force, R² analytic cases, the held-out split, samples from validation JSON,
// calibration.yaml round trip and strict errors, the calibration hash and the per-material cost
// against the CostField on the bundled scenes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "pliant/core/calibration.h"
#include "pliant/core/error.h"
#include "pliant/core/text.h"
#include "pliant/core/trajectory.h"

using namespace pliant::core;

namespace {

std::string config(const std::string& name) { return std::string(PLIANT_SOURCE_ROOT) + "/configs/" + name; }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// A usable sample whose waypoints have the given planned costs and measured = scale · planned (+ noise).
CalibrationSample synthetic(const std::string& id, const std::vector<double>& planned, double scale,
                            std::mt19937* rng = nullptr, double noise = 0.0) {
  CalibrationSample s;
  s.id = id;
  s.planner = "test";
  std::normal_distribution<double> n(0.0, 1.0);
  for (std::size_t i = 0; i < planned.size(); ++i) {
    double m = scale * planned[i];
    if (rng) m *= 1.0 + noise * n(*rng);
    s.waypoint_index.push_back(i);
    s.planned.push_back(planned[i]);
    s.measured_m3.push_back(std::max(0.0, m));
    s.planned_total += planned[i];
    s.measured_total_m3 += s.measured_m3.back();
  }
  s.planned_by_material["foam"] = s.planned_total;
  return s;
}

}  // namespace

TEST(CalibrationFit, ThroughOriginRecoversAnExactScale) {
  const std::vector<double> p = {1, 2, 3, 5, 8}, m = {2.5e-6, 5e-6, 7.5e-6, 12.5e-6, 20e-6};
  EXPECT_DOUBLE_EQ(fit_through_origin(p, m), 2.5e-6);
  std::size_t used = 0;
  EXPECT_DOUBLE_EQ(fit_ratio_mean({0, 2, 4}, {7, 1, 4}, &used), 0.75);  // (1/2 + 4/4) / 2; planned 0 skipped
  EXPECT_EQ(used, 2u);
}

TEST(CalibrationFit, ThroughOriginWithNoiseIsWithinTolerance) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(1.0, 100.0);
  std::normal_distribution<double> n(0.0, 0.02);
  std::vector<double> p, m;
  double pm = 0, pp = 0;
  for (int i = 0; i < 200; ++i) {
    p.push_back(u(rng));
    m.push_back(3e-7 * p.back() * (1.0 + n(rng)));
    pm += p.back() * m.back();
    pp += p.back() * p.back();
  }
  const double k = fit_through_origin(p, m);
  EXPECT_DOUBLE_EQ(k, pm / pp);
  EXPECT_NEAR(k, 3e-7, 3e-7 * 0.01);  // 2 % noise on 200 pairs: the scale is within 1 %
}

TEST(CalibrationFit, DegenerateInputIsAnError) {
  EXPECT_NE(error_of([] { fit_through_origin({0, 0}, {1, 2}); }).find("every planned total is 0"), std::string::npos);
  EXPECT_NE(error_of([] {
              fit_ratio_mean({0, 0}, {1, 2});
            }).find("no waypoint has a planned cost > 0"),
            std::string::npos);
  EXPECT_NE(error_of([] { fit_through_origin({1, std::nan("")}, {1, 2}); }).find("not finite"), std::string::npos);
  EXPECT_NE(error_of([] { nnls(Eigen::MatrixXd(2, 0), Eigen::VectorXd(2)); }).find("no columns"), std::string::npos);
  EXPECT_NE(error_of([] { run_calibration({}); }).find("no usable sample"), std::string::npos);
  CalibrationRequest zero;
  zero.samples = {synthetic("a", {0, 0}, 1.0), synthetic("b", {0}, 1.0)};
  zero.holdout_fraction = 0.0;
  EXPECT_NE(error_of([&] { run_calibration(zero); }).find("every planned total is 0"), std::string::npos);
  CalibrationRequest nan;
  nan.samples = {synthetic("a", {1, 2}, 1.0)};
  nan.samples[0].measured_total_m3 = std::nan("");
  nan.holdout_fraction = 0.0;
  EXPECT_NE(error_of([&] { run_calibration(nan); }).find("samples: a: planned or measured value is not finite"),
            std::string::npos);
}

TEST(CalibrationFit, RSquaredAnalyticCases) {
  EXPECT_DOUBLE_EQ(r_squared({1, 2, 3}, {1, 2, 3}), 1.0);
  EXPECT_DOUBLE_EQ(r_squared({2, 2, 2}, {1, 2, 3}), 0.0);   // predicting the mean
  EXPECT_DOUBLE_EQ(r_squared({1, 2, 4}, {1, 2, 3}), 0.5);   // SS_res 1, SS_tot 2
  EXPECT_DOUBLE_EQ(r_squared({3, 2, 1}, {1, 2, 3}), -3.0);  // worse than the mean: 1 − 8/2
  EXPECT_TRUE(std::isnan(r_squared({1}, {1})));
  EXPECT_TRUE(std::isnan(r_squared({1, 1}, {2, 2})));  // SS_tot = 0
}

TEST(CalibrationFit, NnlsRecoversTwoMaterialScalesAndMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 50.0);
  Eigen::MatrixXd a(12, 2);
  Eigen::VectorXd b(12);
  for (int i = 0; i < 12; ++i) {
    a(i, 0) = u(rng);
    a(i, 1) = u(rng);
    b[i] = 2e-6 * a(i, 0) + 5e-7 * a(i, 1);
  }
  const Eigen::VectorXd x = nnls(a, b);
  EXPECT_NEAR(x[0], 2e-6, 1e-15);
  EXPECT_NEAR(x[1], 5e-7, 1e-15);
  // a right-hand side whose unconstrained solution has a negative entry: compare with every active set
  Eigen::VectorXd c = a.col(0) * 1.0 - a.col(1) * 0.3;
  const Eigen::VectorXd y = nnls(a, c);
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;
  for (int mask = 0; mask < 4; ++mask) {
    Eigen::VectorXd cand = Eigen::VectorXd::Zero(2);
    if (mask == 3) cand = a.colPivHouseholderQr().solve(c);
    if (mask == 1) cand[0] = a.col(0).dot(c) / a.col(0).squaredNorm();
    if (mask == 2) cand[1] = a.col(1).dot(c) / a.col(1).squaredNorm();
    if ((cand.array() < 0).any()) continue;
    const double r = (a * cand - c).squaredNorm();
    if (r < best) best = r, best_x = cand;
  }
  EXPECT_GE(y.minCoeff(), 0.0);
  EXPECT_NEAR(y[0], best_x[0], 1e-12);
  EXPECT_NEAR(y[1], best_x[1], 1e-12);
  EXPECT_DOUBLE_EQ(y[1], 0.0);
}

TEST(CalibrationSplit, DeterministicIndependentOfOrderAndOfTheRightSize) {
  std::vector<std::string> ids;
  for (int i = 0; i < 13; ++i) ids.push_back("s" + std::to_string(100 + i));
  for (double f : {0.0, 0.2, 0.5, 0.7}) {
    const std::vector<bool> h = holdout_split(ids, f);
    EXPECT_EQ(std::size_t(std::count(h.begin(), h.end(), true)), std::size_t(std::llround(f * 13))) << f;
    std::vector<std::string> rev(ids.rbegin(), ids.rend());
    const std::vector<bool> hr = holdout_split(rev, f);
    for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(h[i], hr[ids.size() - 1 - i]) << f << " " << ids[i];
  }
  const std::vector<bool> half = holdout_split(ids, 0.5);  // 7 of 13 held out, evenly spaced in sorted order
  std::vector<bool> expected(13, false);
  for (int j = 0; j < 7; ++j) expected[std::size_t((j + 0.5) * 13 / 7)] = true;
  EXPECT_EQ(half, expected);
  EXPECT_NE(error_of([&] { holdout_split(ids, 1.0); }).find("must be in [0, 1)"), std::string::npos);
  EXPECT_NE(error_of([&] { holdout_split({"a", "b"}, 0.8); }).find("leaves none to fit on"), std::string::npos);
  EXPECT_NE(error_of([&] { holdout_split({"a", "a"}, 0.0); }).find("a: duplicate sample id"), std::string::npos);
}

TEST(Calibration, KnownScaleIsRecoveredByEveryFitAndHeldOutErrorIsZero) {
  CalibrationRequest req;
  for (int i = 0; i < 10; ++i)
    req.samples.push_back(synthetic("t" + std::to_string(i), {0, double(i + 1), 2.0 * (i + 1), 3}, 4e-7));
  CalibrationSample bad = synthetic("t_diverged", {100, 100}, 1.0);  // absurd values: must not be averaged in
  bad.status = "diverged";
  bad.reason = "node at 21 m/s";
  req.samples.push_back(bad);
  const CalibrationResult r = run_calibration(req);
  EXPECT_EQ(r.samples, 11u);
  ASSERT_EQ(r.excluded.size(), 1u);
  EXPECT_EQ(r.excluded[0].id, "t_diverged");
  EXPECT_EQ(r.excluded[0].status, "diverged");
  EXPECT_EQ(r.excluded[0].reason, "node at 21 m/s");
  EXPECT_EQ(r.train_ids.size() + r.heldout_ids.size(), 10u);
  EXPECT_EQ(r.heldout_ids.size(), 5u);
  for (const FitStats* f : {&r.ratio_mean, &r.totals_least_squares}) {
    ASSERT_TRUE(f->available) << f->note;
    EXPECT_NEAR(f->scale, 4e-7, 1e-20);
    EXPECT_NEAR(f->r2, 1.0, 1e-12);
    EXPECT_NEAR(f->heldout_max_rel_error, 0.0, 1e-12);
    EXPECT_EQ(f->train, 5u);
    EXPECT_EQ(f->heldout, 5u);
  }
  EXPECT_EQ(r.ratio_mean.pairs, 5u * 3u);
  ASSERT_TRUE(r.per_material.available);
  EXPECT_NEAR(r.per_material.material_scales.at("foam"), 4e-7, 1e-20);
  EXPECT_EQ(r.method, CalibrationMethod::TotalsLeastSquares);
  EXPECT_DOUBLE_EQ(r.scale, r.totals_least_squares.scale);
}

TEST(Calibration, NoisyTotalsGiveAScaleWithinToleranceAndHonestStatistics) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(1.0, 60.0);
  CalibrationRequest req;
  req.holdout_fraction = 0.3;
  for (int i = 0; i < 40; ++i) {
    std::vector<double> p;
    for (int k = 0; k < 20; ++k) p.push_back(k % 3 ? u(rng) : 0.0);
    req.samples.push_back(synthetic("n" + std::to_string(i), p, 1e-6, &rng, 0.05));
  }
  const CalibrationResult r = run_calibration(req);
  EXPECT_EQ(r.heldout_ids.size(), 12u);
  EXPECT_NEAR(r.totals_least_squares.scale, 1e-6, 2e-8);
  EXPECT_NEAR(r.ratio_mean.scale, 1e-6, 3e-8);
  EXPECT_GT(r.totals_least_squares.r2, 0.9);
  EXPECT_LT(r.totals_least_squares.heldout_mean_rel_error, 0.05);
  // the reported statistics are what the written scale gives
  std::vector<double> pred, meas;
  for (const auto& s : req.samples)
    if (std::find(r.train_ids.begin(), r.train_ids.end(), s.id) != r.train_ids.end()) {
      pred.push_back(r.scale * s.planned_total);
      meas.push_back(s.measured_total_m3);
    }
  EXPECT_DOUBLE_EQ(r_squared(pred, meas), r.totals_least_squares.r2);
}

TEST(Calibration, PerMaterialRecoversTwoKnownScales) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 30.0);
  CalibrationRequest req;
  req.method = CalibrationMethod::PerMaterial;
  for (int i = 0; i < 16; ++i) {
    CalibrationSample s;
    s.id = "m" + std::to_string(i);
    const double grey = u(rng), blue = u(rng);
    s.planned = {grey, blue};
    s.measured_m3 = {3e-6 * grey, 1e-6 * blue};
    s.waypoint_index = {0, 1};
    s.planned_total = grey + blue;
    s.measured_total_m3 = 3e-6 * grey + 1e-6 * blue;
    s.planned_by_material = {{"grey", grey}, {"blue", blue}};
    req.samples.push_back(s);
  }
  const CalibrationResult r = run_calibration(req);
  ASSERT_TRUE(r.per_material.available);
  EXPECT_NEAR(r.material_scales.at("grey"), 3e-6, 1e-18);
  EXPECT_NEAR(r.material_scales.at("blue"), 1e-6, 1e-18);
  EXPECT_NEAR(r.per_material.r2, 1.0, 1e-12);
  EXPECT_LT(r.per_material.heldout_max_rel_error, 1e-10);
  EXPECT_LT(r.totals_least_squares.r2, r.per_material.r2);  // one scale cannot explain two materials
  EXPECT_NEAR(r.predict_total(30, {{"grey", 10}, {"blue", 20}}), 3e-6 * 10 + 1e-6 * 20, 1e-18);
}

namespace {

CalibrationFile sample_file() {
  CalibrationRequest req;
  for (int i = 0; i < 6; ++i) req.samples.push_back(synthetic("t" + std::to_string(i), {1.0 + i, 2.0}, 2e-7));
  req.samples.push_back(synthetic("x", {1}, 1));
  req.samples.back().status = "failed";
  req.samples.back().reason = "server 127.0.0.1:1: UNAVAILABLE: \"connection refused\"";
  CalibrationFile f;
  f.scenario_name = "foam_press";
  f.scenario_sha256 = std::string(64, 'a');
  f.validator_settings = {{"world", "fem"}, {"time_step", "0.004166666666666667"}, {"implicit", "false"}};
  f.result = run_calibration(req);
  return f;
}

std::string parse_error(const std::string& text) {
  return error_of([&] { calibration_from_yaml(text, "/tmp/c.yaml"); });
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return pos == std::string::npos ? s : s.replace(pos, from.size(), to);
}

}  // namespace

TEST(CalibrationFile, RoundTripIsExact) {
  const CalibrationFile f = sample_file();
  const std::string text = calibration_to_yaml(f);
  const CalibrationFile g = calibration_from_yaml(text, "/tmp/c.yaml");
  EXPECT_EQ(calibration_to_yaml(g), text);
  EXPECT_EQ(g.result.scale, f.result.scale);
  EXPECT_EQ(g.result.totals_least_squares.r2, f.result.totals_least_squares.r2);
  EXPECT_EQ(g.result.ratio_mean.scale, f.result.ratio_mean.scale);
  EXPECT_EQ(g.result.per_material.material_scales, f.result.per_material.material_scales);
  EXPECT_EQ(g.result.train_ids, f.result.train_ids);
  EXPECT_EQ(g.result.heldout_ids, f.result.heldout_ids);
  EXPECT_EQ(g.validator_settings, f.validator_settings);
  ASSERT_EQ(g.result.excluded.size(), 1u);
  EXPECT_EQ(g.result.excluded[0].reason, f.result.excluded[0].reason);
  EXPECT_EQ(g.scenario_variant, "");
  EXPECT_GT(g.lines.at("scenario.sha256"), 0);
}

TEST(CalibrationFile, StrictParseErrorsNameLineAndKeyPath) {
  const std::string text = calibration_to_yaml(sample_file());
  EXPECT_NE(parse_error(text + "colour: red\n").find("/tmp/c.yaml:"), std::string::npos);
  EXPECT_NE(parse_error(text + "colour: red\n").find(": colour: unknown key"), std::string::npos);
  EXPECT_NE(parse_error(replace(text, "  ratio_mean: {", "  ratio_mean: {bogus: 1, "))
                .find("fits.ratio_mean.bogus: unknown key"),
            std::string::npos);
  EXPECT_NE(parse_error(replace(text, "format: pliant.calibration", "format: pliant.trajectory"))
                .find("format: not a pliant calibration file"),
            std::string::npos);
  const std::string scale_line =
      text.substr(text.find("\nscale: ") + 1, text.find('\n', text.find("\nscale: ") + 1) - text.find("\nscale: ") - 1);
  EXPECT_NE(parse_error(replace(text, scale_line, "scale: .nan")).find("scale: NaN is not allowed"), std::string::npos);
  EXPECT_NE(parse_error(replace(text, scale_line, "scale: -1")).find("scale: out of range"), std::string::npos);
  EXPECT_NE(parse_error(replace(text, "method: totals_least_squares", "method: median"))
                .find("method: unknown calibration method 'median'"),
            std::string::npos);
  EXPECT_NE(parse_error(replace(text, "unit: m^3", "unit: px")).find("unit: unknown unit 'px'"), std::string::npos);
  EXPECT_NE(parse_error("format: pliant.calibration\n").find("version: required key is missing"), std::string::npos);
  EXPECT_NE(parse_error("a: [1\n").find("malformed YAML"), std::string::npos);
  // the line number points at the offending key
  const std::string e = parse_error(text + "colour: red\n");
  const int lines = int(std::count(text.begin(), text.end(), '\n'));
  EXPECT_NE(e.find("/tmp/c.yaml:" + std::to_string(lines + 1) + ": colour"), std::string::npos) << e;
}

TEST(CalibrationFile, CheckNamesFileFieldAndBothValues) {
  const CalibrationFile f = calibration_from_yaml(calibration_to_yaml(sample_file()), "/tmp/c.yaml");
  CalibrationTarget t;
  t.scenario_path = "s.yaml";
  t.scenario_sha256 = f.scenario_sha256;
  t.validator_settings = f.validator_settings;
  EXPECT_NO_THROW(check_calibration(f, "/tmp/c.yaml", t));
  CalibrationTarget h = t;
  h.scenario_sha256 = std::string(64, 'b');
  const std::string eh = error_of([&] { check_calibration(f, "/tmp/c.yaml", h); });
  EXPECT_NE(eh.find("/tmp/c.yaml:" + std::to_string(f.lines.at("scenario.sha256")) + ": scenario.sha256:"),
            std::string::npos)
      << eh;
  EXPECT_NE(eh.find(std::string(64, 'a')), std::string::npos);
  EXPECT_NE(eh.find(std::string(64, 'b')), std::string::npos);
  CalibrationTarget s = t;
  s.validator_settings["time_step"] = "0.002";
  const std::string es = error_of([&] { check_calibration(f, "/tmp/c.yaml", s); });
  EXPECT_NE(es.find("validator_settings.time_step: calibrated with 0.004166666666666667, the scenario's validator "
                    "uses 0.002"),
            std::string::npos)
      << es;
  CalibrationTarget v = t;
  v.variant = "soft_robot_soft_env";
  EXPECT_NE(error_of([&] { check_calibration(f, "/tmp/c.yaml", v); }).find("scenario.variant"), std::string::npos);
  CalibrationTarget extra = t;
  extra.validator_settings["solver_iterations"] = "15";
  EXPECT_NE(error_of([&] {
              check_calibration(f, "/tmp/c.yaml", extra);
            }).find("validator_settings.solver_iterations: missing in the calibration"),
            std::string::npos);
}

TEST(CalibrationHash, IgnoresOnlyTheCalibrationSection) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pliant_calib_hash_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string base = read_file(config("foam_press.yaml"));
  const auto hash_of = [&](const std::string& text) {
    const std::string p = (dir / "s.yaml").string();
    std::ofstream(p) << text;
    return calibration_scenario_sha256(load_scenario(p));
  };
  const std::string h0 = hash_of(base);
  EXPECT_EQ(h0, hash_of(base + "calibration: {scale: 2e-7}\n"));
  const std::string mid =
      replace(base, "planner: {name: direct}\n", "planner: {name: direct}\ncalibration:\n  scale: 1\n  unit: m^3\n");
  EXPECT_EQ(h0, hash_of(mid));
  EXPECT_NE(h0, hash_of(replace(base, "presses 10 mm", "presses 11 mm")));
  EXPECT_NE(h0, hash_of(replace(base, "speed: 0.05", "speed: 0.04")));
  // without a calibration section it is the world's content hash
  EXPECT_EQ(h0, build_world(load_scenario(config("foam_press.yaml")))->scenario_sha256);
  fs::remove_all(dir);
}

TEST(CalibrationMaterials, PerMaterialSumEqualsCostFieldOnBundledScenes) {
  for (const char* name : {"triple_wall.yaml", "multi_cost.yaml", "pr2_foam.yaml", "wall_6dof.yaml",
                           "foam_blocks_mesh.yaml", "foam_press.yaml"}) {
    for (const std::string variant : {"", "soft_robot_soft_env"}) {
      ScenarioConfig cfg = load_scenario(config(name));
      if (!variant.empty() && std::find(cfg.variants.begin(), cfg.variants.end(), variant) == cfg.variants.end())
        continue;
      auto w = build_world(load_scenario(config(name), variant));
      const MaterialLabels labels = label_materials(*w);
      const GridSpec& spec = w->grid->spec();
      std::mt19937 rng(5);
      const Eigen::Vector3d lo = spec.origin, hi = spec.origin + spec.dims.cast<double>() * spec.resolution;
      std::uniform_real_distribution<double> u(0.0, 1.0);
      int feasible = 0, nonzero = 0, multi = 0;
      for (int trial = 0; trial < 400; ++trial) {
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        for (int a = 0; a < 3; ++a) pose.translation()[a] = lo[a] + (hi[a] - lo[a]) * u(rng);
        if (trial % 2) pose.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
        const double total = w->cost.evaluate(pose);
        const std::vector<double> c = material_costs(*w, labels, pose);
        double sum = 0;
        int labelled = 0;
        for (double v : c) {
          sum += v;
          labelled += v != 0.0;
        }
        if (std::isnan(total)) {
          EXPECT_TRUE(std::isnan(sum)) << name << " trial " << trial;
          continue;
        }
        ++feasible;
        nonzero += total > 0;
        multi += labelled > 1;
        EXPECT_NEAR(sum, total, 1e-5 * std::max(1.0, std::abs(total))) << name << " " << variant << " trial " << trial;
      }
      EXPECT_GT(feasible, 10) << name;
      EXPECT_GT(nonzero, 0) << name << " " << variant;
      if (std::string(name) == "multi_cost.yaml" && variant.empty()) {
        EXPECT_GT(multi, 0) << "grey and blue together";
      }
    }
  }
}

TEST(CalibrationMaterials, LabelsUseMaterialNamesPaddingAndInlineObjectNames) {
  auto w = build_world(load_scenario(config("foam_blocks_mesh.yaml")));
  const MaterialLabels labels = label_materials(*w);
  for (const char* expected : {"foam", "padding", "rigid"})
    EXPECT_NE(std::find(labels.names.begin(), labels.names.end(), expected), labels.names.end()) << expected;
  std::size_t padded = 0;
  for (auto l : labels.voxel) padded += l != MaterialLabels::kNone && labels.names[l] == "padding";
  std::size_t expected_padding = 0;
  for (const auto& o : w->objects) expected_padding += o.padding_voxels;
  EXPECT_GT(padded, 0u);
  EXPECT_LE(padded, expected_padding);
}

namespace {

/// A validation result JSON for `t` with the given per-waypoint losses.
std::string result_json(const TrajectoryFile& t, const std::string& status, const std::vector<double>& robot,
                        const std::vector<double>& env) {
  nlohmann::json j;
  j["format"] = "pliant.validation";
  j["version"] = 1;
  j["status"] = status;
  j["message"] = status == "ok" ? "" : "an environment node at 21 m/s";
  j["diverged_step"] = status == "ok" ? nlohmann::json(nullptr) : nlohmann::json(1234);
  j["scenario"] = {{"name", t.scenario_name}, {"sha256", t.scenario_sha256}, {"variant", ""}};
  j["settings"] = {{"world", "fem"}, {"time_step", 1.0 / 240.0}, {"implicit", false}};
  j["waypoints"] = nlohmann::json::array();
  for (std::size_t i = 0; i < robot.size(); ++i)
    j["waypoints"].push_back({{"index", i}, {"robot_volume_lost_m3", robot[i]}, {"env_volume_lost_m3", env[i]}});
  return j.dump();
}

}  // namespace

TEST(CalibrationSample, FromValidationResult) {
  auto w = build_world(load_scenario(config("foam_press.yaml")));
  TrajectoryFile t;
  t.planner = "direct";
  t.seed = 3;
  t.scenario_sha256 = w->scenario_sha256;
  for (double y : {0.04, 0.07, 0.09, 0.10}) {
    Waypoint wp;
    wp.pose.position = {0.06, y, 0.06};
    wp.cost = w->cost.evaluate(wp.pose.isometry());
    t.waypoints.push_back(wp);
  }
  const CalibrationSample s = make_sample(t, result_json(t, "ok", {0, 0, 1e-7, 2e-7}, {0, 1e-6, 2e-6, 4e-6}), *w, "a");
  ASSERT_TRUE(s.usable()) << s.reason;
  EXPECT_EQ(s.seed, 3u);
  EXPECT_DOUBLE_EQ(s.measured_total_m3, 1e-6 + 2e-6 + 4e-6 + 1e-7 + 2e-7);
  double planned = 0;
  for (const auto& wp : t.waypoints) planned += wp.cost;
  EXPECT_DOUBLE_EQ(s.planned_total, planned);
  EXPECT_GT(planned, 0.0);
  ASSERT_EQ(s.planned_by_material.count("foam"), 1u);
  EXPECT_NEAR(s.planned_by_material.at("foam"), planned, 1e-6 * planned);
  EXPECT_EQ(s.validator_settings.at("time_step"), "0.004166666666666667");

  const CalibrationSample d = make_sample(t, result_json(t, "diverged", {0}, {0}), *w, "b");
  EXPECT_FALSE(d.usable());
  EXPECT_EQ(d.status, "diverged");
  EXPECT_NE(d.reason.find("21 m/s (Bullet step 1234)"), std::string::npos) << d.reason;
  const CalibrationSample short_result = make_sample(t, result_json(t, "ok", {0, 0}, {0, 0}), *w, "c");
  EXPECT_EQ(short_result.status, "invalid");
  EXPECT_NE(error_of([&] { make_sample(t, "{", *w, "e"); }).find("validation of e: malformed JSON"), std::string::npos);
  TrajectoryFile other = t;
  other.scenario_sha256 = std::string(64, '0');
  EXPECT_NE(error_of([&] {
              make_sample(other, result_json(t, "ok", {0}, {0}), *w, "f");
            }).find("planned for another scenario"),
            std::string::npos);
  EXPECT_EQ(failed_sample(t, "g", "UNAVAILABLE").status, "failed");
}
