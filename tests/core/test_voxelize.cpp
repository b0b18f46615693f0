// test_voxelize.cpp — solid voxelization of primitives (against analytic counts and per-voxel
// references), of meshes (cube mesh == box primitive, closed vs holey sphere), the winding-number
// inside test, the speed of the mesh voxelizer, and voxelize_body (rigid-body points and cores).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "../support/uv_sphere.h"
#include "pliant/core/error.h"
#include "pliant/core/mesh_io.h"
#include "pliant/core/voxelize.h"

namespace {

using pliant::core::BodyPoints;
using pliant::core::Error;
using pliant::core::GridSpec;
using pliant::core::load_mesh;
using pliant::core::MeshLoadOptions;
using pliant::core::point_inside;
using pliant::core::Shape;
using pliant::core::ShapeInstance;
using pliant::core::TriangleMesh;
using pliant::core::voxelize_body;
using pliant::core::voxelize_solid;
using pliant::core::VoxelizeConfig;
using Mask = std::vector<std::uint8_t>;

std::string data_path(const std::string& name) { return std::string(PLIANT_TEST_DATA) + "/meshes/" + name; }

GridSpec make_grid(double origin, double resolution, int n) {
  GridSpec g;
  g.origin = Eigen::Vector3d::Constant(origin);
  g.resolution = resolution;
  g.dims = Eigen::Vector3i::Constant(n);
  return g;
}

Eigen::Isometry3d make_pose(const Eigen::Vector3d& t, double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(t);
  pose.rotate(Eigen::AngleAxisd(angle, axis.normalized()));
  return pose;
}

std::size_t count(const Mask& m) {
  std::size_t n = 0;
  for (std::uint8_t v : m) n += v != 0;
  return n;
}

std::size_t differences(const Mask& a, const Mask& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += (a[i] != 0) != (b[i] != 0);
  return n;
}

/// Reference mask: an independently written inside test at every voxel centre of the grid.
Mask reference_mask(const GridSpec& g, const std::function<bool(const Eigen::Vector3d&)>& inside) {
  Mask m(g.size(), 0);
  for (std::size_t i = 0; i < g.size(); ++i) m[i] = inside(g.index_to_world(g.unlinear(i))) ? 1 : 0;
  return m;
}

std::shared_ptr<const TriangleMesh> cube_mesh(double edge) {
  MeshLoadOptions opt;
  opt.scale = edge;
  return load_mesh(data_path("cube.obj"), opt);
}

double mesh_volume(const TriangleMesh& m) {
  double v = 0.0;
  for (const Eigen::Vector3i& f : m.faces)
    v += m.vertices[std::size_t(f[0])].dot(m.vertices[std::size_t(f[1])].cross(m.vertices[std::size_t(f[2])]));
  return v / 6.0;
}

template <typename F>
void expect_error_containing(F&& f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no Error thrown (expected \"" << text << "\")";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

}  // namespace

// --- primitives ----------------------------------------------------------------------------------

TEST(VoxelizePrimitive, AxisAlignedBoxOnVoxelFacesIsExact) {
  const GridSpec g = make_grid(-0.096, 0.008, 24);
  ShapeInstance box{Shape::box(Eigen::Vector3d(0.08, 0.048, 0.024)), Eigen::Isometry3d::Identity()};
  box.pose.translate(Eigen::Vector3d(0.008, -0.016, 0.028));  // faces on voxel faces
  const Mask m = voxelize_solid(box, g);
  ASSERT_EQ(m.size(), g.size());
  EXPECT_EQ(count(m), 10u * 6u * 3u);
  // x in [-0.032, 0.048) -> i 8..17, y in [-0.040, 0.008) -> j 7..12, z in [0.016, 0.040) -> k 14..16
  for (std::size_t idx = 0; idx < m.size(); ++idx) {
    const Eigen::Vector3i ijk = g.unlinear(idx);
    const bool expected =
        ijk.x() >= 8 && ijk.x() <= 17 && ijk.y() >= 7 && ijk.y() <= 12 && ijk.z() >= 14 && ijk.z() <= 16;
    ASSERT_EQ(m[idx] != 0, expected) << ijk.transpose();
  }
}

TEST(VoxelizePrimitive, RotatedTranslatedBoxMatchesAnalytic) {
  const GridSpec g = make_grid(-0.1, 0.004, 50);
  const Eigen::Vector3d size(0.1, 0.06, 0.04);
  const ShapeInstance box{Shape::box(size),
                          make_pose(Eigen::Vector3d(0.011, -0.007, 0.013), 0.5, Eigen::Vector3d(1, 2, 3))};
  const Eigen::Matrix3d rt = box.pose.rotation().transpose();
  const Eigen::Vector3d t = box.pose.translation();
  const Mask ref = reference_mask(g, [&](const Eigen::Vector3d& c) {
    const Eigen::Vector3d q = rt * (c - t);
    return std::abs(q.x()) <= size.x() / 2 && std::abs(q.y()) <= size.y() / 2 && std::abs(q.z()) <= size.z() / 2;
  });
  const Mask m = voxelize_solid(box, g);
  EXPECT_EQ(differences(m, ref), 0u);
  const double voxel_volume = std::pow(g.resolution, 3);
  EXPECT_NEAR(double(count(m)) * voxel_volume, size.prod(), 0.03 * size.prod());
  // More rays change nothing for primitives.
  VoxelizeConfig cfg;
  cfg.rays_per_axis = 3;
  EXPECT_EQ(differences(voxelize_solid(box, g, cfg), m), 0u);
}

TEST(VoxelizePrimitive, SphereMatchesAnalytic) {
  const GridSpec g = make_grid(-0.08, 0.004, 40);
  const double r = 0.05;
  const Eigen::Vector3d c0(0.013, -0.007, 0.021);
  const ShapeInstance sphere{Shape::sphere(r), make_pose(c0, 1.0, Eigen::Vector3d(0, 1, 1))};
  const Mask ref = reference_mask(g, [&](const Eigen::Vector3d& c) { return (c - c0).norm() <= r; });
  const Mask m = voxelize_solid(sphere, g);
  EXPECT_EQ(differences(m, ref), 0u);
  const double ball = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(double(count(m)) * std::pow(g.resolution, 3), ball, 0.02 * ball);
}

TEST(VoxelizePrimitive, RotatedCylinderMatchesAnalytic) {
  const GridSpec g = make_grid(-0.1, 0.004, 50);
  const double r = 0.03, h = 0.1;
  Eigen::Isometry3d pose = make_pose(Eigen::Vector3d(-0.009, 0.017, 0.004), 0.3, Eigen::Vector3d::UnitZ());
  pose.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));  // axis now ~ along y
  const ShapeInstance cyl{Shape::cylinder(r, h), pose};
  const Eigen::Vector3d axis = pose.rotation().col(2);
  const Mask ref = reference_mask(g, [&](const Eigen::Vector3d& c) {
    const Eigen::Vector3d d = c - pose.translation();
    const double along = d.dot(axis);
    return std::abs(along) <= h / 2 && (d - along * axis).norm() <= r;
  });
  const Mask m = voxelize_solid(cyl, g);
  EXPECT_EQ(differences(m, ref), 0u);
  const double vol = M_PI * r * r * h;
  EXPECT_NEAR(double(count(m)) * std::pow(g.resolution, 3), vol, 0.03 * vol);
  // The cylinder axis is along world y (rotated 0.3 rad about z): its y extent is 0.1 * cos(0.3) + ...
  const Eigen::AlignedBox3d wb = cyl.world_bounds();
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m[i]) {
      EXPECT_TRUE(wb.contains(g.index_to_world(g.unlinear(i))));
    }
  }
}

