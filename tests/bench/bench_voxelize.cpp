// bench_voxelize.cpp — solid voxelization of a ~10k-triangle closed mesh on a 100³ grid, and the
// world build of the bundled scenarios.
#include "pliant/core/scenario.h"
#include "pliant/core/voxelize.h"

#include <benchmark/benchmark.h>

#include <cmath>

using namespace pliant::core;

namespace {
std::shared_ptr<const TriangleMesh> uv_sphere(double r, int slices, int stacks) {
  auto m = std::make_shared<TriangleMesh>();
  m->vertices.emplace_back(0, 0, -r);
  for (int j = 1; j < stacks; ++j) {
    const double th = M_PI * j / stacks - M_PI / 2;
    for (int i = 0; i < slices; ++i) {
      const double ph = 2 * M_PI * i / slices;
      m->vertices.emplace_back(r * std::cos(th) * std::cos(ph), r * std::cos(th) * std::sin(ph), r * std::sin(th));
    }
  }
  m->vertices.emplace_back(0, 0, r);
  const int top = int(m->vertices.size()) - 1;
  for (int i = 0; i < slices; ++i) m->faces.emplace_back(0, 1 + (i + 1) % slices, 1 + i);
  for (int j = 0; j + 2 < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const int a = 1 + j * slices + i, b = 1 + j * slices + (i + 1) % slices;
      m->faces.emplace_back(a, b, b + slices);
      m->faces.emplace_back(a, b + slices, a + slices);
    }
  const int last = 1 + (stacks - 2) * slices;
  for (int i = 0; i < slices; ++i) m->faces.emplace_back(last + i, last + (i + 1) % slices, top);
  return m;
}
}  // namespace

static void BM_Voxelize_Mesh10k_100cubed(benchmark::State& state) {
  const auto mesh = uv_sphere(0.35, 71, 71);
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
