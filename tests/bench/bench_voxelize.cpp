// bench_voxelize.cpp — solid voxelization of a ~10k-triangle closed mesh on a 100³ grid, and the
// world build of the bundled scenarios.
#include <benchmark/benchmark.h>

#include <cmath>

#include "../support/uv_sphere.h"
#include "pliant/core/scenario.h"
#include "pliant/core/voxelize.h"

using namespace pliant::core;

static void BM_Voxelize_Mesh10k_100cubed(benchmark::State& state) {
  const auto mesh = pliant::test::uv_sphere(0.35, 71, 71);
  GridSpec g;
  g.origin = Eigen::Vector3d::Constant(-0.4);
  g.resolution = 0.008;
  g.dims = Eigen::Vector3i(100, 100, 100);
  VoxelizeConfig cfg;
  cfg.rays_per_axis = int(state.range(0));
  const ShapeInstance s{Shape::from_mesh(mesh), Eigen::Isometry3d::Identity()};
  for (auto _ : state) benchmark::DoNotOptimize(voxelize_solid(s, g, cfg));
  state.counters["triangles"] = double(mesh->faces.size());
}
BENCHMARK(BM_Voxelize_Mesh10k_100cubed)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

static void BM_BuildWorld(benchmark::State& state, const char* rel) {
  const ScenarioConfig cfg = load_scenario(std::string(PLIANT_SOURCE_ROOT) + rel);
  for (auto _ : state) benchmark::DoNotOptimize(build_world(cfg));
}
BENCHMARK_CAPTURE(BM_BuildWorld, triple_wall, "/configs/triple_wall.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BuildWorld, foam_blocks_mesh, "/configs/foam_blocks_mesh.yaml")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
