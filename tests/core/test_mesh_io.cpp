// test_mesh_io.cpp — load_mesh over every supported format (bounds, faces, volume, node transforms,
// scale), its one-line errors, format_error, and the bounds of shapes and placed shapes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "pliant/core/error.h"
#include "pliant/core/mesh_io.h"
#include "pliant/core/shape.h"

namespace {

using pliant::core::Error;
using pliant::core::load_mesh;
using pliant::core::MeshLoadOptions;
using pliant::core::Shape;
using pliant::core::ShapeInstance;
using pliant::core::TriangleMesh;

std::string data_path(const std::string& name) { return std::string(PLIANT_TEST_DATA) + "/meshes/" + name; }

/// Signed volume by the divergence theorem (positive for outward counter-clockwise faces).
double volume(const TriangleMesh& m) {
  double v = 0.0;
  for (const Eigen::Vector3i& f : m.faces)
    v += m.vertices[std::size_t(f[0])].dot(m.vertices[std::size_t(f[1])].cross(m.vertices[std::size_t(f[2])]));
  return v / 6.0;
}

/// Number of edges used by exactly one face (0 for a closed mesh).
int boundary_edges(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> uses;
  for (const Eigen::Vector3i& f : m.faces)
    for (int c = 0; c < 3; ++c) {
      const int a = f[c], b = f[(c + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  int n = 0;
  for (const auto& [edge, count] : uses) n += count == 1;
  return n;
}

void expect_indices_valid(const TriangleMesh& m) {
  for (const Eigen::Vector3i& f : m.faces)
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(f[c], 0);
      EXPECT_LT(std::size_t(f[c]), m.vertices.size());
    }
}

/// A welded cube: 8 vertices, 12 triangles, the given centre and edge, outward faces.
void expect_cube(const TriangleMesh& m, const Eigen::Vector3d& centre, double edge) {
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.faces.size(), 12u);
  expect_indices_valid(m);
  const Eigen::AlignedBox3d b = m.bounds();
  const double tol = 1e-9 * std::max(1.0, centre.norm());
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(b.min()[a], centre[a] - edge / 2, tol) << "axis " << a;
    EXPECT_NEAR(b.max()[a], centre[a] + edge / 2, tol) << "axis " << a;
  }
  EXPECT_NEAR(volume(m), edge * edge * edge, 1e-9 * std::max(1.0, centre.squaredNorm()));
  EXPECT_EQ(boundary_edges(m), 0);
}

/// Expects load_mesh(path) to throw an Error whose one-line message names the path and the problem.
void expect_load_error(const std::string& path, const std::string& problem, const MeshLoadOptions& opt = {}) {
  try {
    load_mesh(path, opt);
    ADD_FAILURE() << "no Error thrown for " << path;
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(problem), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

/// Scratch directory for files the error tests write; removed afterwards.
class MeshIoFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("pliant_mesh_io_" + std::to_string(::getpid()) + "_" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& content) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  std::filesystem::path dir_;
};

/// Binary STL with the given triangles (normals zero).
std::string binary_stl(const std::vector<std::array<float, 9>>& tris, std::uint32_t claimed_count) {
  std::string s(80, ' ');
  s.replace(0, 10, "binary stl");
  auto put = [&s](const void* p, std::size_t n) { s.append(static_cast<const char*>(p), n); };
  put(&claimed_count, 4);
  for (const auto& t : tris) {
    const float normal[3] = {0.f, 0.f, 0.f};
    put(normal, sizeof normal);
    put(t.data(), 36);
    const std::uint16_t attr = 0;
    put(&attr, 2);
  }
  return s;
}

}  // namespace

TEST(MeshIo, ObjQuadsAreTriangulatedAndLinesAndPointsDropped) {
  const std::string path = data_path("cube.obj");
  const auto mesh = load_mesh(path);
  ASSERT_TRUE(mesh);
  expect_cube(*mesh, Eigen::Vector3d::Zero(), 1.0);
  EXPECT_EQ(mesh->source, path);
}

TEST(MeshIo, AsciiStlIsWelded) {
  // STL stores three corners per facet; welding must bring 36 corners down to 8 vertices.
  expect_cube(*load_mesh(data_path("cube_ascii.stl")), Eigen::Vector3d::Zero(), 1.0);
}

TEST(MeshIo, BinaryStlIsWelded) { expect_cube(*load_mesh(data_path("cube_binary.stl")), Eigen::Vector3d::Zero(), 1.0); }

TEST(MeshIo, Ply) { expect_cube(*load_mesh(data_path("cube.ply")), Eigen::Vector3d::Zero(), 1.0); }

TEST(MeshIo, OffWithQuads) { expect_cube(*load_mesh(data_path("cube.off")), Eigen::Vector3d::Zero(), 1.0); }

TEST(MeshIo, ColladaAppliesNodeTransformAndKeepsZUp) {
  // The node translates by (0.5, 0, 0); the file is Z-up and must not be rotated to Y-up.
  expect_cube(*load_mesh(data_path("cube.dae")), Eigen::Vector3d(0.5, 0.0, 0.0), 1.0);
}

TEST(MeshIo, GltfEmbeddedBufferAppliesNodeTranslation) {
  expect_cube(*load_mesh(data_path("cube.gltf")), Eigen::Vector3d(1.0, 2.0, 3.0), 1.0);
}

TEST(MeshIo, GlbAppliesNodeTranslation) {
  expect_cube(*load_mesh(data_path("cube.glb")), Eigen::Vector3d(1.0, 2.0, 3.0), 1.0);
}

TEST_F(MeshIoFiles, ExtensionIsCaseInsensitive) {
  const std::string upper = (dir_ / "CUBE.OBJ").string();
  std::filesystem::copy_file(data_path("cube.obj"), upper);
  expect_cube(*load_mesh(upper), Eigen::Vector3d::Zero(), 1.0);
}

TEST(MeshIo, ScaleIsApplied) {
  MeshLoadOptions opt;
  opt.scale = 0.08;
  expect_cube(*load_mesh(data_path("cube.obj"), opt), Eigen::Vector3d::Zero(), 0.08);
  // The scale multiplies node transforms too: the glTF translation (1,2,3) becomes millimetres.
  opt.scale = 0.001;
  expect_cube(*load_mesh(data_path("cube.gltf"), opt), Eigen::Vector3d(0.001, 0.002, 0.003), 0.001);
}

TEST(MeshIo, UvSphere) {
  const auto mesh = load_mesh(data_path("sphere.obj"));
  EXPECT_EQ(mesh->faces.size(), 798u);  // 21 slices x 20 stacks
  EXPECT_EQ(mesh->vertices.size(), 2u + 19u * 21u);
  expect_indices_valid(*mesh);
  EXPECT_EQ(boundary_edges(*mesh), 0);
  EXPECT_EQ(int(mesh->vertices.size()) - int(mesh->faces.size()) * 3 / 2 + int(mesh->faces.size()), 2);  // Euler
  for (const Eigen::Vector3d& v : mesh->vertices) EXPECT_NEAR(v.norm(), 0.05, 1e-7);
  const double ball = 4.0 / 3.0 * M_PI * 0.05 * 0.05 * 0.05;
  const double v = volume(*mesh);
  EXPECT_LT(v, ball);  // inscribed polyhedron
  EXPECT_GT(v, 0.97 * ball);
  const Eigen::AlignedBox3d b = mesh->bounds();
  EXPECT_NEAR(b.max().z(), 0.05, 1e-9);
  EXPECT_NEAR(b.min().z(), -0.05, 1e-9);
}

TEST(MeshIo, HoleySphereHasOneSmallHole) {
  const auto closed = load_mesh(data_path("sphere.obj"));
  const auto holey = load_mesh(data_path("sphere_holey.obj"));
  EXPECT_EQ(holey->faces.size(), closed->faces.size() - 4);
  EXPECT_EQ(holey->vertices.size(), closed->vertices.size());  // the hole removes no vertex
  EXPECT_EQ(boundary_edges(*holey), 6);                        // a 1 x 2 quad opening
}

TEST_F(MeshIoFiles, DegenerateTrianglesAndTheirVerticesAreDropped) {
  std::string obj;
  for (const char* v : {"-0.5 -0.5 -0.5", "0.5 -0.5 -0.5", "0.5 0.5 -0.5", "-0.5 0.5 -0.5", "-0.5 -0.5 0.5",
                        "0.5 -0.5 0.5", "0.5 0.5 0.5", "-0.5 0.5 0.5", "0 -0.5 -0.5", "3 3 3"})
    obj += std::string("v ") + v + "\n";
  obj += "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  obj += "f 1 9 2\n";    // collinear corners: zero area
  obj += "f 10 10 7\n";  // repeated vertex
  const auto mesh = load_mesh(write("degenerate.obj", obj));
  expect_cube(*mesh, Eigen::Vector3d::Zero(), 1.0);
}

TEST_F(MeshIoFiles, MissingFile) { expect_load_error((dir_ / "does_not_exist.obj").string(), "file not found"); }

TEST_F(MeshIoFiles, DirectoryIsUnreadable) {
  const std::filesystem::path d = dir_ / "folder.obj";
  std::filesystem::create_directories(d);
  expect_load_error(d.string(), "unreadable");
}

TEST(MeshIo, UnknownExtensionIsNamed) {
  const std::string path = data_path("mesh.xyz");
  expect_load_error(path, "unsupported mesh format '.xyz'");
}

TEST_F(MeshIoFiles, NoExtension) { expect_load_error(write("mesh", "v 0 0 0\n"), "no extension"); }

TEST(MeshIo, GarbageObjHasNoFaces) { expect_load_error(data_path("garbage.obj"), "mesh has no faces"); }

TEST(MeshIo, EmptyStl) { expect_load_error(data_path("empty.stl"), "file is empty"); }

TEST_F(MeshIoFiles, ObjWithOnlyLinesAndPointsHasNoFaces) {
  expect_load_error(write("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\np 1\n"), "mesh has no faces");
}

TEST_F(MeshIoFiles, AssimpFailureIncludesItsReason) {
  const std::string path = write("broken.gltf", "{ \"asset\": { \"version\": \"2.0\" }, \"meshes\": [ {");
  try {
    load_mesh(path);
    ADD_FAILURE() << "no Error thrown";
  } catch (const Error& e) {
    const std::string what = e.what();
    const std::string prefix = path + ": assimp import failed: ";
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << what;
    EXPECT_GT(what.size(), prefix.size() + 3) << "assimp's reason is missing: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST_F(MeshIoFiles, TruncatedBinaryStlFails) {
  // Claims 100 triangles but holds one.
  const std::string path = write("truncated.stl", binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}}, 100));
  expect_load_error(path, "assimp import failed");
}

