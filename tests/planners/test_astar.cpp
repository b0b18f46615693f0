// test_astar.cpp — Algorithm 1 returns the exact optimum of (1-p)·length + p·deformation
// (against an independent exhaustive Dijkstra on random grids, all four hard/soft combinations),
// statuses, and the paper's qualitative results on the bundled scenarios (Pareto sweeps).
#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <random>

#include "pliant/core/error.h"
#include "pliant/planners/astar.h"
#include "pliant/planners/register.h"
#include "pliant/planners/sweep.h"

using namespace pliant;
using namespace pliant::core;

namespace {

/// A small world built directly: random materials, a 2×2×2-point robot.
std::unique_ptr<World> random_world(unsigned seed, bool hard_robot, bool hard_env) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GridSpec spec;
  spec.resolution = 0.01;
  spec.dims = Eigen::Vector3i(7, 7, 5);
  auto grid = std::make_shared<VoxelGrid>(spec);
  for (std::size_t i = 0; i < grid->size(); ++i) {
    if (u(rng) < (hard_env ? 0.93 : 0.55)) continue;  // free (fewer obstacles when they are rigid)
    const float d = hard_env ? 0.0f : float(0.1 + 0.9 * u(rng));
    grid->set(i, d, float(5.0 * u(rng)));
  }
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) pts.emplace_back((i - 0.5) * 0.01, (j - 0.5) * 0.01, (k - 0.5) * 0.01);
  const Material m = hard_robot ? Material::rigid() : Material{0.5, 2.0};
  auto w = std::make_unique<World>();
  w->grid = grid;
  w->robot = RobotModel(pts, std::vector<Material>(pts.size(), m), 0.01);
  w->cost = CostField(grid, w->robot, OutsidePolicy::Infeasible);
  return w;
}

Pose node_pose(const Eigen::Vector3i& ijk) {
  Pose p;
  p.position = ijk.cast<double>() * 0.01;  // robot origin on voxel corners: points on voxel centres
  return p;
}

/// Exhaustive Dijkstra with costs from Eq. 1 in double precision (CostField::evaluate_reference).
/// With `swept`, a diagonal move is allowed only when every other corner of its unit box is feasible
/// and costs no more than the end state (the planner's swept_moves rule).
double dijkstra_optimum(const World& w, const Eigen::Vector3i& s, const Eigen::Vector3i& g, double p, int conn,
                        bool swept) {
  const GridSpec& L = w.grid->spec();
  const std::size_t n = L.size();
  std::vector<double> cost(n), dist(n, INFINITY);
  for (std::size_t v = 0; v < n; ++v) cost[v] = w.cost.evaluate_reference(node_pose(L.unlinear(v)).isometry());
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  const std::size_t start = L.linear(s), goal = L.linear(g);
  if (!std::isfinite(cost[start]) || !std::isfinite(cost[goal])) return NAN;
  dist[start] = p * cost[start];
  q.push({dist[start], start});
  while (!q.empty()) {
    auto [d, u] = q.top();
    q.pop();
    if (d > dist[u]) continue;
    const Eigen::Vector3i ui = L.unlinear(u);
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int m = std::abs(dx) + std::abs(dy) + std::abs(dz);
          if (m == 0 || (conn == 6 && m != 1)) continue;
          const Eigen::Vector3i vi = ui + Eigen::Vector3i(dx, dy, dz);
          if (!L.contains_index(vi)) continue;
          const std::size_t v = L.linear(vi);
          if (!std::isfinite(cost[v])) continue;
          bool ok = true;
          for (int a = 0; a <= 1 && swept && m > 1; ++a)
            for (int b = 0; b <= 1; ++b)
              for (int c = 0; c <= 1; ++c) {
                const Eigen::Vector3i wi = ui + Eigen::Vector3i(a * dx, b * dy, c * dz);
                if (wi == ui || wi == vi || !L.contains_index(wi)) continue;
                const double cw = cost[L.linear(wi)];
                if (!std::isfinite(cw) || cw > cost[v] + 1e-5 * std::max(1.0, cost[v])) ok = false;
              }
          if (!ok) continue;
          const double nd = d + (1 - p) * std::sqrt(double(m)) + p * cost[v];
          if (nd < dist[v]) {
            dist[v] = nd;
            q.push({nd, v});
          }
        }
  }
  return dist[goal];
}

double objective_of(const World& w, const std::vector<Waypoint>& path, double p) {
  double len = 0, def = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    def += w.cost.evaluate_reference(path[i].pose.isometry());
    if (i) len += (path[i].pose.position - path[i - 1].pose.position).norm() / 0.01;
  }
  return (1 - p) * len + p * def;
}

}  // namespace

class AStarOptimality : public ::testing::TestWithParam<std::tuple<bool, bool>> {};

