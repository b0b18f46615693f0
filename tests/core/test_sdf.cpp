// test_sdf.cpp — squared EDT vs brute force, SDFs of analytic primitives and of a closed mesh
// (EDT-only vs FCL-refined vs analytic), union rules, interpolation, gradient and error paths.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "../support/uv_sphere.h"
#include "pliant/core/error.h"
#include "pliant/core/sdf.h"

namespace pliant::core {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Helpers: analytic signed distances in the shape frame, occupancy masks, a UV-sphere mesh.

double box_sd(const Eigen::Vector3d& size, const Eigen::Vector3d& q) {
  const Eigen::Vector3d d = q.cwiseAbs() - 0.5 * size;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

double sphere_sd(double r, const Eigen::Vector3d& q) { return q.norm() - r; }

double cylinder_sd(double r, double h, const Eigen::Vector3d& q) {
  const Eigen::Vector2d d(std::hypot(q.x(), q.y()) - r, std::abs(q.z()) - 0.5 * h);
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

/// Analytic signed distance of a placed primitive at a world point.
double analytic_sd(const ShapeInstance& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = s.pose.inverse() * p;
  switch (s.shape.kind) {
    case Shape::Kind::Box:
      return box_sd(s.shape.size, q);
    case Shape::Kind::Sphere:
      return sphere_sd(s.shape.radius, q);
    case Shape::Kind::Cylinder:
      return cylinder_sd(s.shape.radius, s.shape.height, q);
    case Shape::Kind::Mesh:
      break;
  }
  ADD_FAILURE() << "analytic_sd: mesh";
  return 0.0;
}

std::vector<std::uint8_t> occupancy_of(const GridSpec& spec, const std::function<bool(const Eigen::Vector3d&)>& in) {
  std::vector<std::uint8_t> occ(spec.size(), 0);
  for (std::size_t i = 0; i < occ.size(); ++i) occ[i] = in(spec.index_to_world(spec.unlinear(i))) ? 1 : 0;
  return occ;
}

GridSpec cube_grid(int n, double res, const Eigen::Vector3d& centre) {
  GridSpec g;
  g.resolution = res;
  g.dims = Eigen::Vector3i::Constant(n);
  g.origin = centre - Eigen::Vector3d::Constant(0.5 * n * res);
  return g;
}

Eigen::Isometry3d make_pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  pose.translation() = t;
  return pose;
}

/// Exact point-triangle distance (Ericson, Real-Time Collision Detection §5.1.5).
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

double mesh_distance(const TriangleMesh& m, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& f : m.faces)
    best = std::min(best, point_triangle_distance(p, m.vertices[f.x()], m.vertices[f.y()], m.vertices[f.z()]));
  return best;
}

/// Inside test of a convex mesh containing its frame origin: behind every face plane.
bool inside_convex_mesh(const TriangleMesh& m, const Eigen::Vector3d& p) {
  for (const auto& f : m.faces) {
    const Eigen::Vector3d& a = m.vertices[f.x()];
    const Eigen::Vector3d n = (m.vertices[f.y()] - a).cross(m.vertices[f.z()] - a);
    if (n.dot(p - a) > 0.0) return false;
  }
  return true;
}

std::vector<float> brute_force_edt_sq(const std::vector<std::uint8_t>& mask, const Eigen::Vector3i& dims,
                                      std::uint8_t target) {
  GridSpec g;
  g.dims = dims;
  std::vector<float> out(mask.size(), std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const Eigen::Vector3i a = g.unlinear(i);
    for (std::size_t j = 0; j < mask.size(); ++j) {
      if (mask[j] != target) continue;
      const Eigen::Vector3i d = g.unlinear(j) - a;
      out[i] = std::min(out[i], float(d.squaredNorm()));
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Distance transform

TEST(SdfDistanceTransform, MatchesBruteForceOnRandomMasks) {
  const std::vector<Eigen::Vector3i> shapes = {{7, 5, 6}, {1, 9, 4}, {8, 1, 1}, {1, 1, 7}, {6, 6, 1}, {11, 3, 9}};
  for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    std::mt19937 rng(seed);
    for (const auto& dims : shapes) {
      for (double density : {0.02, 0.2, 0.7}) {
        std::bernoulli_distribution bit(density);
        std::vector<std::uint8_t> mask(std::size_t(dims.prod()));
        for (auto& m : mask) m = bit(rng) ? 1 : 0;
        for (std::uint8_t target : {std::uint8_t(0), std::uint8_t(1)}) {
          const auto fast = distance_transform_sq(mask, dims, target);
          const auto slow = brute_force_edt_sq(mask, dims, target);
          ASSERT_EQ(fast.size(), slow.size());
          for (std::size_t i = 0; i < fast.size(); ++i) {
            ASSERT_EQ(fast[i], slow[i]) << "seed " << seed << " dims " << dims.transpose() << " density " << density
                                        << " target " << int(target) << " voxel " << i;
          }
        }
      }
    }
  }
}

TEST(SdfDistanceTransform, EmptyFullAndDegenerateMasks) {
  const Eigen::Vector3i dims(4, 3, 5);
  const std::vector<std::uint8_t> zeros(60, 0);
  for (float v : distance_transform_sq(zeros, dims, 1)) EXPECT_TRUE(std::isinf(v));
  for (float v : distance_transform_sq(zeros, dims, 0)) EXPECT_EQ(v, 0.0f);

  std::vector<std::uint8_t> single(1, 1);
  EXPECT_EQ(distance_transform_sq(single, Eigen::Vector3i(1, 1, 1), 1).at(0), 0.0f);
  EXPECT_TRUE(std::isinf(distance_transform_sq(single, Eigen::Vector3i(1, 1, 1), 0).at(0)));

  EXPECT_TRUE(distance_transform_sq({}, Eigen::Vector3i(0, 4, 4), 1).empty());

  // A single target at the end of a long line: distances grow quadratically.
  std::vector<std::uint8_t> line(50, 0);
  line[49] = 1;
  const auto d = distance_transform_sq(line, Eigen::Vector3i(1, 50, 1), 1);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(d[std::size_t(i)], float((49 - i) * (49 - i)));
}

TEST(SdfDistanceTransform, RejectsMismatchedMask) {
  EXPECT_THROW(distance_transform_sq(std::vector<std::uint8_t>(10, 0), Eigen::Vector3i(2, 2, 2), 1), Error);
  EXPECT_THROW(distance_transform_sq({}, Eigen::Vector3i(-1, 2, 2), 1), Error);
}

// ---------------------------------------------------------------------------------------------
// Primitive SDFs

struct PrimitiveCase {
  const char* name;
  ShapeInstance shape;
};

std::vector<PrimitiveCase> primitive_cases() {
  const Eigen::Vector3d c(0.31, -0.17, 0.52);
  std::vector<PrimitiveCase> cases;
  cases.push_back({"box", {Shape::box(Eigen::Vector3d(0.21, 0.13, 0.17)), make_pose(0.7, {1, 2, 3}, c)}});
  cases.push_back({"sphere", {Shape::sphere(0.11), make_pose(1.1, {-1, 0.5, 2}, c)}});
  cases.push_back({"cylinder", {Shape::cylinder(0.07, 0.19), make_pose(0.9, {0.3, 1, -0.4}, c)}});
  return cases;
}

TEST(SdfPrimitives, RefinedBandMatchesAnalyticAndEdtWithinAVoxel) {
  const double res = 0.008;
  for (const auto& pc : primitive_cases()) {
    SCOPED_TRACE(pc.name);
    const GridSpec spec = cube_grid(40, res, pc.shape.pose.translation() + Eigen::Vector3d(0.003, -0.002, 0.001));
    const auto occ = occupancy_of(spec, [&](const Eigen::Vector3d& p) { return analytic_sd(pc.shape, p) < 0.0; });
    SdfConfig exact_cfg;
    SdfConfig edt_cfg;
    edt_cfg.use_fcl = false;
    const SignedDistanceField exact = build_sdf(spec, occ, {pc.shape}, exact_cfg);
    const SignedDistanceField edt = build_sdf(spec, occ, {pc.shape}, edt_cfg);
    ASSERT_EQ(exact.data().size(), spec.size());

    std::size_t refined = 0;
    double worst_exact = 0.0, worst_edt = 0.0, worst_cross = 0.0;
    for (std::size_t i = 0; i < spec.size(); ++i) {
      const double truth = analytic_sd(pc.shape, spec.index_to_world(spec.unlinear(i)));
      const double e = edt.at(i), x = exact.at(i);
      ASSERT_EQ(e < 0.0, occ[i] != 0) << "EDT sign at voxel " << i;
      ASSERT_EQ(x < 0.0 || (x == 0.0 && occ[i]), occ[i] != 0) << "refined sign at voxel " << i;
      if (std::abs(e) <= exact_cfg.exact_band * res) {
        ++refined;
        worst_exact = std::max(worst_exact, std::abs(x - truth));
      } else {
        EXPECT_EQ(x, e) << "voxel " << i << " outside the band must keep its EDT value";
      }
      worst_edt = std::max(worst_edt, std::abs(e - truth));
      worst_cross = std::max(worst_cross, std::abs(e - x));
    }
    EXPECT_GT(refined, 1000u);
    EXPECT_LT(worst_exact, 1e-6) << "FCL-refined vs analytic";
    EXPECT_LT(worst_edt, 1.0 * res) << "EDT-only vs analytic";
    EXPECT_LT(worst_cross, 1.0 * res) << "FCL-refined vs EDT-only";
  }
}

TEST(SdfPrimitives, WholeGridRefinementIsExact) {
  const double res = 0.01;
  const ShapeInstance box{Shape::box(Eigen::Vector3d(0.12, 0.2, 0.09)), make_pose(0.4, {0, 1, 1}, {0.02, 0.0, -0.01})};
  const GridSpec spec = cube_grid(30, res, Eigen::Vector3d::Zero());
  const auto occ = occupancy_of(spec, [&](const Eigen::Vector3d& p) { return analytic_sd(box, p) < 0.0; });
  SdfConfig cfg;
  cfg.exact_band = 1000.0;
  const SignedDistanceField sdf = build_sdf(spec, occ, {box}, cfg);
  for (std::size_t i = 0; i < spec.size(); ++i) {
    ASSERT_NEAR(sdf.at(i), analytic_sd(box, spec.index_to_world(spec.unlinear(i))), 1e-6) << "voxel " << i;
  }
}

TEST(SdfPrimitives, UnionOfOverlappingShapes) {
  const double res = 0.008;
  const ShapeInstance a{Shape::sphere(0.09), make_pose(0.0, {0, 0, 1}, {-0.04, 0.0, 0.0})};
  const ShapeInstance b{Shape::box(Eigen::Vector3d(0.16, 0.1, 0.12)), make_pose(0.5, {1, 1, 0}, {0.05, 0.01, 0.0})};
  const GridSpec spec = cube_grid(44, res, Eigen::Vector3d(0.004, 0.0, -0.002));
  const auto occ =
      occupancy_of(spec, [&](const Eigen::Vector3d& p) { return analytic_sd(a, p) < 0 || analytic_sd(b, p) < 0; });
  SdfConfig edt_cfg;
  edt_cfg.use_fcl = false;
  const SignedDistanceField exact = build_sdf(spec, occ, {a, b});
  const SignedDistanceField edt = build_sdf(spec, occ, {a, b}, edt_cfg);
  std::size_t inside_both = 0;
  for (std::size_t i = 0; i < spec.size(); ++i) {
    const Eigen::Vector3d p = spec.index_to_world(spec.unlinear(i));
    const double da = analytic_sd(a, p), db = analytic_sd(b, p);
    const double x = exact.at(i);
    ASSERT_LT(std::abs(x - edt.at(i)), 1.0 * res) << "voxel " << i;
    if (std::abs(edt.at(i)) > 2.0 * res) continue;
    if (!occ[i]) {
      EXPECT_NEAR(x, std::min(da, db), 1e-6) << "outside the union: min over shapes, voxel " << i;
    } else if (da < 0 && db < 0) {
      ++inside_both;
      // Inside both: the deeper shape bounds the distance to the union's boundary from below; the
      // internal surface of the other shape is ignored.
      EXPECT_NEAR(x, -std::max(-da, -db), 1e-6) << "voxel " << i;
    } else {
      EXPECT_NEAR(x, da < 0 ? da : db, 1e-6) << "voxel " << i;
    }
  }
  EXPECT_GT(inside_both, 10u);
}

TEST(SdfPrimitives, DeterministicAndForShapesMatchesBuildSdf) {
  const double res = 0.01;
  const std::vector<ShapeInstance> shapes = {{Shape::cylinder(0.05, 0.2), make_pose(0.3, {1, 0, 0}, {0.0, 0.02, 0.0})},
                                             {Shape::sphere(0.06), make_pose(0.0, {0, 0, 1}, {0.07, -0.05, 0.04})}};
  const GridSpec spec = cube_grid(32, res, Eigen::Vector3d(0.0, 0.0, 0.005));
  const SignedDistanceField first = build_sdf_for_shapes(spec, shapes);
  const SignedDistanceField second = build_sdf_for_shapes(spec, shapes);
  EXPECT_EQ(first.data(), second.data());
  // The voxelizer's inside test is the analytic one for primitives: rebuild from an analytic occupancy.
  const auto occ = occupancy_of(spec, [&](const Eigen::Vector3d& p) {
    return analytic_sd(shapes[0], p) < 0.0 || analytic_sd(shapes[1], p) < 0.0;
  });
  std::size_t same = 0;
  for (std::size_t i = 0; i < spec.size(); ++i) same += ((first.at(i) < 0.0f) == (occ[i] != 0)) ? 1 : 0;
  EXPECT_GT(double(same), 0.999 * double(spec.size()));
  const SignedDistanceField direct = build_sdf(spec, occ, shapes);
  double worst = 0.0;
  for (std::size_t i = 0; i < spec.size(); ++i) worst = std::max(worst, double(std::abs(direct.at(i) - first.at(i))));
  EXPECT_LT(worst, 1.0 * res);
}

TEST(SdfPrimitives, EmptyAndFullOccupancyClampToMaxDistance) {
  GridSpec spec = cube_grid(6, 0.01, Eigen::Vector3d::Zero());
  SdfConfig cfg;
  cfg.max_distance = 2.5f;
  const SignedDistanceField empty = build_sdf(spec, std::vector<std::uint8_t>(spec.size(), 0), {}, cfg);
  for (float v : empty.data()) EXPECT_EQ(v, 2.5f);
  // a grid full of solid: beyond the grid counts as outside, so depth is the distance to the grid boundary
  const SignedDistanceField full = build_sdf(spec, std::vector<std::uint8_t>(spec.size(), 1), {}, cfg);
  for (std::size_t i = 0; i < spec.size(); ++i) {
    const Eigen::Vector3i ijk = spec.unlinear(i);
    int layer = 5;
    for (int a = 0; a < 3; ++a) layer = std::min({layer, ijk[a], 5 - ijk[a]});
    EXPECT_NEAR(full.at(i), -0.01 * (layer + 0.5), 1e-7);
  }
  cfg.max_distance = 0.012f;
  const SignedDistanceField capped = build_sdf(spec, std::vector<std::uint8_t>(spec.size(), 1), {}, cfg);
  EXPECT_FLOAT_EQ(capped.at(spec.linear({2, 2, 2})), -0.012f);
  EXPECT_DOUBLE_EQ(empty.distance(Eigen::Vector3d(0.01, 0.0, -0.02)), 2.5);
}

TEST(SdfPrimitives, HalfVoxelConventionOnAnAxisAlignedSlab) {
  // Inside = voxels with i < 5 along x on a 10x1x1 line: centres at 0.5..9.5 voxels, surface at x = 5.
  GridSpec spec;
  spec.resolution = 0.1;
  spec.dims = Eigen::Vector3i(10, 1, 1);
  std::vector<std::uint8_t> occ(10, 0);
  for (int i = 0; i < 5; ++i) occ[std::size_t(i)] = 1;
  SdfConfig cfg;
  cfg.use_fcl = false;
  const SignedDistanceField sdf = build_sdf(spec, occ, {}, cfg);
  // outside: distance to the surface at x = 5; inside: to the nearer of x = 5 and the grid boundary x = 0
  for (int i = 0; i < 10; ++i) {
    const double expected = i >= 5 ? (i + 0.5 - 5.0) * 0.1 : -0.1 * std::min(i + 0.5, 5.0 - (i + 0.5));
    EXPECT_NEAR(sdf.at(std::size_t(i)), expected, 1e-6) << i;
  }
  EXPECT_NEAR(sdf.distance(Eigen::Vector3d(0.5, 0.05, 0.05)), 0.0, 1e-7);
  EXPECT_NEAR(sdf.distance(Eigen::Vector3d(0.5, 3.0, -4.0)), 0.0, 1e-7);  // clamped along y, z
  EXPECT_NEAR(sdf.gradient(Eigen::Vector3d(0.52, 0.05, 0.05)).x(), 1.0, 1e-6);
  EXPECT_EQ(sdf.gradient(Eigen::Vector3d(0.52, 0.05, 0.05)).y(), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Interpolation and gradient

TEST(SdfInterpolation, ReproducesSamplesAndIsLinearBetweenThem) {
  GridSpec spec;
  spec.origin = Eigen::Vector3d(-0.1, 0.2, 0.0);
  spec.resolution = 0.05;
  spec.dims = Eigen::Vector3i(5, 4, 3);
  std::vector<float> values(spec.size());
  auto affine = [&](const Eigen::Vector3d& p) { return 0.3 + 1.5 * p.x() - 0.7 * p.y() + 2.0 * p.z(); };
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = float(affine(spec.index_to_world(spec.unlinear(i))));
  const SignedDistanceField sdf(spec, values);
  for (std::size_t i = 0; i < values.size(); ++i) {
    EXPECT_NEAR(sdf.distance(spec.index_to_world(spec.unlinear(i))), values[i], 1e-9);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d lo = spec.origin + Eigen::Vector3d::Constant(0.5 * spec.resolution);
  const Eigen::Vector3d span = (spec.dims.cast<double>() - Eigen::Vector3d::Ones()) * spec.resolution;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d p = lo + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(span);
    EXPECT_NEAR(sdf.distance(p), affine(p), 1e-6);
    const Eigen::Vector3d g = sdf.gradient(p);
    EXPECT_NEAR(g.x(), 1.5, 1e-4);
    EXPECT_NEAR(g.y(), -0.7, 1e-4);
    EXPECT_NEAR(g.z(), 2.0, 1e-4);
  }
  // Outside the voxel-centre box the query is clamped; the gradient is one-sided at the border.
  const Eigen::Vector3d far(5.0, -5.0, 9.0);
  const Eigen::Vector3d corner(lo.x() + span.x(), lo.y(), lo.z() + span.z());
  EXPECT_NEAR(sdf.distance(far), affine(corner), 1e-6);
  EXPECT_NEAR(sdf.gradient(far).x(), 1.5, 1e-4);
  EXPECT_NEAR(sdf.gradient(far).z(), 2.0, 1e-4);
}

TEST(SdfGradient, RadialUnitInTheBulkOfASphere) {
  const double res = 0.005;
  const double radius = 0.06;
  const ShapeInstance ball{Shape::sphere(radius), make_pose(0.0, {0, 0, 1}, {0.011, -0.007, 0.003})};
  const GridSpec spec = cube_grid(48, res, Eigen::Vector3d::Zero());
  const auto occ = occupancy_of(spec, [&](const Eigen::Vector3d& p) { return analytic_sd(ball, p) < 0.0; });
  SdfConfig whole;
  whole.exact_band = 1000.0;  // exact samples everywhere: the interpolant is then close to |p - c| - r
  const SignedDistanceField exact = build_sdf(spec, occ, {ball}, whole);
  const SignedDistanceField banded = build_sdf(spec, occ, {ball});

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d c = ball.pose.translation();
  int checked = 0, near_surface = 0, deep = 0;
  while (checked < 600) {
    const Eigen::Vector3d p = c + 0.11 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double r = (p - c).norm();
    const Eigen::Vector3d rel = spec.world_to_grid(p);
    if (r < 4 * res || (rel.array() < 2.0).any() || (rel.array() > 46.0).any()) continue;
    ++checked;
    const Eigen::Vector3d radial = (p - c) / r;
    const Eigen::Vector3d g = exact.gradient(p);
    EXPECT_NEAR(g.norm(), 1.0, 0.02) << p.transpose();
    EXPECT_GT(g.normalized().dot(radial), std::cos(0.5 * kPi / 180.0)) << p.transpose();
    const double h = 0.5 * res;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(a);
      // Exactly the documented central difference of distance() ...
      EXPECT_NEAR(g[a], (exact.distance(p + h * e) - exact.distance(p - h * e)) / (2 * h), 1e-9);
      // ... and close to its local slope (the interpolant is piecewise trilinear: O(res / r) apart).
      const double fine = (exact.distance(p + 1e-4 * res * e) - exact.distance(p - 1e-4 * res * e)) / (2e-4 * res);
      EXPECT_NEAR(g[a], fine, 0.15);
    }
    // Default field: exact near the surface, EDT-quantized (a few degrees to ~15) in the bulk.
    const double depth = std::abs(r - radius) / res;
    const Eigen::Vector3d gb = banded.gradient(p);
    if (depth < 1.0) {
      ++near_surface;
      EXPECT_NEAR(gb.norm(), 1.0, 0.15) << p.transpose();
      EXPECT_GT(gb.normalized().dot(radial), std::cos(1.0 * kPi / 180.0)) << p.transpose();
    } else if (depth > 6.0) {
      ++deep;
      EXPECT_NEAR(gb.norm(), 1.0, 0.1) << p.transpose();
      EXPECT_GT(gb.normalized().dot(radial), std::cos(15.0 * kPi / 180.0)) << p.transpose();
    }
  }
  EXPECT_GT(near_surface, 20);
  EXPECT_GT(deep, 100);
}

// ---------------------------------------------------------------------------------------------
// Mesh

TEST(SdfMesh, ClosedSphereMeshMagnitudesAndSigns) {
  const double res = 0.006;
  const double radius = 0.08;
  const auto mesh = pliant::test::uv_sphere(radius, 32, 16);
  // Hausdorff distance between the sphere and its inscribed polyhedron bounds |d_mesh - d_sphere|.
  double min_plane = radius;
  for (const auto& f : mesh->faces) {
    const Eigen::Vector3d& a = mesh->vertices[f.x()];
    const Eigen::Vector3d n = (mesh->vertices[f.y()] - a).cross(mesh->vertices[f.z()] - a).normalized();
    min_plane = std::min(min_plane, n.dot(a));
  }
  const double tessellation = radius - min_plane;
  ASSERT_GT(tessellation, 0.0);
  ASSERT_LT(tessellation, 0.5 * res);

  const ShapeInstance inst{Shape::from_mesh(mesh), make_pose(0.8, {1, -1, 2}, {0.013, 0.021, -0.009})};
  const GridSpec spec = cube_grid(36, res, inst.pose.translation() + Eigen::Vector3d(0.002, 0.0, -0.001));
  const Eigen::Isometry3d inv = inst.pose.inverse();
  const auto occ = occupancy_of(spec, [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = inv * p;
    const double r = q.norm();
    return r < min_plane || (r <= radius && inside_convex_mesh(*mesh, q));  // face loop only in the gap
  });
  const SignedDistanceField sdf = build_sdf(spec, occ, {inst});
  SdfConfig edt_cfg;
  edt_cfg.use_fcl = false;
  const SignedDistanceField edt = build_sdf(spec, occ, {inst}, edt_cfg);

  std::size_t refined_inside = 0, refined_outside = 0, brute_checked = 0;
  for (std::size_t i = 0; i < spec.size(); ++i) {
    const Eigen::Vector3d p = spec.index_to_world(spec.unlinear(i));
    const double x = sdf.at(i);
    ASSERT_LT(std::abs(x - edt.at(i)), 1.0 * res) << "voxel " << i;
    if (std::abs(edt.at(i)) > 2.0 * res) continue;
    if (occ[i]) {
      ++refined_inside;
      EXPECT_LE(x, 0.0) << "inside voxel " << i << " must be negative (FCL's mesh distance is unsigned)";
    } else {
      ++refined_outside;
      EXPECT_GE(x, 0.0) << "voxel " << i;
    }
    if ((refined_inside + refined_outside) % 3 == 0) {  // the brute force is slow in debug builds
      ++brute_checked;
      EXPECT_NEAR(std::abs(x), mesh_distance(*mesh, inv * p), 1e-6)
          << "vs brute-force point-mesh distance, voxel " << i;
    }
    EXPECT_NEAR(x, analytic_sd(ShapeInstance{Shape::sphere(radius), inst.pose}, p), tessellation + 1e-6)
        << "vs analytic sphere, voxel " << i;
  }
  EXPECT_GT(refined_inside, 500u);
  EXPECT_GT(refined_outside, 500u);
  EXPECT_GT(brute_checked, 1000u);
}

TEST(SdfMesh, UnionWithAnOverlappingBox) {
  // Inside voxels near both a mesh and a box need the mesh's own inside test (point_inside).
  const double res = 0.006;
  const double radius = 0.07;
  const auto mesh = pliant::test::uv_sphere(radius, 24, 12);
  const ShapeInstance ball{Shape::from_mesh(mesh), make_pose(0.3, {0, 1, 0}, {-0.03, 0.0, 0.0})};
  const ShapeInstance box{Shape::box(Eigen::Vector3d(0.12, 0.08, 0.1)), make_pose(0.6, {1, 0, 1}, {0.05, 0.01, 0.0})};
  const GridSpec spec = cube_grid(40, res, Eigen::Vector3d(0.01, 0.002, -0.003));
  const Eigen::Isometry3d inv = ball.pose.inverse();
  auto in_ball = [&](const Eigen::Vector3d& p) { return inside_convex_mesh(*mesh, inv * p); };
  const auto occ =
      occupancy_of(spec, [&](const Eigen::Vector3d& p) { return in_ball(p) || analytic_sd(box, p) < 0.0; });
  const SignedDistanceField sdf = build_sdf(spec, occ, {ball, box});
  std::size_t both = 0, checked = 0;
  for (std::size_t i = 0; i < spec.size(); ++i) {
    const Eigen::Vector3d p = spec.index_to_world(spec.unlinear(i));
    const double x = sdf.at(i);
    if (std::abs(x) > 2.0 * res || (i % 2) != 0) continue;  // the brute-force mesh distance is slow in debug
    ++checked;
    const double dm = mesh_distance(*mesh, inv * p);
    const double db = analytic_sd(box, p);
    const bool im = in_ball(p), ib = db < 0.0;
    double expected = 0.0;
    if (!occ[i]) {
      expected = std::min(dm, db);
    } else if (im && ib) {
      ++both;
      expected = -std::max(dm, -db);
    } else {
      expected = im ? -dm : db;
    }
    EXPECT_NEAR(x, expected, 1e-6) << "voxel " << i << " in mesh " << im << " in box " << ib;
  }
  EXPECT_GT(checked, 1000u);
  EXPECT_GT(both, 10u);
}

TEST(SdfMesh, QueriesExactlyOnVerticesAndFaces) {
  // A mesh cube whose faces and corners sit exactly on voxel centres: FCL leaves its distance
  // uninitialised for a query point touching a triangle; the builder must still return ~0 there.
  auto cube = std::make_shared<TriangleMesh>();
  const double h = 0.25;
  for (int c = 0; c < 8; ++c) cube->vertices.emplace_back((c & 1) ? h : -h, (c & 2) ? h : -h, (c & 4) ? h : -h);
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    cube->faces.emplace_back(q[0], q[1], q[2]);
    cube->faces.emplace_back(q[0], q[2], q[3]);
  }
  GridSpec spec;
  spec.resolution = 0.125;
  spec.dims = Eigen::Vector3i(8, 8, 8);
  spec.origin = Eigen::Vector3d::Constant(-0.5 - 0.0625);  // centres at -0.5, -0.375, ..., 0.375 (0.25 is one)
  const ShapeInstance inst{Shape::from_mesh(cube), Eigen::Isometry3d::Identity()};
  const auto occ = occupancy_of(spec, [&](const Eigen::Vector3d& p) { return (p.cwiseAbs().array() < h).all(); });
  SdfConfig cfg;
  cfg.exact_band = 100.0;  // refine every voxel
  const SignedDistanceField sdf = build_sdf(spec, occ, {inst}, cfg);
  for (std::size_t i = 0; i < spec.size(); ++i) {
    const Eigen::Vector3d p = spec.index_to_world(spec.unlinear(i));
    ASSERT_TRUE(std::isfinite(sdf.at(i)));
    EXPECT_NEAR(std::abs(sdf.at(i)), mesh_distance(*cube, p), 1e-6) << p.transpose();
  }
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST(SdfErrors, MismatchedSizesAndInvalidInput) {
  GridSpec spec = cube_grid(4, 0.01, Eigen::Vector3d::Zero());
  EXPECT_THROW(SignedDistanceField(spec, std::vector<float>(10, 0.0f)), Error);
  EXPECT_THROW(build_sdf(spec, std::vector<std::uint8_t>(3, 0), {}), Error);
  try {
    build_sdf(spec, std::vector<std::uint8_t>(3, 0), {});
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("64"), std::string::npos) << e.what();
  }
  GridSpec bad = spec;
  bad.resolution = 0.0;
  EXPECT_THROW(build_sdf(bad, std::vector<std::uint8_t>(bad.size(), 0), {}), Error);
  bad = spec;
  bad.dims = Eigen::Vector3i(4, 0, 4);
  EXPECT_THROW(build_sdf(bad, {}, {}), Error);
  EXPECT_THROW(build_sdf_for_shapes(bad, {}), Error);

  SdfConfig cfg;
  cfg.exact_band = -1.0;
  EXPECT_THROW(build_sdf(spec, std::vector<std::uint8_t>(spec.size(), 0), {}, cfg), Error);

  std::vector<std::uint8_t> occ(spec.size(), 0);
  occ[spec.linear(Eigen::Vector3i(1, 1, 1))] = 1;
  const ShapeInstance flat{Shape::box(Eigen::Vector3d(0.01, 0.0, 0.01)), Eigen::Isometry3d::Identity()};
  EXPECT_THROW(build_sdf(spec, occ, {flat}), Error);
  auto broken = std::make_shared<TriangleMesh>();
  broken->vertices = {{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}};
  broken->faces = {{0, 1, 3}};
  EXPECT_THROW(build_sdf(spec, occ, {ShapeInstance{Shape::from_mesh(broken), Eigen::Isometry3d::Identity()}}), Error);

  const SignedDistanceField none;
  EXPECT_THROW(none.distance(Eigen::Vector3d::Zero()), Error);
}

}  // namespace
}  // namespace pliant::core

// A solid that touches the grid boundary: the boundary face is a real surface, so depths there are
// half a voxel (exact after the FCL refinement), not the distance to the far side of the solid.
TEST(SdfGridBoundary, SolidTouchingTheGridBoundaryHasShallowDepthThere) {
  using namespace pliant::core;
  GridSpec spec;
  spec.resolution = 0.01;
  spec.dims = Eigen::Vector3i(10, 10, 10);
  ShapeInstance slab{Shape::box(Eigen::Vector3d(0.1, 0.1, 0.04)), Eigen::Isometry3d::Identity()};
  slab.pose.translation() = Eigen::Vector3d(0.05, 0.05, 0.02);  // z in [0, 0.04]: touches z = 0
  const SignedDistanceField sdf = build_sdf_for_shapes(spec, {slab});
  // centre column: voxel centres at z = 0.005, 0.015, 0.025, 0.035; depth = min(z, 0.04 - z) and
  // min over the x/y faces (0.045 from the centre column)
  EXPECT_NEAR(sdf.at(spec.linear({4, 4, 0})), -0.005, 1e-6);
  EXPECT_NEAR(sdf.at(spec.linear({4, 4, 1})), -0.015, 1e-6);
  EXPECT_NEAR(sdf.at(spec.linear({4, 4, 3})), -0.005, 1e-6);
  EXPECT_NEAR(sdf.at(spec.linear({0, 4, 1})), -0.005, 1e-6);  // also touches x = 0
}
