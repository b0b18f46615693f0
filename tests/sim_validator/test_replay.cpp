// test_replay.cpp — Bullet replay: volume loss in free space, through holes, hard/soft contact,
// recovery, divergence, determinism and input checks (tests/sim_validator/data/*.yaml).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pliant/core/error.h"
#include "pliant/core/scenario.h"
#include "pliant/core/trajectory.h"
#include "pliant/sim_validator/replay.h"

using namespace pliant;
using namespace pliant::sim_validator;

namespace {

std::string data(const std::string& name) { return std::string(PLIANT_SIM_TEST_DATA) + "/" + name; }

std::unique_ptr<core::World> world_of(const std::string& file, const std::string& variant = "") {
  return core::build_world(core::load_scenario(data(file), variant));
}

/// Straight-line trajectory through `points` with a waypoint every `spacing` metres.
core::TrajectoryFile line(const core::World& w, const std::vector<Eigen::Vector3d>& points, double spacing = 0.005) {
  core::TrajectoryFile t;
  t.planner = "test";
  t.scenario_name = w.config.name;
  t.scenario_sha256 = w.scenario_sha256;
  t.status = core::PlanStatus::Solved;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const int n = std::max(1, int(std::ceil((points[i + 1] - points[i]).norm() / spacing)));
    for (int k = (i == 0 ? 0 : 1); k <= n; ++k) {
      core::Waypoint wp;
      wp.pose.position = points[i] + (points[i + 1] - points[i]) * (double(k) / n);
      t.waypoints.push_back(wp);
    }
  }
  return t;
}

void print(const char* what, const ReplayResult& r) {
  std::printf(
      "%s: status %s robot max %.3g m3 (%.3g) env max %.3g m3 res env %.3g res robot %.3g pen %.3g inv %zu "
      "sim_cost %.3g steps %zu wall %.2f s rtf %.1f tets %zu/%zu %s\n",
      what, to_string(r.status), r.totals.max_robot_volume_lost_m3,
      r.robot_rest_volume_m3 > 0 ? r.totals.max_robot_volume_lost_m3 / r.robot_rest_volume_m3 : 0.0,
      r.totals.max_env_volume_lost_m3, r.residual.env_volume_lost_m3, r.residual.robot_volume_lost_m3,
      r.totals.max_penetration_m, r.totals.max_inverted_tets, r.totals.sim_cost, r.totals.steps, r.totals.wall_time,
      r.totals.real_time_factor, r.robot_tets, r.env_tets, r.message.c_str());
}

}  // namespace

TEST(Replay, FreeSpaceLosesNoVolume) {
  auto w = world_of("free_space.yaml");
  const auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.20, 0.06}});
  const ReplayResult r = replay(*w, t, config_from_scenario(w->config));
  print("free", r);
  ASSERT_EQ(r.status, ReplayStatus::Ok) << r.message;
  EXPECT_EQ(r.waypoints.size(), t.waypoints.size());
  EXPECT_EQ(r.robot_tets, 384u);
  EXPECT_FALSE(r.robot_hard);
  for (const auto& m : r.waypoints) {
    EXPECT_LT(m.robot_volume_lost_ratio, 0.01) << "waypoint " << m.index;
    EXPECT_EQ(m.env_volume_lost_m3, 0.0);
    EXPECT_EQ(m.robot_inverted_tets, 0u);
  }
}

TEST(Replay, HolesLossGrowsAsHoleShrinks) {
  double prev = -1.0;
  for (const char* f : {"hole_38.yaml", "hole_32.yaml", "hole_26.yaml"}) {
    auto w = world_of(f);
    const auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.20, 0.06}});
    const ReplayResult r = replay(*w, t, config_from_scenario(w->config));
    print(f, r);
    ASSERT_EQ(r.status, ReplayStatus::Ok) << f << ": " << r.message;
    EXPECT_GT(r.totals.max_robot_volume_lost_m3, prev) << f;
    EXPECT_GT(r.totals.sim_cost, 0.0) << f;
    EXPECT_EQ(r.env_rigid_bodies, 4u);
    EXPECT_EQ(r.totals.max_env_volume_lost_m3, 0.0);  // rigid posts lose nothing
    EXPECT_LT(r.residual.robot_volume_lost_ratio, 0.01) << f << ": the cube recovers behind the hole";
    prev = r.totals.max_robot_volume_lost_m3;
  }
}

