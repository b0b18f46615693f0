// bench_validator.cpp — Bullet replay cost vs pliant's Eq. 1 (docs/benchmarks.md, issue 5): time per
// simulated FEM step for ~400 and ~2 000 tet cubes, hard-soft and soft-soft, against
// CostField::evaluate of the same state in the same run, and replay speed against real time.
#include <benchmark/benchmark.h>

#include <chrono>
#include <sstream>

#include "pliant/core/scenario.h"
#include "pliant/core/trajectory.h"
#include "pliant/sim_validator/replay.h"

using namespace pliant;

namespace {

/// A foam cube of n³ voxels (10 mm) glued to a rigid backing at +y; the robot is a hard 40 mm cube,
/// or for soft-soft a soft cube of m³ voxels (m = n rounded down to even, so that the centred cube
/// lies on the voxel lattice) with a rigid 20 mm core.
double robot_edge(int n) { return 0.01 * double(n - n % 2); }

std::unique_ptr<core::World> make_world(int n, bool soft_robot) {
  const double r = 0.01, s = n * r, e = robot_edge(n);
  const double gy = 0.04 + 0.5 * s + 0.01 + s + 0.02;  // robot, gap, foam, backing
  std::ostringstream y;
  y << "name: bench_" << n << (soft_robot ? "_soft" : "_hard") << "\n"
    << "grid: {origin: [0, 0, 0], size: [" << s + 0.04 << ", " << gy + 0.02 << ", " << s + 0.04
    << "], resolution: " << r << "}\n"
    << "environment:\n"
    << "  - {name: backing, shape: box, size: [" << s + 0.04 << ", 0.02, " << s + 0.04 << "], pose: {position: ["
    << 0.5 * s + 0.02 << ", " << gy - 0.01 << ", " << 0.5 * s + 0.02 << "]}, material: rigid}\n"
    << "  - {name: foam, shape: box, size: [" << s << ", " << s << ", " << s << "], pose: {position: ["
    << 0.5 * s + 0.02 << ", " << gy - 0.02 - 0.5 * s << ", " << 0.5 * s + 0.02
    << "]}, material: {deformability: 0.6, sensitivity: 1}}\n"
    << "robot:\n";
  if (soft_robot)
    y << "  {shape: box, size: [" << e << ", " << e << ", " << e << "], material: {deformability: 0.5, sensitivity: 2},"
      << " core: {shape: box, size: [0.02, 0.02, 0.02], material: rigid}}\n";
  else
    y << "  {shape: box, size: [0.04, 0.04, 0.04], material: rigid}\n";
  y << "start: {position: [" << 0.5 * s + 0.02 << ", 0.04, " << 0.5 * s + 0.02 << "]}\n"
    << "goal: {position: [" << 0.5 * s + 0.02 << ", 0.05, " << 0.5 * s + 0.02 << "]}\n";
  return core::build_world(core::parse_scenario(y.str(), "bench.yaml"));
}

/// Tow from just before contact 10 mm into the foam (1 s simulated at 10 mm/s).
core::TrajectoryFile press(const core::World& w, int n, bool soft_robot) {
  const double s = n * 0.01;
  const double half = soft_robot ? 0.5 * robot_edge(n) : 0.02;
  const double face = 0.04 + 0.5 * s + 0.01;  // foam front face (y)
  core::TrajectoryFile t;
  t.scenario_sha256 = w.scenario_sha256;
  t.planner = "bench";
  const double x = 0.5 * s + 0.02;
  for (int i = 0; i <= 10; ++i) {
    core::Waypoint wp;
    wp.pose.position = Eigen::Vector3d(x, face - half + 0.001 * i, x);
    t.waypoints.push_back(wp);
  }
  return t;
}

void BM_ReplayStep(benchmark::State& state) {
  const int n = int(state.range(0));
  const bool soft = state.range(1) != 0;
  const auto world = make_world(n, soft);
  const auto traj = press(*world, n, soft);
  sim_validator::ReplayConfig cfg = sim_validator::config_from_scenario(world->config);
  cfg.speed = 0.01;
  cfg.settle_time = 0.0;
  sim_validator::ReplayResult last;
  double step_s = 0.0;
  for (auto _ : state) {
    last = sim_validator::replay(*world, traj, cfg);
    benchmark::DoNotOptimize(last.totals.sim_cost);
    step_s += last.totals.wall_time / double(last.totals.steps);
  }
  step_s /= double(state.iterations());
  // Eq. 1 of the same state (the robot at the deepest waypoint), same run
  const Eigen::Isometry3d pose = traj.waypoints.back().pose.isometry();
  const int evals = 200000;
  double sum = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < evals; ++i) sum += world->cost.evaluate(pose);
  const double eval_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / evals;
  benchmark::DoNotOptimize(sum);
  state.counters["robot_tets"] = double(last.robot_tets);
  state.counters["env_tets"] = double(last.env_tets);
  state.counters["step_ms"] = step_s * 1e3;
  state.counters["eq1_us"] = eval_s * 1e6;
  state.counters["step_over_eq1"] = step_s / eval_s;
  state.counters["x_real_time"] = last.totals.real_time_factor;
  state.counters["env_lost_ratio"] = last.totals.max_env_volume_lost_m3 / last.env_rest_volume_m3;
  state.SetLabel(std::string(soft ? "soft-soft" : "hard-soft") + " " + sim_validator::to_string(last.status));
}

}  // namespace

// {voxels per foam cube edge, soft robot}: foam 4³·6 = 384 or 7³·6 = 2 058 tets; soft robot 384 or 1 296
BENCHMARK(BM_ReplayStep)
    ->Args({4, 0})
    ->Args({7, 0})
    ->Args({4, 1})
    ->Args({7, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

BENCHMARK_MAIN();