TEST_P(AStarOptimality, MatchesExhaustiveDijkstra) {
  const auto [hard_robot, hard_env] = GetParam();
  int solved = 0, unsolved = 0;
  for (unsigned seed = 1; seed <= 25; ++seed) {
    auto w = random_world(seed, hard_robot, hard_env);
    std::mt19937 rng(seed * 7919);
    std::uniform_int_distribution<int> ux(1, 6), uz(1, 4);
    const Eigen::Vector3i s(ux(rng), ux(rng), uz(rng)), g(ux(rng), ux(rng), uz(rng));
    for (int conn : {6, 26})
      for (int swept = 0; swept <= (conn == 26 ? 1 : 0); ++swept)
        for (double p : {0.0, 0.01, 0.3, 0.7, 1.0}) {
          planners::AStarPlanner a;
          a.params().set("p", std::to_string(p));
          a.params().set("connectivity", std::to_string(conn));
          a.params().set("swept_moves", std::to_string(swept));
          PlanRequest req;
          req.world = w.get();
          req.start = node_pose(s);
          req.goal = node_pose(g);
          const PlanResult r = a.solve(req);
          const double best = dijkstra_optimum(*w, s, g, p, conn, swept == 1);
          SCOPED_TRACE("seed " + std::to_string(seed) + " p " + std::to_string(p) + " conn " + std::to_string(conn) +
                       " swept " + std::to_string(swept));
          if (std::isnan(best)) {
            EXPECT_TRUE(r.status == PlanStatus::InvalidStart || r.status == PlanStatus::InvalidGoal);
          } else if (std::isinf(best)) {
            EXPECT_EQ(r.status, PlanStatus::NoPath);
            ++unsolved;
          } else {
            ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
            ++solved;
            EXPECT_NEAR(objective_of(*w, r.waypoints, p), best, 1e-5 * std::max(1.0, best));
            EXPECT_NEAR(r.stats.at("objective"), best, 1e-5 * std::max(1.0, best));
            EXPECT_EQ((r.waypoints.front().pose.position - req.start.position).norm(), 0.0);
            EXPECT_EQ((r.waypoints.back().pose.position - req.goal.position).norm(), 0.0);
            // every step is a lattice neighbour
            for (std::size_t i = 1; i < r.waypoints.size(); ++i) {
              const Eigen::Vector3d d = (r.waypoints[i].pose.position - r.waypoints[i - 1].pose.position) / 0.01;
              EXPECT_LE(d.cwiseAbs().maxCoeff(), 1.0 + 1e-9);
              if (conn == 6) {
                EXPECT_NEAR(d.cwiseAbs().sum(), 1.0, 1e-9);
              }
            }
          }
        }
  }
  EXPECT_GT(solved, 50);
  (void)unsolved;
}

INSTANTIATE_TEST_SUITE_P(HardSoft, AStarOptimality, ::testing::Combine(::testing::Bool(), ::testing::Bool()),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) ? "HardRobot" : "SoftRobot") +
                                  (std::get<1>(info.param) ? "HardEnv" : "SoftEnv");
                         });

TEST(AStar, StatusesAndCounters) {
  auto w = random_world(3, true, false);
  planners::AStarPlanner a;
  PlanRequest req;
  req.world = w.get();
  req.start = node_pose({1, 1, 1});
  req.goal = node_pose({6, 6, 4});
  req.goal.position.x() = 5.0;  // far outside
  EXPECT_EQ(a.solve(req).status, PlanStatus::InvalidGoal);
  req.goal = node_pose({6, 6, 4});
  req.start.position.x() = -3.0;
  EXPECT_EQ(a.solve(req).status, PlanStatus::InvalidStart);
  // a wall of rigid voxels across x = 3 with a hard robot: no path
  auto grid = std::make_shared<VoxelGrid>(w->grid->spec());
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 7; ++j) grid->set(grid->spec().linear({3, j, k}), 0.0f, 0.0f);
  w->grid = grid;
  w->cost = CostField(grid, w->robot);
  req.start = node_pose({1, 3, 2});
  req.goal = node_pose({6, 3, 2});
  const PlanResult r = a.solve(req);
  EXPECT_EQ(r.status, PlanStatus::NoPath);
  EXPECT_GT(r.stats.at("expansions"), 0.0);
  EXPECT_GT(r.stats.at("states_evaluated"), 0.0);
  a.params().set("max_expansions", "3");
  EXPECT_EQ(a.solve(req).status, PlanStatus::IterationLimit);
}

TEST(AStar, TimeLimit) {
  // the time limit is checked every 1024 expansions; the triple-wall detour needs ~17 000
  planners::register_builtin_planners();
  auto w = build_world(load_scenario(std::string(PLIANT_SOURCE_ROOT) + "/configs/triple_wall.yaml"));
  auto a = create_planner("astar", {{"p", "0.5"}});
  PlanRequest req;
  req.world = w.get();
  req.start = w->config.start;
  req.goal = w->config.goal;
  req.time_limit = 0.0;
  const PlanResult r = a->solve(req);
  EXPECT_EQ(r.status, PlanStatus::Timeout);
  EXPECT_TRUE(r.waypoints.empty());
  EXPECT_GE(r.stats.at("expansions"), 1024.0);
}