TEST(Replay, HardRobotInFoam) {
  auto w = world_of("foam.yaml");
  const auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.105, 0.06}, {0.06, 0.04, 0.06}});
  const ReplayResult r = replay(*w, t, config_from_scenario(w->config));
  print("hard foam", r);
  ASSERT_EQ(r.status, ReplayStatus::Ok) << r.message;
  EXPECT_TRUE(r.robot_hard);
  EXPECT_EQ(r.env_soft_bodies, 1u);
  EXPECT_EQ(r.env_tets, 648u);
  EXPECT_GT(r.env_pinned_nodes, 0u);                                        // glued to the backing
  EXPECT_GT(r.totals.max_env_volume_lost_m3, 0.05 * r.env_rest_volume_m3);  // a 15 mm press into 30 mm foam
  EXPECT_EQ(r.totals.max_robot_volume_lost_m3, 0.0);
  EXPECT_LT(r.totals.max_penetration_m, 0.002);
  EXPECT_EQ(r.totals.max_inverted_tets, 0u);
  // free space before contact: nothing lost
  EXPECT_LT(r.waypoints[2].env_volume_lost_m3, 1e-12);
}

TEST(Replay, FoamRecoversAfterLeavingContact) {
  auto w = world_of("foam.yaml");
  const auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.105, 0.06}, {0.06, 0.04, 0.06}});
  const ReplayResult r = replay(*w, t, config_from_scenario(w->config));
  ASSERT_EQ(r.status, ReplayStatus::Ok) << r.message;
  // deepest press at the turning waypoint, then back in free space
  std::size_t deepest = 0;
  for (std::size_t i = 0; i < r.waypoints.size(); ++i)
    if (r.waypoints[i].env_volume_lost_m3 > r.waypoints[deepest].env_volume_lost_m3) deepest = i;
  EXPECT_GT(deepest, 5u);
  EXPECT_LT(deepest + 5, r.waypoints.size());
  EXPECT_LT(r.waypoints.back().env_volume_lost_m3, 0.01 * r.totals.max_env_volume_lost_m3);
  EXPECT_LT(r.residual.env_volume_lost_m3, 0.001 * r.totals.max_env_volume_lost_m3);
  EXPECT_LT(r.residual.env_max_displacement_m, 0.001);
  EXPECT_EQ(r.residual.env_inverted_tets, 0u);
  EXPECT_TRUE(r.residual.settled);
}

TEST(Replay, ClassicWorldIsSelectableAndMangles) {
  auto w = world_of("foam.yaml");
  const auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.105, 0.06}, {0.06, 0.04, 0.06}});
  ReplayConfig c = config_from_scenario(w->config);
  c.rigid_inset = false;  // the full-size cube presses 2 mm deeper: deep enough for the links to stay folded
  const ReplayResult fem = replay(*w, t, c);
  apply_setting(c, "world", "classic");
  const ReplayResult classic = replay(*w, t, c);
  print("classic", classic);
  ASSERT_EQ(classic.status, ReplayStatus::Ok) << classic.message;
  EXPECT_EQ(classic.config.world, WorldKind::Classic);
  EXPECT_GT(classic.totals.max_env_volume_lost_m3, 0.0);
  // edge-length links do not restore volume: the classic world keeps part of the dent
  EXPECT_GT(classic.residual.env_volume_lost_m3, 100.0 * fem.residual.env_volume_lost_m3);
}

