// test_registry.cpp — the by-name registry, typed parameters, and the `direct` planner on the
// bundled scenarios (conformance: solved paths start/end at the query and every waypoint is feasible).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "pliant/core/error.h"
#include "pliant/core/planner.h"
#include "pliant/core/trajectory.h"
#include "pliant/planners/register.h"
#include "pliant/sim_validator/tet_mesh.h"

using namespace pliant;
using namespace pliant::core;

namespace {
std::unique_ptr<World> load(const std::string& rel) {
  return build_world(load_scenario(std::string(PLIANT_SOURCE_ROOT) + "/" + rel));
}
}  // namespace

TEST(Registry, CreatesByNameAndAppliesParameters) {
  planners::register_builtin_planners();
  bool found = false;
  for (const auto& info : registered_planners()) found |= info.name == "direct";
  EXPECT_TRUE(found);
  auto p = create_planner("direct", {{"step", "0.004"}});
  EXPECT_EQ(p->name(), "direct");
  EXPECT_EQ(std::stod(p->params().get("step")), 0.004);
  EXPECT_THROW(create_planner("no_such_planner"), Error);
  try {
    create_planner("direct", {{"stepp", "1"}});
    FAIL() << "unknown parameter accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("known: step, max_waypoints"), std::string::npos) << e.what();
  }
  EXPECT_THROW(create_planner("direct", {{"step", "-1"}}), Error);
  EXPECT_THROW(create_planner("direct", {{"step", "abc"}}), Error);
  EXPECT_THROW(create_planner("direct", {{"step", "inf"}}), Error);
  EXPECT_THROW(create_planner("direct", {{"max_waypoints", "2.5"}}), Error);
}

TEST(Registry, ParamSetTypes) {
  ParamSet ps;
  double d = 0;
  long long i = 0;
  bool b = false;
  std::string s;
  ps.declare_double("d", &d, 0.5, 0.0, 1.0, "a double");
  ps.declare_int("i", &i, 3, 1, 10, "an int");
  ps.declare_bool("b", &b, true, "a bool");
  ps.declare_choice("s", &s, "x", {"x", "y"}, "a choice");
  EXPECT_EQ(d, 0.5);
  EXPECT_EQ(i, 3);
  EXPECT_TRUE(b);
  EXPECT_EQ(s, "x");
  ps.set("d", "0.25");
  ps.set("i", "10");
  ps.set("b", "false");
  ps.set("s", "y");
  EXPECT_EQ(d, 0.25);
  EXPECT_EQ(i, 10);
  EXPECT_FALSE(b);
  EXPECT_EQ(s, "y");
  EXPECT_THROW(ps.set("i", "11"), Error);
  EXPECT_THROW(ps.set("b", "maybe"), Error);
  EXPECT_THROW(ps.set("s", "z"), Error);
  EXPECT_EQ(ps.values().size(), 4u);
  EXPECT_EQ(ps.info()[3].range, "x|y");
}

TEST(DirectPlanner, CrossesSoftWallsWithDeformation) {
  planners::register_builtin_planners();
  auto world = load("configs/triple_wall.yaml");
  auto planner = create_planner("direct");
  PlanRequest req;
  req.world = world.get();
  req.start = world->config.start;
  req.goal = world->config.goal;
  const PlanResult res = planner->solve(req);
  ASSERT_EQ(res.status, PlanStatus::Solved) << res.message;
  ASSERT_GE(res.waypoints.size(), 2u);
  EXPECT_NEAR((res.waypoints.front().pose.position - req.start.position).norm(), 0.0, 1e-12);
  EXPECT_NEAR((res.waypoints.back().pose.position - req.goal.position).norm(), 0.0, 1e-12);
  // 0.4 m at 8 mm steps
  EXPECT_EQ(res.waypoints.size(), 51u);
  const PathTotals t = compute_totals(res.waypoints, world->robot.radius());
  EXPECT_NEAR(t.length_m, 0.4, 1e-9);
  // the rigid 6x6 robot face passes three 2-voxel soft walls (S = 1) at 8 mm steps: every step that
  // overlaps a wall costs 36 points × S per overlapped voxel layer
  EXPECT_GT(t.deformation, 0.0);
  double expected = 0;
  for (const auto& w : res.waypoints) {
    EXPECT_TRUE(std::isfinite(w.cost));
    expected += world->cost.evaluate_reference(w.pose.isometry());
  }
  EXPECT_NEAR(t.deformation, expected, 1e-6);
  // 3 walls × 2 layers × 36 points, each layer overlapped in 6 consecutive steps
  EXPECT_NEAR(t.deformation, 3 * 2 * 36 * 6, 1e-6);
}