TEST(VoxelizePrimitive, ShapePartlyOrFullyOutsideTheGrid) {
  const GridSpec g = make_grid(0.0, 0.004, 30);
  const double r = 0.05;
  const ShapeInstance corner{Shape::sphere(r), Eigen::Isometry3d::Identity()};  // centred on the grid's min corner
  const Mask m = voxelize_solid(corner, g);
  const Mask ref = reference_mask(g, [&](const Eigen::Vector3d& c) { return c.norm() <= r; });
  EXPECT_EQ(differences(m, ref), 0u);
  EXPECT_GT(count(m), 0u);
  ShapeInstance away{Shape::box(Eigen::Vector3d::Constant(0.05)), Eigen::Isometry3d::Identity()};
  away.pose.translate(Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(count(voxelize_solid(away, g)), 0u);
}

TEST(VoxelizePrimitive, BoundaryCentresAreInside) {
  // A box whose faces pass exactly through voxel centres: the closed-set rule keeps them.
  const GridSpec g = make_grid(-0.04, 0.008, 10);  // centres at -0.036, -0.028, ... 0.036
  const ShapeInstance box{Shape::box(Eigen::Vector3d(0.016, 0.016, 0.016)), Eigen::Isometry3d::Identity()};
  // faces at +-0.008 lie between centres: 2 x 2 x 2 centres (+-0.004) inside
  EXPECT_EQ(count(voxelize_solid(box, g)), 8u);
  ShapeInstance shifted = box;
  shifted.pose.translate(Eigen::Vector3d(0.004, 0.004, 0.004));  // faces at -0.004 and 0.012, on centres
  EXPECT_EQ(count(voxelize_solid(shifted, g)), 27u);
  EXPECT_TRUE(point_inside(shifted, Eigen::Vector3d(-0.004, 0.012, 0.0)));
  EXPECT_FALSE(point_inside(shifted, Eigen::Vector3d(-0.0041, 0.0, 0.0)));
}

TEST(VoxelizePrimitive, InvalidConfigThrows) {
  const GridSpec g = make_grid(0.0, 0.01, 4);
  const ShapeInstance s{Shape::sphere(0.01), Eigen::Isometry3d::Identity()};
  VoxelizeConfig cfg;
  cfg.rays_per_axis = 0;
  expect_error_containing([&] { voxelize_solid(s, g, cfg); }, "rays_per_axis");
  GridSpec bad = g;
  bad.resolution = 0.0;
  expect_error_containing([&] { voxelize_solid(s, bad); }, "resolution");
  const ShapeInstance no_mesh{Shape::from_mesh(nullptr), Eigen::Isometry3d::Identity()};
  expect_error_containing([&] { voxelize_solid(no_mesh, g); }, "no triangle mesh");
}

// --- meshes --------------------------------------------------------------------------------------

TEST(VoxelizeMesh, CubeMeshEqualsBoxPrimitive) {
  const GridSpec g = make_grid(-0.1, 0.004, 50);
  const auto mesh = cube_mesh(0.08);
  const std::vector<Eigen::Isometry3d> poses = {
      Eigen::Isometry3d::Identity(),                                                     // faces on voxel faces
      make_pose(Eigen::Vector3d(0.001, -0.003, 0.0025), 0.0, Eigen::Vector3d::UnitZ()),  // faces between centres
      make_pose(Eigen::Vector3d(0.0031, -0.0127, 0.0059), 0.7, Eigen::Vector3d(1, -2, 0.5)),
      make_pose(Eigen::Vector3d(-0.01, 0.005, 0.0), M_PI / 4, Eigen::Vector3d::UnitZ()),
  };
  for (std::size_t p = 0; p < poses.size(); ++p) {
    const ShapeInstance from_mesh{Shape::from_mesh(mesh), poses[p]};
    const ShapeInstance box{Shape::box(Eigen::Vector3d::Constant(0.08)), poses[p]};
    const Mask ref = voxelize_solid(box, g);
    for (int rays : {1, 3}) {
      VoxelizeConfig cfg;
      cfg.rays_per_axis = rays;
      const Mask m = voxelize_solid(from_mesh, g, cfg);
      EXPECT_EQ(differences(m, ref), 0u) << "pose " << p << ", rays " << rays;
      EXPECT_GT(count(m), 0u);
    }
  }
  // Pose 0 is aligned with the voxels: exactly 20^3 voxels.
  EXPECT_EQ(count(voxelize_solid(ShapeInstance{Shape::from_mesh(mesh), poses[0]}, g)), 8000u);
}

TEST(VoxelizeMesh, EveryCubeFormatGivesTheSameVoxels) {
  const GridSpec g = make_grid(-0.8, 0.05, 32);
  const Mask ref = voxelize_solid(ShapeInstance{Shape::box(Eigen::Vector3d::Ones()), Eigen::Isometry3d::Identity()}, g);
  for (const char* name : {"cube.obj", "cube_ascii.stl", "cube_binary.stl", "cube.ply", "cube.off"}) {
    const Mask m =
        voxelize_solid(ShapeInstance{Shape::from_mesh(load_mesh(data_path(name))), Eigen::Isometry3d::Identity()}, g);
    EXPECT_EQ(differences(m, ref), 0u) << name;
  }
  EXPECT_EQ(count(ref), 20u * 20u * 20u);
}

TEST(VoxelizeMesh, ClosedSphereMeshMatchesAnalyticSphere) {
  const GridSpec g = make_grid(-0.08, 0.004, 40);
  const Eigen::Isometry3d pose = make_pose(Eigen::Vector3d(0.0051, -0.0033, 0.0017), 0.4, Eigen::Vector3d(1, 1, 0));
  const ShapeInstance s{Shape::from_mesh(load_mesh(data_path("sphere.obj"))), pose};
  const Mask m = voxelize_solid(s, g);
  // Exactly the voxel centres inside the polyhedron (winding number of the closed mesh).
  const Mask polyhedron = reference_mask(g, [&](const Eigen::Vector3d& c) { return point_inside(s, c); });
  EXPECT_EQ(differences(m, polyhedron), 0u);
  // The inscribed 798-triangle polyhedron lies up to 0.6 mm inside the sphere: only voxels in that
  // shell may differ from the analytic sphere.
  const Mask analytic = voxelize_solid(ShapeInstance{Shape::sphere(0.05), pose}, g);
  const std::size_t diff = differences(m, analytic);
  EXPECT_GT(1.0 - double(diff) / double(g.size()), 0.99) << diff;
  EXPECT_LT(double(diff), 0.03 * double(count(analytic))) << diff;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m[i] == analytic[i]) continue;
    const double d = (g.index_to_world(g.unlinear(i)) - pose.translation()).norm();
    EXPECT_GT(d, 0.05 - 0.0007) << "mismatch away from the surface";
    EXPECT_LE(d, 0.05);
  }
}