TEST(Replay, SoftRobotInFoam) {
  auto w = world_of("foam.yaml", "soft_robot_soft_env");
  const auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.105, 0.06}, {0.06, 0.04, 0.06}});
  const ReplayResult r = replay(*w, t, config_from_scenario(w->config));
  print("soft foam", r);
  ASSERT_EQ(r.status, ReplayStatus::Ok) << r.message;
  EXPECT_FALSE(r.robot_hard);
  EXPECT_GT(r.robot_anchored_nodes, 0u);
  EXPECT_GT(r.totals.max_env_volume_lost_m3, 0.01 * r.env_rest_volume_m3);
  EXPECT_GT(r.totals.max_robot_volume_lost_m3, 0.01 * r.robot_rest_volume_m3);
  // held at the deepest press, the soft shell is crushed between the core and the foam and a few
  // tets pass tear_stretch; everything that did not tear recovers, and the torn part stays small
  const ResidualMeasure& res = r.residual;
  EXPECT_LT((res.robot_volume_lost_m3 - res.robot_volume_torn_m3) / r.robot_rest_volume_m3, 0.01);
  EXPECT_LT((res.env_volume_lost_m3 - res.env_volume_torn_m3) / r.env_rest_volume_m3, 0.01);
  EXPECT_LT(res.robot_volume_torn_m3 + res.env_volume_torn_m3, 0.05 * r.robot_rest_volume_m3);
}

TEST(Replay, DivergenceIsAStatus) {
  auto w = world_of("foam.yaml");
  const auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.105, 0.06}});
  ReplayConfig c = config_from_scenario(w->config);
  c.implicit = true;  // Bullet's implicit Neo-Hookean step blows up at the first contact here
  const ReplayResult r = replay(*w, t, c);
  print("implicit", r);
  EXPECT_EQ(r.status, ReplayStatus::Diverged);
  EXPECT_GT(r.diverged_step, 0);
  EXPECT_NE(r.message.find("diverged at step"), std::string::npos);
  EXPECT_LT(r.waypoints.size(), t.waypoints.size());
  EXPECT_GT(r.waypoints.size(), 1u);  // the free-space part was measured
  // the guard's threshold: any node faster than divergence_speed ends the replay
  c = config_from_scenario(w->config);
  c.divergence_speed = 0.02;
  const ReplayResult g = replay(*w, t, c);
  EXPECT_EQ(g.status, ReplayStatus::Diverged);
  EXPECT_NE(g.message.find("divergence_speed"), std::string::npos);
  const auto j = nlohmann::json::parse(result_to_json(g));
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_EQ(j["diverged_step"], g.diverged_step);
  EXPECT_TRUE(j["residual"].is_null());
}

TEST(Replay, Deterministic) {
  auto w = world_of("foam.yaml", "soft_robot_soft_env");
  const auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.09, 0.06}}, 0.01);
  const ReplayConfig c = config_from_scenario(w->config);
  const ReplayResult a = replay(*w, t, c), b = replay(*w, t, c);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
    EXPECT_EQ(a.waypoints[i].robot_volume_lost_m3, b.waypoints[i].robot_volume_lost_m3);
    EXPECT_EQ(a.waypoints[i].env_volume_lost_m3, b.waypoints[i].env_volume_lost_m3);
    EXPECT_EQ(a.waypoints[i].penetration_m, b.waypoints[i].penetration_m);
  }
  EXPECT_EQ(a.totals.sim_cost, b.totals.sim_cost);
  EXPECT_EQ(a.residual.env_max_displacement_m, b.residual.env_max_displacement_m);
}

TEST(Replay, CancelledByProgressCallback) {
  auto w = world_of("free_space.yaml");
  const auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.20, 0.06}});
  std::size_t calls = 0;
  const ReplayResult r = replay(*w, t, config_from_scenario(w->config), [&](const ReplayProgress& p) {
    EXPECT_EQ(p.waypoints, t.waypoints.size());
    EXPECT_LE(p.step, p.total_steps);
    return ++calls < 10;
  });
  EXPECT_EQ(r.status, ReplayStatus::Cancelled);
  EXPECT_EQ(calls, 10u);
  EXPECT_EQ(r.totals.steps, 10u * std::size_t(r.config.substeps));
}

TEST(Replay, RefusesAnotherScenariosTrajectory) {
  auto w = world_of("foam.yaml");
  auto other = world_of("free_space.yaml");
  const auto t = line(*other, {{0.06, 0.04, 0.06}, {0.06, 0.06, 0.06}});
  try {
    replay(*w, t, config_from_scenario(w->config));
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.sha256"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sim_free_space"), std::string::npos) << e.what();
  }
}

