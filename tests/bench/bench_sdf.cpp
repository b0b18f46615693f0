// bench_sdf.cpp — Google Benchmark of build_sdf on a 100^3 grid: EDT only and FCL-refined for a
// box + sphere + cylinder scene, and FCL-refined for a ~2k-triangle mesh sphere.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "../support/uv_sphere.h"
#include "pliant/core/sdf.h"
#include "pliant/core/voxelize.h"

namespace {

using namespace pliant::core;

constexpr double kPi = 3.14159265358979323846;

GridSpec grid_100() {
  GridSpec g;
  g.resolution = 0.008;
  g.dims = Eigen::Vector3i(100, 100, 100);
  g.origin = Eigen::Vector3d::Constant(-0.4);
  return g;
}

Eigen::Isometry3d pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  p.translation() = t;
  return p;
}

std::vector<ShapeInstance> primitive_scene() {
  return {{Shape::box(Eigen::Vector3d(0.3, 0.2, 0.25)), pose(0.5, {1, 2, 3}, {-0.15, -0.1, 0.0})},
          {Shape::sphere(0.15), pose(0.0, {0, 0, 1}, {0.18, 0.15, 0.1})},
          {Shape::cylinder(0.08, 0.4), pose(0.9, {1, 0, 0}, {0.1, -0.2, -0.15})}};
}

/// Closed UV sphere (slices * (stacks-1) * 2 triangles).
std::vector<ShapeInstance> mesh_scene() {
  const double r = 0.28;
  const int slices = 48, stacks = 24;  // 2208 triangles
  auto m = pliant::test::uv_sphere(r, slices, stacks);
  return {{Shape::from_mesh(m), pose(0.3, {0, 1, 1}, {0.01, -0.02, 0.015})}};
}

std::vector<std::uint8_t> occupancy(const GridSpec& spec, const std::vector<ShapeInstance>& shapes) {
  std::vector<std::uint8_t> occ(spec.size(), 0);
  for (const auto& s : shapes) {
    const auto mask = voxelize_solid(s, spec);
    for (std::size_t i = 0; i < occ.size(); ++i) occ[i] |= mask[i];
  }
  return occ;
}

void run(benchmark::State& state, const std::vector<ShapeInstance>& shapes, bool use_fcl) {
  const GridSpec spec = grid_100();
  const auto occ = occupancy(spec, shapes);
  SdfConfig cfg;
  cfg.use_fcl = use_fcl;
  for (auto _ : state) {
    SignedDistanceField sdf = build_sdf(spec, occ, shapes, cfg);
    benchmark::DoNotOptimize(sdf.data().data());
  }
  state.counters["voxels"] = double(spec.size());
}

void BM_SdfPrimitivesEdtOnly(benchmark::State& state) { run(state, primitive_scene(), false); }
void BM_SdfPrimitivesFcl(benchmark::State& state) { run(state, primitive_scene(), true); }
void BM_SdfMeshSphereFcl(benchmark::State& state) { run(state, mesh_scene(), true); }

BENCHMARK(BM_SdfPrimitivesEdtOnly)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SdfPrimitivesFcl)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SdfMeshSphereFcl)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
