// test_sampling.cpp — Eq. 2 gradient (against finite differences of a smooth test cost, and as a
// descent direction of the real cost), virtual padding at the chasm entrance, and the 6-DOF
// planners on the wall scenario: feasibility, reproducibility, statuses, smoothing.
#include <gtest/gtest.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>

#include <cmath>
#include <random>

#include "../../planners/src/trrt.h"
#include "pliant/core/error.h"
#include "pliant/core/gradient.h"
#include "pliant/core/trajectory.h"
#include "pliant/planners/register.h"

using namespace pliant;
using namespace pliant::core;

namespace {

double phi(const Eigen::Vector3d& x) {
  return std::sin(3 * x.x()) * std::cos(2 * x.y()) + x.z() * x.z() + x.x() * x.y();
}
Eigen::Vector3d grad_phi(const Eigen::Vector3d& x) {
  return {3 * std::cos(3 * x.x()) * std::cos(2 * x.y()) + x.y(), -2 * std::sin(3 * x.x()) * std::sin(2 * x.y()) + x.x(),
          2 * x.z()};
}

std::unique_ptr<World> wall(bool padding) {
  ScenarioConfig cfg = load_scenario(std::string(PLIANT_SOURCE_ROOT) + "/configs/wall_6dof.yaml");
  if (padding)
    for (auto& o : cfg.environment) o.padding = Padding{0.024, 0.5, 1.0};
  return build_world(cfg);
}

/// The scenario's own query on a built wall world.
PlanRequest wall_request(const World& w) {
  PlanRequest req;
  req.world = &w;
  req.start = w.config.start;
  req.goal = w.config.goal;
  return req;
}

Pose at(double x, double y, double z) {
  Pose p;
  p.position = Eigen::Vector3d(x, y, z);
  return p;
}

}  // namespace

TEST(Eq2Gradient, TransposeJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  std::vector<Eigen::Vector3d> body;
  std::vector<double> weights;
  for (int i = 0; i < 40; ++i) {
    body.emplace_back(u(rng), u(rng), u(rng));
    weights.push_back(1.0 + 10 * std::abs(u(rng)));
  }
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 10;
    const auto f = [&](const Eigen::Isometry3d& p) {
      double s = 0;
      for (std::size_t i = 0; i < body.size(); ++i) s += weights[i] * phi(p * body[i]);
      return s;
    };
    std::vector<Eigen::Vector3d> offsets, forces;
    for (std::size_t i = 0; i < body.size(); ++i) {
      const Eigen::Vector3d x = pose * body[i];
      offsets.push_back(x - pose.translation());
      forces.push_back(weights[i] * grad_phi(x));
    }
    const Wrench g = transpose_jacobian(offsets, forces);
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(k) * h;
      const double dv =
          (f(apply_twist(pose, e, Eigen::Vector3d::Zero())) - f(apply_twist(pose, -e, Eigen::Vector3d::Zero()))) /
          (2 * h);
      const double dw =
          (f(apply_twist(pose, Eigen::Vector3d::Zero(), e)) - f(apply_twist(pose, Eigen::Vector3d::Zero(), -e))) /
          (2 * h);
      EXPECT_NEAR(g.force[k], dv, 1e-5 * std::max(1.0, std::abs(dv)));
      EXPECT_NEAR(g.torque[k], dw, 1e-5 * std::max(1.0, std::abs(dw)));
    }
  }
}

TEST(Eq2Gradient, IsADescentDirectionOfTheDeformationCost) {
  auto w = wall(false);
  // the soft cube half into the wall next to the large hole, slightly rotated
  Pose p = at(0.26, 0.17, 0.19);
  p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Isometry3d pose = p.isometry();
  const double c0 = w->cost.evaluate(pose);
  ASSERT_TRUE(std::isfinite(c0));
  ASSERT_GT(c0, 0.0);
  std::size_t contacts = 0;
  const Wrench g = eq2_gradient(*w, pose, &contacts);
  EXPECT_GT(contacts, 0u);
  ASSERT_FALSE(g.is_zero());
  const double r = w->robot.radius();
  const double norm = std::sqrt(g.force.squaredNorm() + (g.torque / r).squaredNorm());
  const double step = 0.008;
  const double c1 = w->cost.evaluate(apply_twist(pose, step * g.force / norm, step * g.torque / (r * r) / norm));
  EXPECT_LT(c1, c0);
  EXPECT_LT(g.force.y(), 0.0);  // out of the wall, back towards the start side
}