TEST(Replay, BadInputIsAnError) {
  auto w = world_of("free_space.yaml");
  auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.06, 0.06}});
  ReplayConfig c = config_from_scenario(w->config);
  EXPECT_THROW(apply_setting(c, "speeed", "1"), core::Error);
  EXPECT_THROW(apply_setting(c, "speed", "fast"), core::Error);
  EXPECT_THROW(apply_setting(c, "poisson_ratio", "0.7"), core::Error);
  EXPECT_THROW(apply_setting(c, "world", "jelly"), core::Error);
  EXPECT_THROW(apply_setting(c, "substeps", "-1"), core::Error);
  c.max_tets = 100;  // the robot alone has 384
  EXPECT_THROW(replay(*w, t, c), core::Error);
  c = config_from_scenario(w->config);
  c.max_sim_time = 0.01;
  EXPECT_THROW(replay(*w, t, c), core::Error);
  c = config_from_scenario(w->config);
  t.waypoints[1].pose.position.x() = std::nan("");
  EXPECT_THROW(replay(*w, t, c), core::Error);
  t.waypoints.clear();
  EXPECT_THROW(replay(*w, t, c), core::Error);
}

TEST(Replay, ConfigFromScenarioAndJson) {
  auto w = world_of("foam.yaml");
  const ReplayConfig c = config_from_scenario(w->config);
  EXPECT_DOUBLE_EQ(c.speed, 0.05);
  EXPECT_EQ(c.world, WorldKind::Fem);
  EXPECT_EQ(c.substeps, 4);
  const auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.05, 0.06}});
  const ReplayResult r = replay(*w, t, c);
  const auto j = nlohmann::json::parse(result_to_json(r));
  EXPECT_EQ(j["format"], "pliant.validation");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["scenario"]["sha256"], w->scenario_sha256);
  EXPECT_EQ(j["bullet"]["version"], 324);
  EXPECT_EQ(j["waypoints"].size(), t.waypoints.size());
  EXPECT_EQ(j["settings"]["world"], "fem");
  EXPECT_GT(j["density"].get<double>(), 0.0);
  EXPECT_FALSE(j["residual"].is_null());
}

// Rigid environment objects from meshes: a convex plate (Bullet convex hull) and a concave L-shaped
// plate (Bullet BVH triangle mesh) behave like the box backing: the foam is glued to them, the press
// deforms it, the hard robot loses nothing and nothing passes through the mesh.
TEST(Replay, RigidMeshBackingsConvexAndConcave) {
  auto box = world_of("foam.yaml");
  const auto tb = line(*box, {{0.06, 0.04, 0.06}, {0.06, 0.105, 0.06}, {0.06, 0.04, 0.06}});
  const ReplayResult rb = replay(*box, tb, config_from_scenario(box->config));
  ASSERT_EQ(rb.status, ReplayStatus::Ok) << rb.message;
  for (const char* file : {"foam_mesh_convex.yaml", "foam_mesh_concave.yaml"}) {
    SCOPED_TRACE(file);
    auto w = world_of(file);
    const auto t = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.105, 0.06}, {0.06, 0.04, 0.06}});
    const ReplayResult r = replay(*w, t, config_from_scenario(w->config));
    print(file, r);
    ASSERT_EQ(r.status, ReplayStatus::Ok) << r.message;
    EXPECT_EQ(r.env_tets, 648u);
    EXPECT_EQ(r.env_pinned_nodes, rb.env_pinned_nodes);  // glued along the same face
    EXPECT_GT(r.totals.max_env_volume_lost_m3, 0.05 * r.env_rest_volume_m3);
    EXPECT_NEAR(r.totals.max_env_volume_lost_m3, rb.totals.max_env_volume_lost_m3,
                0.25 * rb.totals.max_env_volume_lost_m3);
    EXPECT_EQ(r.totals.max_robot_volume_lost_m3, 0.0);
    EXPECT_LT(r.totals.max_penetration_m, 0.002);
    // the convex plate is one hull; the concave L becomes static boxes over its voxels
    if (std::string(file) == "foam_mesh_concave.yaml") {
      EXPECT_EQ(r.env_rigid_bodies, 2u);
    } else {
      EXPECT_EQ(r.env_rigid_bodies, 1u);
    }
  }
}