TEST(VoxelizeMesh, HoleySphereVoxelizesLikeTheClosedOne) {
  const GridSpec g = make_grid(-0.08, 0.004, 40);
  const auto closed = load_mesh(data_path("sphere.obj"));
  const auto holey = load_mesh(data_path("sphere_holey.obj"));
  for (const Eigen::Isometry3d& pose :
       {Eigen::Isometry3d(Eigen::Isometry3d::Identity()),
        make_pose(Eigen::Vector3d(0.0051, -0.0033, 0.0017), 0.4, Eigen::Vector3d(1, 1, 0))}) {
    const Mask analytic = voxelize_solid(ShapeInstance{Shape::sphere(0.05), pose}, g);
    for (int rays : {1, 3}) {
      VoxelizeConfig cfg;
      cfg.rays_per_axis = rays;
      const Mask mc = voxelize_solid(ShapeInstance{Shape::from_mesh(closed), pose}, g, cfg);
      const Mask mh = voxelize_solid(ShapeInstance{Shape::from_mesh(holey), pose}, g, cfg);
      const std::size_t n = count(analytic);
      // A voxel is lost only if two of its three axis rays go through the ~15 x 16 mm hole.
      EXPECT_LE(differences(mh, mc), 2u) << "rays " << rays;
      EXPECT_GT(1.0 - double(differences(mh, analytic)) / double(n), 0.97) << "rays " << rays;
      EXPECT_NEAR(double(count(mh)), double(count(mc)), 2.0);
    }
  }
}