TEST_F(MeshIoFiles, NonFiniteVertex) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::string path =
      write("nan.stl", binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, nan, 0, 0, 0, 0, 1}}, 2));
  expect_load_error(path, "non-finite");
  const float inf = std::numeric_limits<float>::infinity();
  const std::string path2 = write("inf.stl", binary_stl({{0, 0, 0, 1, 0, 0, 0, inf, 0}}, 1));
  expect_load_error(path2, "non-finite");
}

TEST(MeshIo, InvalidScale) {
  const std::string path = data_path("cube.obj");
  for (double s : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    MeshLoadOptions opt;
    opt.scale = s;
    expect_load_error(path, "scale must be a positive finite number", opt);
  }
}

TEST(MeshIoFormatError, JoinsNonEmptyParts) {
  using pliant::core::format_error;
  EXPECT_EQ(format_error("scene.yaml", "objects[2].size", "must be positive"),
            "scene.yaml: objects[2].size: must be positive");
  EXPECT_EQ(format_error("mesh.obj", "", "file not found"), "mesh.obj: file not found");
  EXPECT_EQ(format_error("", "grid.resolution", "must be positive"), "grid.resolution: must be positive");
  EXPECT_EQ(format_error("", "", "boom"), "boom");
  EXPECT_EQ(format_error("", "", ""), "");
}