// Every validator setting can be given in the scenario's validation section; ranges are checked
// when the validator applies them, naming the file and key.
TEST(Replay, ScenarioValidationSectionCarriesEverySetting) {
  const std::string base = std::string(PLIANT_SIM_TEST_DATA) + "/foam.yaml";
  std::ifstream in(base);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const auto pos = yaml.find("validation: {speed: 0.05}");
  ASSERT_NE(pos, std::string::npos);
  std::string good = yaml;
  good.replace(pos, 25,
               "validation: {speed: 0.05, damping: 0.02, solver_iterations: 30, implicit: false, settle_time: 0.25}");
  const ReplayConfig c = config_from_scenario(core::parse_scenario(good, base));
  EXPECT_DOUBLE_EQ(c.damping, 0.02);
  EXPECT_EQ(c.solver_iterations, 30);
  EXPECT_FALSE(c.implicit);
  EXPECT_DOUBLE_EQ(c.settle_time, 0.25);
  std::string bad = yaml;
  bad.replace(pos, 25, "validation: {damping: 50}");
  try {
    config_from_scenario(core::parse_scenario(bad, base));
    FAIL() << "damping 50 accepted";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("validation.damping"), std::string::npos) << e.what();
  }
  std::string unknown = yaml;
  unknown.replace(pos, 25, "validation: {dampning: 0.1}");
  EXPECT_THROW(core::parse_scenario(unknown, base), core::Error);
}

// Contact convention (docs/protocol.md): a path at the planner's zero clearance — every robot point in
// a free voxel, the robot's cube touching the foam's face — deforms nothing once rigid shapes are inset
// by the collision margin; without the inset the margin presses the foam in.
TEST(Replay, ZeroClearanceTouchesNothing) {
  auto w = world_of("foam.yaml");
  // the foam's −y face is at y = 0.11; the 40 mm cube at y = 0.09 touches it, sliding along x
  const auto t = line(*w, {{0.02, 0.09, 0.06}, {0.10, 0.09, 0.06}});
  for (const auto& wp : t.waypoints) ASSERT_EQ(w->cost.evaluate_reference(wp.pose.isometry()), 0.0);
  const auto press = line(*w, {{0.06, 0.04, 0.06}, {0.06, 0.10, 0.06}});
  ReplayConfig c = config_from_scenario(w->config);
  const ReplayResult pressed = replay(*w, press, c);
  const ReplayResult touch = replay(*w, t, c);
  c.rigid_inset = false;
  const ReplayResult touch_no_inset = replay(*w, t, c);
  print("touch", touch);
  print("touch, no inset", touch_no_inset);
  ASSERT_EQ(touch.status, ReplayStatus::Ok) << touch.message;
  ASSERT_EQ(touch_no_inset.status, ReplayStatus::Ok) << touch_no_inset.message;
  EXPECT_LT(touch.totals.max_env_volume_lost_m3, 0.01 * pressed.totals.max_env_volume_lost_m3);
  EXPECT_GT(touch_no_inset.totals.max_env_volume_lost_m3, 10.0 * touch.totals.max_env_volume_lost_m3);
}

// Tearing (docs/protocol.md): a rigid cube pushed through a thin foam wall held at its rim would stretch
// the wall without bound; tets past tear_stretch leave the mesh and their volume counts as lost. With
// tearing the replay ends ok and reports the torn volume, about the cube's cross-section times the wall
// thickness; the elastic part stays a finite remainder.
TEST(Replay, PushThroughTearsAPlug) {
  auto w = world_of("thin_wall.yaml");
  const auto t = line(*w, {{0.06, 0.02, 0.06}, {0.06, 0.14, 0.06}});
  const ReplayResult r = replay(*w, t, config_from_scenario(w->config));
  print("push through", r);
  ASSERT_EQ(r.status, ReplayStatus::Ok) << r.message;
  const double plug = 0.04 * 0.04 * 0.02;  // cube cross-section × wall thickness
  EXPECT_GT(r.totals.torn_volume_m3, 0.5 * plug);
  EXPECT_LT(r.totals.torn_volume_m3, 3.0 * plug);
  EXPECT_GT(r.waypoints.back().env_torn_tets, 0u);
  EXPECT_NEAR(r.waypoints.back().env_volume_torn_m3, r.totals.torn_volume_m3, 1e-12);
}