TEST(DirectPlanner, BlockedByRigidObstacle) {
  planners::register_builtin_planners();
  ScenarioConfig cfg = load_scenario(std::string(PLIANT_SOURCE_ROOT) + "/configs/triple_wall.yaml");
  cfg.environment[1].material = Material::rigid();
  auto world = build_world(cfg);
  PlanRequest req;
  req.world = world.get();
  req.start = cfg.start;
  req.goal = cfg.goal;
  const PlanResult res = create_planner("direct")->solve(req);
  EXPECT_EQ(res.status, PlanStatus::NoPath);
  EXPECT_TRUE(res.waypoints.empty());
  req.goal.position.y() = 0.248;  // inside the rigid wall
  EXPECT_EQ(create_planner("direct")->solve(req).status, PlanStatus::InvalidGoal);
}

TEST(DirectPlanner, RotatesAndStaysDeterministic) {
  planners::register_builtin_planners();
  auto world = load("configs/triple_wall.yaml");
  PlanRequest req;
  req.world = world.get();
  req.start = world->config.start;
  req.goal = world->config.start;
  req.goal.position.y() += 0.04;
  req.goal.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  auto a = create_planner("direct")->solve(req);
  auto b = create_planner("direct")->solve(req);
  ASSERT_EQ(a.status, PlanStatus::Solved);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
    EXPECT_EQ(a.waypoints[i].pose.position, b.waypoints[i].pose.position);
    EXPECT_EQ(a.waypoints[i].cost, b.waypoints[i].cost);
  }
  // no robot point moves more than one voxel between samples
  for (std::size_t i = 1; i < a.waypoints.size(); ++i) {
    const double d =
        (a.waypoints[i].pose.position - a.waypoints[i - 1].pose.position).norm() +
        world->robot.radius() * a.waypoints[i].pose.orientation.angularDistance(a.waypoints[i - 1].pose.orientation);
    EXPECT_LE(d, 0.008 + 1e-9);
  }
}

TEST(TetMesh, VoxelSplitIsConformingAndExact) {
  std::vector<Eigen::Vector3i> lattice;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) lattice.emplace_back(i, j, k);
  const auto mesh = sim_validator::tetrahedralize_voxels(lattice, 0.01);
  EXPECT_EQ(mesh.tets.size(), 27u * 6u);
  EXPECT_EQ(mesh.nodes.size(), 64u);  // shared corners
  EXPECT_NEAR(sim_validator::total_volume(mesh, mesh.nodes), 27e-6, 1e-15);
  EXPECT_EQ(sim_validator::count_inverted(mesh, mesh.nodes), 0u);
  // conforming: every triangular face is shared by at most 2 tets; boundary faces = 6 sides × 9 × 2
  std::map<std::array<int, 3>, int> faces;
  for (const auto& t : mesh.tets)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<int, 3> f{};
      int n = 0;
      for (int v = 0; v < 4; ++v)
        if (v != skip) f[std::size_t(n++)] = t[std::size_t(v)];
      std::sort(f.begin(), f.end());
      ++faces[f];
    }
  int boundary = 0;
  for (const auto& [f, count] : faces) {
    EXPECT_LE(count, 2);
    boundary += count == 1;
  }
  EXPECT_EQ(boundary, 6 * 9 * 2);
  // squash the top layer: volume drops and nothing inverts for a mild squash
  auto moved = mesh.nodes;
  for (auto& p : moved)
    if (p.z() > 0.025) p.z() -= 0.005;
  EXPECT_NEAR(sim_validator::total_volume(mesh, moved), 27e-6 - 9 * 0.005 * 1e-4, 1e-12);
  EXPECT_EQ(sim_validator::count_inverted(mesh, moved), 0u);
}