namespace {
std::unique_ptr<World> bundled(const std::string& name, const std::string& variant) {
  return build_world(load_scenario(std::string(PLIANT_SOURCE_ROOT) + "/configs/" + name + ".yaml", variant));
}
planners::SweepResult sweep(const World& w) {
  planners::SweepRequest req;
  req.world = &w;
  req.start = w.config.start;
  req.goal = w.config.goal;
  req.p_values = planners::parse_p_range("0:1:0.01");
  return planners::run_sweep(req);
}
void expect_monotone(const planners::SweepResult& r) {
  ASSERT_EQ(r.runs.size(), 101u);
  for (std::size_t i = 1; i < r.runs.size(); ++i) {
    if (r.runs[i].status != PlanStatus::Solved || r.runs[i - 1].status != PlanStatus::Solved) continue;
    EXPECT_LE(r.runs[i].deformation, r.runs[i - 1].deformation + 1e-6) << "p=" << r.runs[i].p;
    EXPECT_GE(r.runs[i].length_steps, r.runs[i - 1].length_steps - 1e-6) << "p=" << r.runs[i].p;
  }
}
}  // namespace

class ScenarioSweeps : public ::testing::TestWithParam<std::string> {};

TEST_P(ScenarioSweeps, ParetoMonotoneInEveryVariant) {
  for (const std::string variant :
       {"hard_robot_soft_env", "soft_robot_soft_env", "soft_robot_hard_env", "hard_robot_hard_env"}) {
    SCOPED_TRACE(GetParam() + " / " + variant);
    auto w = bundled(GetParam(), variant);
    const auto r = sweep(*w);
    expect_monotone(r);
  }
}

INSTANTIATE_TEST_SUITE_P(Bundled, ScenarioSweeps, ::testing::Values("triple_wall", "multi_cost", "pr2_foam"));

TEST(PaperScenarios, TripleWallClasses) {
  auto w = bundled("triple_wall", "");
  const auto r = sweep(*w);
  // p ≈ 0: the shortest path straight through the three walls, the most deformation
  const auto& p0 = r.runs.front();
  EXPECT_NEAR(p0.length_steps, 50.0, 1e-9);
  EXPECT_GT(p0.deformation, 0.0);
  // at least three Pareto classes: through, medium, deformation-free detour
  std::size_t front = 0;
  for (const auto& c : r.classes) front += c.pareto;
  EXPECT_GE(front, 3u);
  // p >= 0.5: the deformation-free detour (a free path exists), longer than the straight one
  for (const auto& run : r.runs)
    if (run.p >= 0.5) {
      EXPECT_EQ(run.deformation, 0.0) << run.p;
      EXPECT_GT(run.length_steps, p0.length_steps);
    }
  // a medium class strictly between the extremes
  bool medium = false;
  for (const auto& c : r.classes) medium |= c.deformation > 0 && c.deformation < p0.deformation;
  EXPECT_TRUE(medium);
  // fully rigid: only deformation-free paths, for every p
  auto rigid = bundled("triple_wall", "hard_robot_hard_env");
  for (const auto& run : sweep(*rigid).runs) {
    ASSERT_EQ(run.status, PlanStatus::Solved);
    EXPECT_EQ(run.deformation, 0.0);
  }
}

TEST(PaperScenarios, MultiCostMovesOntoBlue) {
  auto w = bundled("multi_cost", "");
  const auto r = sweep(*w);
  const auto& p0 = r.runs.front();
  const auto& p5 = r.runs[50];
  EXPECT_GT(p0.deformation, p5.deformation);
  EXPECT_GT(p5.length_steps, p0.length_steps);
  EXPECT_GT(p5.deformation, 0.0);  // no deformation-free path
  // at p = 0.5 the path crosses both walls only where they are blue (S = 1): 2 walls × 2 layers × 36 × 6
  EXPECT_NEAR(p5.deformation, 864.0, 1e-6);
  EXPECT_EQ(sweep(*bundled("multi_cost", "hard_robot_hard_env")).runs[50].status, PlanStatus::NoPath);
}

TEST(PaperScenarios, Pr2FoamAvoidsFoamAtHighP) {
  auto w = bundled("pr2_foam", "");
  const auto r = sweep(*w);
  EXPECT_GT(r.runs.front().deformation, 0.0);
  EXPECT_EQ(r.runs[50].deformation, 0.0);
  EXPECT_EQ(r.runs[100].deformation, 0.0);
}

TEST(Sweep, ParsesRanges) {
  EXPECT_EQ(planners::parse_p_range("0:1:0.01").size(), 101u);
  EXPECT_EQ(planners::parse_p_range("0:1:0.01")[7], 0.07);
  EXPECT_EQ(planners::parse_p_range("0,0.5,1").size(), 3u);
  EXPECT_THROW(planners::parse_p_range("0:2:0.1"), Error);
  EXPECT_THROW(planners::parse_p_range("0:1:0"), Error);
  EXPECT_THROW(planners::parse_p_range("a,b"), Error);
  EXPECT_THROW(planners::parse_p_range("0:1"), Error);
}