TEST(VoxelizeMesh, SphereWithOpenPolarCapStillFills) {
  // Remove the whole north fan (21 triangles, a 16 mm wide opening): every z ray through it is
  // broken, the x and y rays still decide.
  const GridSpec g = make_grid(-0.08, 0.004, 40);
  const auto closed = pliant::test::uv_sphere(0.05, 21, 20);
  auto open = std::make_shared<TriangleMesh>(*closed);
  open->faces.erase(open->faces.begin(), open->faces.begin() + 21);
  const Eigen::Isometry3d pose = make_pose(Eigen::Vector3d(0.0021, 0.0013, -0.0017), 0.2, Eigen::Vector3d(1, 0, 1));
  const Mask mc = voxelize_solid(ShapeInstance{Shape::from_mesh(closed), pose}, g);
  const Mask mo = voxelize_solid(ShapeInstance{Shape::from_mesh(open), pose}, g);
  EXPECT_LE(differences(mo, mc), 3u) << count(mc);
  EXPECT_GT(count(mc), 7500u);
}

TEST(VoxelizeMesh, OpenSheetFinishesQuickly) {
  // A lone wavy sheet has no inside: most rays are broken and many voxels undecided. The voxelizer
  // must not fall into O(voxels x triangles) winding-number work.
  auto sheet = std::make_shared<TriangleMesh>();
  const int nx = 101, ny = 51;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = -0.38 + 0.76 * i / (nx - 1), y = -0.38 + 0.76 * j / (ny - 1);
      sheet->vertices.emplace_back(x, y, 0.1 * std::sin(20 * x) * std::cos(15 * y));
    }
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = i + nx * j, b = a + 1, c = a + nx + 1, d = a + nx;
      sheet->faces.emplace_back(a, b, c);
      sheet->faces.emplace_back(a, c, d);
    }
  ASSERT_EQ(sheet->faces.size(), 10000u);
  const GridSpec g = make_grid(-0.4, 0.008, 100);
  const Mask m = voxelize_solid(ShapeInstance{Shape::from_mesh(sheet), Eigen::Isometry3d::Identity()}, g);
  ASSERT_EQ(m.size(), g.size());
  // Whatever parity makes of the sheet's folds, nothing is filled outside the sheet's bounds.
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m[i]) {
      ASSERT_LE(std::abs(g.index_to_world(g.unlinear(i)).z()), 0.1);
    }
  }
}

