// test_cost.cpp — Eq. 1 semantics (every branch, all four hard/soft combinations) and the fast
// kernels against the double-precision reference.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "pliant/core/cost.h"

using namespace pliant::core;

namespace {

std::vector<Eigen::Vector3d> cube_points(int n, double res, double offset = 0.0) {
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        pts.emplace_back((i + 0.5 - n / 2.0) * res + offset, (j + 0.5 - n / 2.0) * res, (k + 0.5 - n / 2.0) * res);
  return pts;
}

std::shared_ptr<VoxelGrid> uniform_grid(int n, double res, float d, float s) {
  GridSpec spec;
  spec.resolution = res;
  spec.dims = Eigen::Vector3i(n, n, n);
  spec.origin = Eigen::Vector3d::Constant(-n * res / 2.0);
  auto g = std::make_shared<VoxelGrid>(spec);
  for (std::size_t i = 0; i < g->size(); ++i) g->set(i, d, s);
  return g;
}

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

}  // namespace

TEST(CostEq1, WeightsBySoftness) {
  EXPECT_DOUBLE_EQ(eq1_cost(0.5, 2.0, 0.5, 4.0), 3.0);  // equal D: mean of S
  EXPECT_DOUBLE_EQ(eq1_cost(0.0, 9.0, 0.5, 4.0), 4.0);  // rigid robot: only env counts
  EXPECT_DOUBLE_EQ(eq1_cost(0.5, 4.0, 0.0, 9.0), 4.0);  // rigid env: only robot counts
  EXPECT_DOUBLE_EQ(eq1_cost(0.75, 1.0, 0.25, 5.0), 0.75 * 1.0 + 0.25 * 5.0);
  EXPECT_TRUE(std::isnan(eq1_cost(0.0, 1.0, 0.0, 1.0)));  // both rigid: 0/0
  EXPECT_TRUE(std::isnan(eq1_cost(0.5, std::nan(""), 0.5, 1.0)));
  EXPECT_TRUE(std::isnan(eq1_cost(0.5, 1.0, 0.5, std::nan(""))));
  EXPECT_TRUE(std::isinf(eq1_cost(0.5, 1.0, 0.5, INFINITY)));
  // a rigid voxel is not deformed, so its infinite sensitivity does not matter
  EXPECT_DOUBLE_EQ(eq1_cost(0.5, 2.0, 0.0, INFINITY), 2.0);
  EXPECT_FALSE(cost_feasible(std::nan("")));
  EXPECT_FALSE(cost_feasible(INFINITY));
  EXPECT_TRUE(cost_feasible(0.0));
}

// The four hard/soft robot × environment combinations of the paper, robot fully inside the material.
struct Combo {
  float robot_d, robot_s, env_d, env_s;
  bool feasible;
  double per_point;
};
class CostCombos : public ::testing::TestWithParam<Combo> {};

TEST_P(CostCombos, CubeInsideUniformMaterial) {
  const Combo c = GetParam();
  auto env = uniform_grid(20, 0.01, c.env_d, c.env_s);
  const auto pts = cube_points(4, 0.01);
  RobotModel robot(pts, std::vector<Material>(pts.size(), Material{c.robot_d, c.robot_s}), 0.01);
  CostField field(env, robot);
  for (bool scalar : {false, true}) {
    field.set_force_scalar(scalar);
    const double cost = field.evaluate(at(0, 0, 0));
    if (c.feasible) {
      EXPECT_NEAR(cost, c.per_point * double(pts.size()), 1e-4) << "scalar=" << scalar;
    } else {
      EXPECT_TRUE(std::isnan(cost)) << "scalar=" << scalar;
    }
    EXPECT_EQ(std::isnan(field.evaluate_reference(at(0, 0, 0))), !c.feasible);
  }
}

INSTANTIATE_TEST_SUITE_P(HardSoft, CostCombos,
                         ::testing::Values(Combo{0.0f, 1.0f, 0.0f, 1.0f, false, 0.0},  // hard robot, hard env
                                           Combo{0.0f, 1.0f, 0.5f, 3.0f, true, 3.0},   // hard robot, soft env
                                           Combo{0.5f, 2.0f, 0.0f, 1.0f, true, 2.0},   // soft robot, hard env
                                           Combo{0.5f, 2.0f, 0.25f, 8.0f, true, (0.5 * 2.0 + 0.25 * 8.0) / 0.75}));