TEST(Eq2Gradient, PaddingTurnsAZeroGradientAtTheChasmEntranceIntoAUsefulOne) {
  // just in front of the large hole, 8 mm from the wall, offset sideways from the hole's centre
  const Eigen::Isometry3d pose = at(0.264, 0.144, 0.196).isometry();
  auto bare = wall(false);
  std::size_t contacts = 1;
  EXPECT_TRUE(eq2_gradient(*bare, pose, &contacts).is_zero());
  EXPECT_EQ(contacts, 0u);
  EXPECT_EQ(bare->cost.evaluate(pose), 0.0);
  auto padded = wall(true);
  const double c0 = padded->cost.evaluate(pose);
  EXPECT_GT(c0, 0.0);
  const Wrench g = eq2_gradient(*padded, pose, &contacts);
  EXPECT_GT(contacts, 0u);
  ASSERT_FALSE(g.is_zero());
  const double r = padded->robot.radius();
  const double norm = std::sqrt(g.force.squaredNorm() + (g.torque / r).squaredNorm());
  const double c1 = padded->cost.evaluate(apply_twist(pose, 0.008 * g.force / norm, 0.008 * g.torque / (r * r) / norm));
  EXPECT_LT(c1, c0);
}

class SamplingPlanners : public ::testing::TestWithParam<std::string> {};

TEST_P(SamplingPlanners, SolveTheWallFeasiblyAndReproducibly) {
  planners::register_builtin_planners();
  auto w = wall(false);
  PlanRequest req = wall_request(*w);
  req.seed = 3;
  req.time_limit = 60;
  const PlanResult a = create_planner(GetParam())->solve(req);
  ASSERT_EQ(a.status, PlanStatus::Solved) << a.message;
  ASSERT_GE(a.waypoints.size(), 2u);
  EXPECT_LT((a.waypoints.front().pose.position - req.start.position).norm(), 1e-9);
  EXPECT_LT((a.waypoints.back().pose.position - req.goal.position).norm(), 1e-9);
  const double r = std::max(w->robot.radius(), w->grid->spec().resolution);
  bool through_wall = false;
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
    const auto& wp = a.waypoints[i];
    EXPECT_TRUE(std::isfinite(wp.cost));
    EXPECT_DOUBLE_EQ(wp.cost, w->cost.evaluate(wp.pose.isometry()));
    through_wall |= wp.cost > 0;  // the cube is bigger than both holes
    if (i) {
      const auto& pv = a.waypoints[i - 1].pose;
      const double d =
          (wp.pose.position - pv.position).norm() + r * wp.pose.orientation.angularDistance(pv.orientation);
      EXPECT_LE(d, 0.5 * w->grid->spec().resolution + 1e-9);
    }
  }
  EXPECT_TRUE(through_wall);
  EXPECT_GT(a.stats.at("cost_integral"), 0.0);
  // same seed, same trajectory
  const PlanResult b = create_planner(GetParam())->solve(req);
  ASSERT_EQ(b.status, PlanStatus::Solved);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
    EXPECT_EQ(a.waypoints[i].pose.position, b.waypoints[i].pose.position);
    EXPECT_EQ(a.waypoints[i].pose.orientation.coeffs(), b.waypoints[i].pose.orientation.coeffs());
  }
  // another seed explores differently
  req.seed = 4;
  const PlanResult c = create_planner(GetParam())->solve(req);
  ASSERT_EQ(c.status, PlanStatus::Solved);
  EXPECT_TRUE(c.waypoints.size() != a.waypoints.size() ||
              c.waypoints[c.waypoints.size() / 2].pose.position != a.waypoints[a.waypoints.size() / 2].pose.position);
}

TEST_P(SamplingPlanners, SmoothingNeverRaisesTheCostIntegral) {
  planners::register_builtin_planners();
  auto w = wall(false);
  PlanRequest req = wall_request(*w);
  req.seed = 2;
  const PlanResult raw = create_planner(GetParam())->solve(req);
  const PlanResult smooth = create_planner(GetParam(), {{"smooth", "300"}})->solve(req);
  ASSERT_EQ(raw.status, PlanStatus::Solved);
  ASSERT_EQ(smooth.status, PlanStatus::Solved);
  EXPECT_LE(smooth.stats.at("cost_integral"), raw.stats.at("cost_integral") + 1e-9);
  EXPECT_LE(compute_totals(smooth.waypoints, w->robot.radius()).length_m,
            compute_totals(raw.waypoints, w->robot.radius()).length_m + 1e-9);
  for (const auto& wp : smooth.waypoints) EXPECT_TRUE(std::isfinite(wp.cost));
}