TEST(VoxelizeMesh, MeshPartlyOutsideTheGridIsClipped) {
  const GridSpec g = make_grid(0.0, 0.004, 30);
  const auto mesh = cube_mesh(0.08);
  const ShapeInstance from_mesh{Shape::from_mesh(mesh), Eigen::Isometry3d::Identity()};
  const ShapeInstance box{Shape::box(Eigen::Vector3d::Constant(0.08)), Eigen::Isometry3d::Identity()};
  const Mask m = voxelize_solid(from_mesh, g);
  EXPECT_EQ(differences(m, voxelize_solid(box, g)), 0u);
  EXPECT_EQ(count(m), 10u * 10u * 10u);  // the octant x, y, z in [0, 0.04)
}

TEST(VoxelizeMesh, PointInsideWindingNumber) {
  const auto closed = load_mesh(data_path("sphere.obj"));
  const auto holey = load_mesh(data_path("sphere_holey.obj"));
  const Eigen::Isometry3d pose = make_pose(Eigen::Vector3d(0.3, -0.2, 0.1), 1.1, Eigen::Vector3d(0, 1, 2));
  std::vector<Eigen::Vector3d> dirs;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) dirs.push_back(Eigen::Vector3d(x, y, z).normalized());
  dirs.push_back(Eigen::Vector3d(1.0, 0.14, 0.0).normalized());  // straight at the hole
  for (const auto& mesh : {closed, holey}) {
    const ShapeInstance s{Shape::from_mesh(mesh), pose};
    EXPECT_TRUE(point_inside(s, pose * Eigen::Vector3d::Zero()));
    for (const Eigen::Vector3d& d : dirs) {
      EXPECT_TRUE(point_inside(s, pose * (0.6 * 0.05 * d))) << d.transpose();
      EXPECT_FALSE(point_inside(s, pose * (1.4 * 0.05 * d))) << d.transpose();
      EXPECT_FALSE(point_inside(s, pose * (3.0 * 0.05 * d))) << d.transpose();
    }
  }
  // Just inside / outside a face of the cube mesh, and orientation does not matter.
  const auto cube = cube_mesh(0.08);
  const ShapeInstance c{Shape::from_mesh(cube), Eigen::Isometry3d::Identity()};
  EXPECT_TRUE(point_inside(c, Eigen::Vector3d(0.0399, 0.03, -0.03)));
  EXPECT_FALSE(point_inside(c, Eigen::Vector3d(0.0401, 0.03, -0.03)));
  auto flipped = std::make_shared<TriangleMesh>(*cube);
  for (Eigen::Vector3i& f : flipped->faces) std::swap(f[1], f[2]);
  EXPECT_TRUE(
      point_inside(ShapeInstance{Shape::from_mesh(flipped), Eigen::Isometry3d::Identity()}, Eigen::Vector3d::Zero()));
}