TEST(CostField, FreeSpaceCostsNothingEvenForSoftRobots) {
  auto env = uniform_grid(20, 0.01, 1.0f, 0.0f);
  const auto pts = cube_points(4, 0.01);
  RobotModel robot(pts, std::vector<Material>(pts.size(), Material{0.7, 5.0}), 0.01);
  CostField field(env, robot);
  EXPECT_EQ(field.evaluate(at(0.01, 0, 0)), 0.0);
  EXPECT_EQ(field.count_contacts(at(0.01, 0, 0)), 0u);
}

TEST(CostField, ZeroDeformabilityEmptySensitiveVoxelIsOccupied) {
  // D=1 but S>0 ("sensitive air") is occupied: a rigid robot pays nothing (weight of its S is 0,
  // env weight 1 × S)
  auto env = uniform_grid(10, 0.01, 1.0f, 2.0f);
  RobotModel robot({Eigen::Vector3d(0.005, 0.005, 0.005)}, {Material::rigid()}, 0.01);
  CostField field(env, robot);
  EXPECT_DOUBLE_EQ(field.evaluate(at(0, 0, 0)), 2.0);
}

TEST(CostField, RigidCoreInSoftShell) {
  // soft env; a soft shell with a rigid core: core points cost S_env, shell points the Eq. 1 mix
  auto env = uniform_grid(20, 0.01, 0.5f, 4.0f);
  const auto pts = cube_points(4, 0.01);
  std::vector<Material> mats;
  for (const auto& p : pts) mats.push_back(p.cwiseAbs().maxCoeff() < 0.01 ? Material::rigid() : Material{0.5, 2.0});
  RobotModel robot(pts, mats, 0.01);
  ASSERT_EQ(robot.groups().size(), 2u);
  const std::size_t core = robot.groups()[1].end - robot.groups()[1].begin;
  EXPECT_EQ(core, 8u);
  CostField field(env, robot);
  const double expected = 8 * 4.0 + 56 * 3.0;
  EXPECT_NEAR(field.evaluate(at(0, 0, 0)), expected, 1e-4);
  // same robot in a rigid env: the rigid core collides → NaN
  auto hard = uniform_grid(20, 0.01, 0.0f, 0.0f);
  CostField hard_field(hard, robot);
  EXPECT_TRUE(std::isnan(hard_field.evaluate(at(0, 0, 0))));
}

TEST(CostField, OutsidePolicies) {
  auto env = uniform_grid(10, 0.01, 1.0f, 0.0f);  // spans [-0.05, 0.05]
  const auto pts = cube_points(2, 0.01);
  std::vector<Material> mats = {Material::rigid(),  Material::rigid(),  Material::rigid(),  Material::rigid(),
                                Material{0.5, 3.0}, Material{0.5, 3.0}, Material{0.5, 3.0}, Material{0.5, 3.0}};
  RobotModel robot(pts, mats, 0.01);
  const Eigen::Isometry3d out = at(1.0, 0, 0);
  EXPECT_TRUE(std::isnan(CostField(env, robot, OutsidePolicy::Infeasible).evaluate(out)));
  EXPECT_EQ(CostField(env, robot, OutsidePolicy::Free).evaluate(out), 0.0);
  EXPECT_TRUE(std::isnan(CostField(env, robot, OutsidePolicy::Rigid).evaluate(out)));  // rigid points
  RobotModel soft(pts, std::vector<Material>(pts.size(), Material{0.5, 3.0}), 0.01);
  EXPECT_NEAR(CostField(env, soft, OutsidePolicy::Rigid).evaluate(out), 8 * 3.0, 1e-6);
  // half in, half out
  EXPECT_TRUE(std::isnan(CostField(env, soft, OutsidePolicy::Infeasible).evaluate(at(0.05, 0, 0))));
  EXPECT_NEAR(CostField(env, soft, OutsidePolicy::Rigid).evaluate(at(0.05, 0, 0)), 4 * 3.0, 1e-6);
  // NaN / huge poses never crash and count as outside
  EXPECT_TRUE(std::isnan(CostField(env, soft).evaluate(at(1e30, -1e30, std::nan("")))));
}