TEST_P(SamplingPlanners, Statuses) {
  planners::register_builtin_planners();
  auto w = wall(false);
  PlanRequest req = wall_request(*w);
  req.goal.position.y() = 0.2;  // the core inside the rigid wall
  req.goal.position.x() = 0.2;
  EXPECT_EQ(create_planner(GetParam())->solve(req).status, PlanStatus::InvalidGoal);
  req.goal = w->config.goal;
  req.start.position.x() = 0.01;  // sticks out of the grid
  EXPECT_EQ(create_planner(GetParam())->solve(req).status, PlanStatus::InvalidStart);
  req.start = w->config.start;
  EXPECT_EQ(create_planner(GetParam(), {{"max_iterations", "2"}})->solve(req).status, PlanStatus::IterationLimit);
  req.time_limit = 1e-9;
  EXPECT_EQ(create_planner(GetParam())->solve(req).status, PlanStatus::Timeout);
}

INSTANTIATE_TEST_SUITE_P(Wall, SamplingPlanners, ::testing::Values("trrt", "gradient_trrt", "ompl_trrt"));

TEST(SamplingPlannersParams, NFailMaxOnlyWhereItExists) {
  planners::register_builtin_planners();
  EXPECT_NO_THROW(create_planner("trrt", {{"max_states_failed", "20"}}));
  EXPECT_NO_THROW(create_planner("gradient_trrt", {{"max_states_failed", "20"}, {"gradient_max_steps", "5"}}));
  EXPECT_THROW(create_planner("ompl_trrt", {{"max_states_failed", "20"}}), Error);  // OMPL 1.5 has none
  EXPECT_THROW(create_planner("trrt", {{"gradient_step", "0.01"}}), Error);
  EXPECT_THROW(create_planner("trrt", {{"goal_bias", "1.5"}}), Error);
}

TEST(SamplingPlannersTree, PlannerDataEdgesCarryTheCostChange) {
  // the tree as OMPL PlannerData: every edge weight is cost(child) - cost(parent), as in the paper
  auto w = wall(false);
  auto cs = planners::detail::make_cost_space(*w, 1, 0.0);
  auto planner = std::make_shared<planners::detail::TRRT>(cs, false);
  planner->setSeed(5);
  auto pdef = std::make_shared<ompl::base::ProblemDefinition>(cs->si);
  ompl::base::ScopedState<> start(cs->si->getStateSpace()), goal(cs->si->getStateSpace());
  planners::detail::from_pose(start.get(), w->config.start);
  planners::detail::from_pose(goal.get(), w->config.goal);
  pdef->setStartAndGoalStates(start, goal, 1e-9);
  planner->setProblemDefinition(pdef);
  planner->setup();
  ASSERT_EQ(planner->solve(ompl::base::timedPlannerTerminationCondition(60.0)),
            ompl::base::PlannerStatus::EXACT_SOLUTION);
  ompl::base::PlannerData data(cs->si);
  planner->getPlannerData(data);
  ASSERT_GT(data.numEdges(), 2u);
  std::size_t checked = 0, uphill = 0;
  for (unsigned v = 0; v < data.numVertices(); ++v) {
    std::vector<unsigned> out;
    data.getEdges(v, out);
    for (unsigned u : out) {
      ompl::base::Cost weight;
      ASSERT_TRUE(data.getEdgeWeight(v, u, &weight));
      const double expected = planners::detail::state_cost(*cs, data.getVertex(u).getState()) -
                              planners::detail::state_cost(*cs, data.getVertex(v).getState());
      EXPECT_NEAR(weight.value(), expected, 1e-9);
      uphill += expected > 0;
      ++checked;
    }
  }
  EXPECT_EQ(checked, data.numEdges());
  EXPECT_GT(uphill, 0u);  // the tree climbed into the wall somewhere
  EXPECT_GT(planner->stats().at("transition_tests"), 0.0);
}

TEST(SamplingPlannersParams, NFailMaxDrivesTheTemperature) {
  // nFailMax = 1 heats after every second rejection; nFailMax = 1000 practically never: the final
  // temperature and the search differ (same seed), and the slow-heating run needs more iterations
  planners::register_builtin_planners();
  auto w = wall(false);
  PlanRequest req = wall_request(*w);
  req.seed = 3;
  const PlanResult fast = create_planner("trrt", {{"max_states_failed", "1"}})->solve(req);
  const PlanResult slow =
      create_planner("trrt", {{"max_states_failed", "1000"}, {"max_iterations", "20000"}})->solve(req);
  ASSERT_EQ(fast.status, PlanStatus::Solved);
  EXPECT_GT(fast.stats.at("temperature"), 1e-6);  // it had to heat up to climb into a hole
  if (slow.status == PlanStatus::Solved) {
    EXPECT_GT(slow.stats.at("iterations"), fast.stats.at("iterations"));
  } else {
    EXPECT_EQ(slow.status, PlanStatus::IterationLimit);
  }
  EXPECT_NE(fast.stats.at("temperature"), slow.stats.at("temperature"));
}
