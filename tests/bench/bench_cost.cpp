// bench_cost.cpp — Google Benchmark of the Eq. 1 pose evaluation, the hot path of every planner.
// Paper §IV-E: 84 µs for a 1000-voxel cube. Target here: ≤ 1 µs on one core.
#include <benchmark/benchmark.h>

#include <random>

#include "pliant/core/cost.h"
#include "pliant/core/scenario.h"

using namespace pliant::core;

namespace {

/// 1000-point soft cube (10×10×10 at 8 mm) with a rigid 2×2×2 core.
RobotModel cube_robot() {
  std::vector<Eigen::Vector3d> pts;
  std::vector<Material> mats;
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 10; ++i) {
        const Eigen::Vector3d p((i - 4.5) * 0.008, (j - 4.5) * 0.008, (k - 4.5) * 0.008);
        pts.push_back(p);
        mats.push_back(p.cwiseAbs().maxCoeff() < 0.008 ? Material::rigid() : Material{0.5, 1.0});
      }
  return RobotModel(pts, mats, 0.008);
}

std::vector<Eigen::Isometry3d> random_poses(const GridSpec& spec, double margin, int n) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Isometry3d> poses;
  const Eigen::Vector3d lo = spec.origin + Eigen::Vector3d::Constant(margin);
  const Eigen::Vector3d span = spec.max_corner() - spec.origin - Eigen::Vector3d::Constant(2 * margin);
  for (int i = 0; i < n; ++i) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    Eigen::Quaterniond q(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    p.linear() = q.normalized().toRotationMatrix();
    p.translation() = lo + Eigen::Vector3d(u(rng) * span.x(), u(rng) * span.y(), u(rng) * span.z());
    poses.push_back(p);
  }
  return poses;
}

struct Fixture {
  std::shared_ptr<const VoxelGrid> grid;
  RobotModel robot;
  std::vector<Eigen::Isometry3d> poses;
};

/// The default triple-wall environment (54 000 voxels), soft walls.
const Fixture& triple_wall() {
  static Fixture f = [] {
    Fixture x;
    auto world = build_world(load_scenario(PLIANT_SOURCE_ROOT "/configs/triple_wall.yaml"));
    x.grid = world->grid;
    x.robot = cube_robot();
    x.poses = random_poses(x.grid->spec(), x.robot.radius(), 4096);
    return x;
  }();
  return f;
}

/// 100³ = 1 M voxels, random soft/rigid/free materials.
const Fixture& megavoxel() {
  static Fixture f = [] {
    Fixture x;
    GridSpec spec;
    spec.resolution = 0.008;
    spec.dims = Eigen::Vector3i(100, 100, 100);
    auto g = std::make_shared<VoxelGrid>(spec);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (std::size_t i = 0; i < g->size(); ++i) {
      const float r = u(rng);
      if (r < 0.6f) continue;
      g->set(i, r < 0.62f ? 0.0f : 0.5f, 1.0f + 3.0f * u(rng));
    }
    x.grid = g;
    x.robot = cube_robot();
    x.poses = random_poses(spec, x.robot.radius(), 4096);
    return x;
  }();
  return f;
}

void run(benchmark::State& state, const Fixture& f, bool scalar, bool reference) {
  CostField field(f.grid, f.robot);
  field.set_force_scalar(scalar);
  std::size_t i = 0, infeasible = 0;
  double sum = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d& p = f.poses[i++ & 4095];
    const double c = reference ? field.evaluate_reference(p) : field.evaluate(p);
    if (std::isnan(c))
      ++infeasible;
    else
      sum += c;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["points"] = double(f.robot.size());
  state.counters["infeasible_share"] = double(infeasible) / double(std::max<std::size_t>(1, i));
  state.counters["evals/s"] = benchmark::Counter(double(i), benchmark::Counter::kIsRate);
}

}  // namespace

static void BM_Cost_TripleWall_54k(benchmark::State& s) { run(s, triple_wall(), false, false); }
static void BM_Cost_TripleWall_54k_Scalar(benchmark::State& s) { run(s, triple_wall(), true, false); }
static void BM_Cost_TripleWall_54k_Reference(benchmark::State& s) { run(s, triple_wall(), false, true); }
static void BM_Cost_Random_1M(benchmark::State& s) { run(s, megavoxel(), false, false); }
static void BM_Cost_Random_1M_Scalar(benchmark::State& s) { run(s, megavoxel(), true, false); }
BENCHMARK(BM_Cost_TripleWall_54k);
BENCHMARK(BM_Cost_TripleWall_54k_Scalar);
BENCHMARK(BM_Cost_TripleWall_54k_Reference);
BENCHMARK(BM_Cost_Random_1M);
BENCHMARK(BM_Cost_Random_1M_Scalar);

static void BM_CostField_Build_1M(benchmark::State& s) {
  const Fixture& f = megavoxel();
  for (auto _ : s) {
    CostField field(f.grid, f.robot);
    benchmark::DoNotOptimize(field);
  }
}
BENCHMARK(BM_CostField_Build_1M)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