TEST(CostField, NanSensitivityAndInfinitePropagate) {
  auto env = uniform_grid(10, 0.01, 0.5f, 1.0f);
  env = std::const_pointer_cast<VoxelGrid>(env);
  auto g = std::make_shared<VoxelGrid>(*env);
  g->set(g->spec().linear({5, 5, 5}), 0.5f, std::nanf(""));
  g->set(g->spec().linear({2, 2, 2}), 0.5f, INFINITY);
  RobotModel robot({Eigen::Vector3d(0.005, 0.005, 0.005)}, {Material{0.5, 1.0}}, 0.01);
  CostField f(g, robot);
  EXPECT_TRUE(std::isnan(f.evaluate(at(0, 0, 0))));              // voxel (5,5,5)
  EXPECT_TRUE(std::isinf(f.evaluate(at(-0.03, -0.03, -0.03))));  // voxel (2,2,2)
  EXPECT_NEAR(f.evaluate(at(0.01, 0, 0)), 1.0, 1e-7);
}

// Random environments and random poses: AVX2 and scalar kernels are bit-identical, and agree with
// the double-precision reference wherever no point sits on a voxel boundary.
TEST(CostField, KernelsMatchReferenceOnRandomPoses) {
  std::mt19937 rng(7);
  GridSpec spec;
  spec.resolution = 0.008;
  spec.dims = Eigen::Vector3i(30, 60, 30);
  auto g = std::make_shared<VoxelGrid>(spec);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t i = 0; i < g->size(); ++i) {
    const float r = u(rng);
    if (r < 0.5f) continue;  // free
    g->set(i, r < 0.55f ? 0.0f : u(rng), u(rng) * 10.0f);
  }
  const auto pts = cube_points(10, 0.008);
  for (float robot_d : {0.0f, 0.5f}) {
    std::vector<Material> mats;
    for (const auto& p : pts)
      mats.push_back(p.cwiseAbs().maxCoeff() < 0.008 ? Material::rigid() : Material{robot_d, 2.0});
    RobotModel robot(pts, mats, 0.008);
    CostField fast(g, robot), slow(g, robot);
    slow.set_force_scalar(true);
    int compared = 0, feasible = 0;
    for (int trial = 0; trial < 400; ++trial) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.linear() = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
      pose.translation() = Eigen::Vector3d(0.02 + 0.2 * u(rng), 0.02 + 0.44 * u(rng), 0.02 + 0.2 * u(rng));
      const double a = fast.evaluate(pose), b = slow.evaluate(pose);
      if (std::isnan(a) || std::isnan(b)) {
        EXPECT_TRUE(std::isnan(a) && std::isnan(b));
      } else {
        EXPECT_EQ(a, b);
      }
      // float (kernel) and double (reference) may put a point that lies within float rounding of a
      // voxel face into different voxels; such points may differ by at most the largest per-point cost
      int near_boundary = 0;
      for (const auto& p : pts) {
        const Eigen::Vector3d gc = spec.world_to_grid(pose * p);
        bool near = false;
        for (int k = 0; k < 3; ++k) near |= std::abs(gc[k] - std::round(gc[k])) < 2e-5;
        near_boundary += near;
      }
      const double r = fast.evaluate_reference(pose);
      if (near_boundary == 0) {
        ++compared;
        if (std::isnan(r)) {
          EXPECT_TRUE(std::isnan(a));
        } else {
          ++feasible;
          EXPECT_NEAR(a, r, 1e-5 * std::max(1.0, std::abs(r)));
        }
      } else if (!std::isnan(r) && !std::isnan(a)) {
        EXPECT_LE(std::abs(a - r), 10.0 * near_boundary + 1e-5 * std::abs(r));
      }
    }
    EXPECT_GT(compared, 300);
    if (robot_d > 0) {
      EXPECT_GT(feasible, 0);
    }
  }
}
