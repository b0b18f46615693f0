// test_calibrate.cpp — calibration against real Bullet replays: a diverged replay is excluded and
// reported; `pliant calibrate` end to end on configs/foam_press.yaml, in-process (deterministic
// whatever --jobs) and through a real pliant-validator server (the same calibration), the written
// scale reproducing the fitted totals with the reported R², and `pliant plan --calibration`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pliant/core/calibration.h"
#include "pliant/core/error.h"
#include "pliant/core/text.h"
#include "pliant/sim_validator/pool.h"
#include "pliant/sim_validator/replay.h"

using namespace pliant;
namespace fs = std::filesystem;

namespace {

const std::string kPress = std::string(PLIANT_SOURCE_ROOT) + "/configs/foam_press.yaml";

/// Run the pliant CLI with arguments; returns the exit status (stdout/stderr to files in `dir`).
int run_cli(const fs::path& dir, const std::string& args) {
  const std::string cmd =
      std::string(PLIANT_CLI_EXE) + " " + args + " >" + (dir / "out.txt").string() + " 2>" + (dir / "err.txt").string();
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

core::TrajectoryFile press(const core::World& w, double depth_y) {
  core::TrajectoryFile t;
  t.planner = "test";
  t.scenario_name = w.config.name;
  t.scenario_sha256 = w.scenario_sha256;
  t.status = core::PlanStatus::Solved;
  for (double y = 0.04; y <= depth_y + 1e-9; y += 0.005) {
    core::Waypoint wp;
    wp.pose.position = {0.06, y, 0.06};
    wp.cost = w.cost.evaluate(wp.pose.isometry());
    t.waypoints.push_back(wp);
  }
  return t;
}

}  // namespace

TEST(CalibrationReplay, DivergedReplayIsExcludedAndReported) {
  auto w = core::build_world(core::load_scenario(kPress));
  const sim_validator::ReplayConfig normal = sim_validator::config_from_scenario(w->config);
  sim_validator::ReplayConfig touchy = normal;
  touchy.divergence_speed = 1e-3;  // far below the towing speed: the guard fires at the first contact
  std::vector<core::CalibrationSample> samples;
  const double depths[] = {0.09, 0.095, 0.10};
  for (int i = 0; i < 3; ++i) {
    const core::TrajectoryFile t = press(*w, depths[i]);
    const auto r = sim_validator::replay(*w, t, normal);
    ASSERT_EQ(r.status, sim_validator::ReplayStatus::Ok) << r.message;
    samples.push_back(core::make_sample(t, sim_validator::result_to_json(r), *w, "ok" + std::to_string(i)));
    EXPECT_NEAR(samples.back().measured_total_m3, r.totals.volume_lost_sum_m3, 1e-12);
  }
  const core::TrajectoryFile deep = press(*w, 0.10);
  const auto d = sim_validator::replay(*w, deep, touchy);
  ASSERT_EQ(d.status, sim_validator::ReplayStatus::Diverged);
  samples.push_back(core::make_sample(deep, sim_validator::result_to_json(d), *w, "diverged"));
  EXPECT_EQ(samples.back().status, "diverged");

  core::CalibrationRequest req;
  req.samples = samples;
  req.holdout_fraction = 0.0;
  const core::CalibrationResult r = core::run_calibration(req);
  ASSERT_EQ(r.excluded.size(), 1u);
  EXPECT_EQ(r.excluded[0].id, "diverged");
  EXPECT_NE(r.excluded[0].reason.find("divergence_speed"), std::string::npos) << r.excluded[0].reason;
  EXPECT_EQ(r.train_ids, (std::vector<std::string>{"ok0", "ok1", "ok2"}));
  std::vector<double> p, m;
  for (int i = 0; i < 3; ++i) {
    p.push_back(samples[std::size_t(i)].planned_total);
    m.push_back(samples[std::size_t(i)].measured_total_m3);
  }
  EXPECT_DOUBLE_EQ(r.scale, core::fit_through_origin(p, m));  // the diverged replay is not averaged in
}

TEST(CalibrateCli, EndToEndInProcessAndOnAServer) {
  const fs::path dir = fs::temp_directory_path() / ("pliant_calibrate_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string trajs;
  for (int seed = 1; seed <= 4; ++seed) {
    const std::string t = (dir / ("trrt" + std::to_string(seed) + ".json")).string();
    ASSERT_EQ(run_cli(dir, "plan " + kPress + " --planner trrt --seed " + std::to_string(seed) + " -o " + t), 0);
    trajs += " " + t;
  }
  const auto calibrate = [&](const std::string& out, const std::string& extra) {
    return run_cli(dir, "calibrate " + kPress + trajs + " -q --holdout 0.25 -o " + (dir / out).string() + " " + extra);
  };
  ASSERT_EQ(calibrate("a.yaml", "--jobs 2 --samples " + (dir / "a.json").string() + " --plot " + (dir / "a").string()),
            0)
      << core::read_file((dir / "err.txt").string());
  ASSERT_EQ(calibrate("b.yaml", "--jobs 1"), 0);
  const std::string a = core::read_file((dir / "a.yaml").string());
  EXPECT_EQ(a, core::read_file((dir / "b.yaml").string())) << "same inputs, same calibration";
  EXPECT_TRUE(fs::file_size(dir / "a_scatter.png") > 1000);
  EXPECT_TRUE(fs::file_size(dir / "a_trajectory.png") > 1000);

  // the written scale reproduces the measured totals it was fitted on with the reported R²
  const core::CalibrationFile cal = core::read_calibration((dir / "a.yaml").string());
  const auto samples = nlohmann::json::parse(core::read_file((dir / "a.json").string()));
  std::vector<double> pred, meas;
  for (const auto& s : samples["samples"]) {
    ASSERT_EQ(s["status"], "ok");
    if (s["split"] != "train") continue;
    pred.push_back(cal.result.scale * s["planned_total"].get<double>());
    meas.push_back(s["measured_total_m3"].get<double>());
  }
  ASSERT_EQ(pred.size(), 3u);
  EXPECT_NEAR(core::r_squared(pred, meas), cal.result.totals_least_squares.r2, 1e-12);
  EXPECT_GT(cal.result.totals_least_squares.r2, 0.0);
  // the measured total of a sample is what the validator itself reports for that trajectory
  const std::string t1 = (dir / "trrt1.json").string(), r1 = (dir / "r1.json").string();
  ASSERT_EQ(std::system((std::string(PLIANT_VALIDATOR_EXE) + " replay " + kPress + " " + t1 + " -q -o " + r1 +
                         " >/dev/null 2>&1")
                            .c_str()),
            0);
  const auto replayed = nlohmann::json::parse(core::read_file(r1));
  for (const auto& s : samples["samples"]) {
    if (s["id"] == "trrt1") {
      EXPECT_DOUBLE_EQ(s["measured_total_m3"].get<double>(), replayed["totals"]["volume_lost_sum_m3"].get<double>());
    }
  }

  // a real server gives the same calibration as the in-process replays
  {
    sim_validator::LocalServer server(PLIANT_VALIDATOR_EXE, PLIANT_SOURCE_ROOT, 2);
    ASSERT_EQ(calibrate("c.yaml", "--server " + server.target()), 0) << core::read_file((dir / "err.txt").string());
  }
  EXPECT_EQ(a, core::read_file((dir / "c.yaml").string()));

  // plan --calibration reports scale · cost per waypoint and in total
  const std::string p = (dir / "p.json").string();
  ASSERT_EQ(run_cli(dir, "plan " + kPress + " --calibration " + (dir / "a.yaml").string() + " -o " + p), 0);
  const auto traj = nlohmann::json::parse(core::read_file(p));
  double total = 0;
  for (const auto& wp : traj["waypoints"]) {
    EXPECT_DOUBLE_EQ(wp["calibrated_cost_m3"].get<double>(), cal.result.scale * wp["cost"].get<double>());
    total += wp["calibrated_cost_m3"].get<double>();
  }
  EXPECT_NEAR(traj["totals"]["calibrated_deformation_m3"].get<double>(), total, 1e-18);
  EXPECT_GT(total, 0.0);
  EXPECT_EQ(core::read_trajectory(p).calibration->total_m3, traj["totals"]["calibrated_deformation_m3"].get<double>());
  fs::remove_all(dir);
}