TEST(VoxelizeMesh, PointInsideAgreesWithVoxelizer) {
  const GridSpec g = make_grid(-0.08, 0.008, 20);
  const ShapeInstance s{Shape::from_mesh(load_mesh(data_path("sphere_holey.obj"))),
                        make_pose(Eigen::Vector3d(0.004, 0.0, -0.003), 0.2, Eigen::Vector3d::UnitY())};
  const Mask m = voxelize_solid(s, g);
  std::size_t disagree = 0;
  for (std::size_t i = 0; i < m.size(); ++i)
    disagree += (m[i] != 0) != point_inside(s, g.index_to_world(g.unlinear(i)));
  EXPECT_LE(disagree, 2u);
}

// Timing of this case lives in tests/bench/bench_voxelize.cpp; here only the result is checked.
TEST(VoxelizeMesh, TenThousandTrianglesOnAHundredCubedGridIsAccurate) {
  const auto mesh = pliant::test::uv_sphere(0.35, 71, 71);  // 9 940 triangles
  ASSERT_GE(mesh->faces.size(), 9900u);
  const GridSpec g = make_grid(-0.4, 0.008, 100);
  const ShapeInstance s{Shape::from_mesh(mesh),
                        make_pose(Eigen::Vector3d(0.0013, -0.0021, 0.0007), 0.3, Eigen::Vector3d(1, 2, 3))};
  for (int rays : {1, 3}) {
    VoxelizeConfig cfg;
    cfg.rays_per_axis = rays;
    const Mask m = voxelize_solid(s, g, cfg);
    const double v = mesh_volume(*mesh);
    EXPECT_NEAR(double(count(m)) * std::pow(g.resolution, 3), v, 0.01 * v);
  }
}

// --- voxelize_body -------------------------------------------------------------------------------

TEST(VoxelizeBody, Cube80mmAt8mmGivesAThousandOrderedPoints) {
  const double res = 0.008;
  const BodyPoints b = voxelize_body(Shape::box(Eigen::Vector3d::Constant(0.08)), res);
  ASSERT_EQ(b.points.size(), 1000u);
  ASSERT_EQ(b.lattice.size(), 1000u);
  EXPECT_EQ(b.lattice.front(), Eigen::Vector3i(-5, -5, -5));
  EXPECT_EQ(b.lattice.back(), Eigen::Vector3i(4, 4, 4));
  EXPECT_EQ(b.lattice[1], Eigen::Vector3i(-4, -5, -5));    // x fastest
  EXPECT_EQ(b.lattice[10], Eigen::Vector3i(-5, -4, -5));   // then y
  EXPECT_EQ(b.lattice[100], Eigen::Vector3i(-5, -5, -4));  // then z
  EXPECT_NEAR(b.points.front().x(), -0.036, 1e-15);
  EXPECT_NEAR(b.points.back().z(), 0.036, 1e-15);
  for (std::size_t i = 0; i < b.points.size(); ++i) {
    const Eigen::Vector3i& k = b.lattice[i];
    for (int a = 0; a < 3; ++a) {
      EXPECT_DOUBLE_EQ(b.points[i][a], (k[a] + 0.5) * res);
      EXPECT_GE(k[a], -5);
      EXPECT_LE(k[a], 4);
    }
    if (i > 0) {
      const Eigen::Vector3i& p = b.lattice[i - 1];
      const bool ordered = p.z() < k.z() || (p.z() == k.z() && (p.y() < k.y() || (p.y() == k.y() && p.x() < k.x())));
      EXPECT_TRUE(ordered) << i;
    }
  }
}