TEST(MeshIoShape, LocalBounds) {
  const Eigen::AlignedBox3d box = Shape::box(Eigen::Vector3d(0.1, 0.2, 0.3)).local_bounds();
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3d(-0.05, -0.1, -0.15)));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3d(0.05, 0.1, 0.15)));
  const Eigen::AlignedBox3d sphere = Shape::sphere(0.2).local_bounds();
  EXPECT_TRUE(sphere.min().isApprox(Eigen::Vector3d::Constant(-0.2)));
  EXPECT_TRUE(sphere.max().isApprox(Eigen::Vector3d::Constant(0.2)));
  const Eigen::AlignedBox3d cyl = Shape::cylinder(0.1, 0.5).local_bounds();
  EXPECT_TRUE(cyl.min().isApprox(Eigen::Vector3d(-0.1, -0.1, -0.25)));
  EXPECT_TRUE(cyl.max().isApprox(Eigen::Vector3d(0.1, 0.1, 0.25)));
  const auto mesh = load_mesh(data_path("cube.gltf"));
  const Eigen::AlignedBox3d mb = Shape::from_mesh(mesh).local_bounds();
  EXPECT_TRUE(mb.min().isApprox(Eigen::Vector3d(0.5, 1.5, 2.5)));
  EXPECT_TRUE(mb.max().isApprox(Eigen::Vector3d(1.5, 2.5, 3.5)));
  EXPECT_TRUE(Shape::from_mesh(nullptr).local_bounds().isEmpty());
  EXPECT_TRUE(TriangleMesh{}.bounds().isEmpty());
}

TEST(MeshIoShape, WorldBoundsTransformCorners) {
  ShapeInstance inst{Shape::box(Eigen::Vector3d(1.0, 2.0, 3.0)), Eigen::Isometry3d::Identity()};
  inst.pose.translate(Eigen::Vector3d(10.0, 20.0, 30.0));
  inst.pose.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  Eigen::AlignedBox3d b = inst.world_bounds();
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3d(9.0, 19.5, 28.5), 1e-12));
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3d(11.0, 20.5, 31.5), 1e-12));

  ShapeInstance cube{Shape::box(Eigen::Vector3d::Ones()), Eigen::Isometry3d::Identity()};
  cube.pose.rotate(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()));
  b = cube.world_bounds();
  EXPECT_NEAR(b.max().x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(b.min().y(), -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(b.max().z(), 0.5, 1e-12);
}

TEST(MeshIoShape, KindNames) {
  using pliant::core::to_string;
  EXPECT_STREQ(to_string(Shape::Kind::Box), "box");
  EXPECT_STREQ(to_string(Shape::Kind::Sphere), "sphere");
  EXPECT_STREQ(to_string(Shape::Kind::Cylinder), "cylinder");
  EXPECT_STREQ(to_string(Shape::Kind::Mesh), "mesh");
}