TEST(VoxelizeBody, RigidCore16mmCubeGivesEightPoints) {
  const BodyPoints b = voxelize_body(Shape::box(Eigen::Vector3d::Constant(0.016)), 0.008);
  ASSERT_EQ(b.points.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    const Eigen::Vector3i expected(int(i & 1) - 1, int((i >> 1) & 1) - 1, int((i >> 2) & 1) - 1);
    EXPECT_EQ(b.lattice[i], expected) << i;
    EXPECT_TRUE(b.points[i].cwiseAbs().isApprox(Eigen::Vector3d::Constant(0.004))) << b.points[i].transpose();
  }
}

TEST(VoxelizeBody, SphereAndCylinderMatchLatticeCounts) {
  const double res = 0.008;
  const double r = 0.03, h = 0.05;
  std::size_t sphere_expected = 0, cyl_expected = 0;
  for (int k = -10; k < 10; ++k)
    for (int j = -10; j < 10; ++j)
      for (int i = -10; i < 10; ++i) {
        const Eigen::Vector3d c = (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * res;
        sphere_expected += c.norm() <= r;
        cyl_expected += c.head<2>().norm() <= r && std::abs(c.z()) <= h / 2;
      }
  EXPECT_EQ(voxelize_body(Shape::sphere(r), res).points.size(), sphere_expected);
  EXPECT_EQ(voxelize_body(Shape::cylinder(r, h), res).points.size(), cyl_expected);
  EXPECT_GT(sphere_expected, 0u);
}

TEST(VoxelizeBody, MeshCubeEqualsBox) {
  const BodyPoints box = voxelize_body(Shape::box(Eigen::Vector3d::Constant(0.08)), 0.008);
  const BodyPoints mesh = voxelize_body(Shape::from_mesh(cube_mesh(0.08)), 0.008);
  ASSERT_EQ(mesh.points.size(), box.points.size());
  for (std::size_t i = 0; i < box.points.size(); ++i) EXPECT_EQ(mesh.lattice[i], box.lattice[i]);
}

TEST(VoxelizeBody, OffCentreMeshKeepsItsFrame) {
  // The glTF cube is centred at (1, 2, 3) in its own frame; the body points stay there.
  MeshLoadOptions opt;
  opt.scale = 0.016;
  const BodyPoints b = voxelize_body(Shape::from_mesh(load_mesh(data_path("cube.gltf"), opt)), 0.008);
  ASSERT_EQ(b.points.size(), 8u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : b.points) mean += p / 8.0;
  EXPECT_TRUE(mean.isApprox(Eigen::Vector3d(0.016, 0.032, 0.048), 1e-9)) << mean.transpose();
}

TEST(VoxelizeBody, Errors) {
  for (double res : {0.0, -0.008, std::numeric_limits<double>::quiet_NaN()})
    expect_error_containing([&] { voxelize_body(Shape::sphere(0.01), res); }, "resolution");
  expect_error_containing([&] { voxelize_body(Shape::sphere(0.001), 0.008); },
                          "shape has no voxel centre inside at resolution 0.008");
  expect_error_containing([&] { voxelize_body(Shape::box(Eigen::Vector3d(0.0, 0.1, 0.1)), 0.008); },
                          "no voxel centre inside");
  expect_error_containing([&] { voxelize_body(Shape::from_mesh(nullptr), 0.008); }, "no triangle mesh");
}
