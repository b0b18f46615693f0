// test_scenario.cpp — scenario parsing rules, world building (materials, overlaps, padding,
// sensitivity profiles, robot cores), content hashes, trajectory JSON round trip, PNG output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pliant/core/error.h"
#include "pliant/core/image.h"
#include "pliant/core/scenario.h"
#include "pliant/core/trajectory.h"

using namespace pliant::core;

namespace {

const char* kBase = R"(
grid: {size: [0.16, 0.16, 0.16], resolution: 0.008}
robot: {shape: box, size: [0.016, 0.016, 0.016], material: rigid}
start: {position: [0.024, 0.024, 0.024]}
goal: {position: [0.136, 0.136, 0.136]}
)";

ScenarioConfig parse(const std::string& extra) { return parse_scenario(std::string(kBase) + extra, "/tmp/t.yaml"); }

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "/tmp/t.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::size_t voxel(const World& w, double x, double y, double z) {
  return w.grid->spec().linear(w.grid->spec().world_to_index({x, y, z}));
}

}  // namespace

TEST(ScenarioParse, DefaultsAndFields) {
  const ScenarioConfig c = parse(R"(
materials: {foam: {deformability: 0.5, sensitivity: 2}}
environment:
  - {name: a, shape: box, size: [0.04, 0.04, 0.04], pose: {position: [0.08, 0.08, 0.08], rpy_deg: [0, 0, 90]}, material: foam}
planner: {name: direct, seed: 7, time_limit: 2, params: {step: 0.004}}
validation: {world: classic, substeps: 8}
calibration: {scale: 0.5, unit: px}
)");
  EXPECT_EQ(c.grid.dims, Eigen::Vector3i(20, 20, 20));
  EXPECT_EQ(c.grid.outside, OutsidePolicy::Infeasible);
  ASSERT_EQ(c.environment.size(), 1u);
  EXPECT_EQ(c.environment[0].material.deformability, 0.5);
  EXPECT_NEAR(c.environment[0].pose.orientation.angularDistance(
                  Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))),
              0.0, 1e-12);
  EXPECT_EQ(c.planner.seed, 7u);
  EXPECT_EQ(c.planner.params.at("step"), "0.004");
  EXPECT_EQ(c.validation.world, "classic");
  EXPECT_EQ(c.validation.substeps, 8);
  EXPECT_EQ(c.calibration.scale, 0.5);
  EXPECT_EQ(c.calibration.unit, "px");
}

TEST(ScenarioParse, SensitivitySpecialValues) {
  const ScenarioConfig c = parse(R"(
materials:
  vessel: {deformability: 0.7, sensitivity: forbidden}
  organ: {deformability: 0.8, sensitivity: .inf}
)");
  EXPECT_TRUE(std::isnan(c.materials.at("vessel").sensitivity));
  EXPECT_TRUE(std::isinf(c.materials.at("organ").sensitivity));
}

TEST(ScenarioParse, ErrorsNameFileLineKeyAndValue) {
  const std::string base(kBase);
  EXPECT_NE(error_of(base + "bogus: 1\n").find("/tmp/t.yaml:6: bogus: unknown key"), std::string::npos)
      << error_of(base + "bogus: 1\n");
  EXPECT_NE(error_of("grid: {size: [1, 1, 1], resolution: 0.01, outside: maybe}\n" + base.substr(base.find("robot")))
                .find("grid.outside: unknown policy 'maybe'"),
            std::string::npos);
  EXPECT_NE(error_of(base + "materials: {m: {deformability: -0.1, sensitivity: 1}}\n")
                .find("materials.m.deformability: out of range [0, 1], got -0.1"),
            std::string::npos);
  EXPECT_NE(error_of(base + "environment: [{shape: cone, material: rigid}]\n")
                .find("environment[0].shape: unknown shape 'cone'"),
            std::string::npos);
  EXPECT_NE(error_of(base + "environment: [{name: a, shape: sphere, radius: 0.1, material: rigid}, {name: a, shape: "
                            "sphere, radius: 0.1, material: rigid}]\n")
                .find("duplicate object name 'a'"),
            std::string::npos);
  EXPECT_NE(error_of(base + "planner: {seed: 1.5}\n").find("planner.seed: expected an integer"), std::string::npos);
  EXPECT_NE(error_of(base + "environment: [{shape: sphere, radius: .inf, material: rigid}]\n").find("must be finite"),
            std::string::npos);
  EXPECT_NE(error_of("grid: {size: [1, 1, 1], dims: [1, 1, 1], resolution: 0.01}\n" + base.substr(base.find("robot")))
                .find("exactly one of size"),
            std::string::npos);
  EXPECT_NE(error_of(base + "materials: {rigid: {deformability: 1, sensitivity: 0}}\n").find("built in"),
            std::string::npos);
  EXPECT_NE(error_of("- just\n- a list\n").find("expected a mapping"), std::string::npos);
}

TEST(ScenarioBuild, MaterialsOverlapAndCounts) {
  const ScenarioConfig c = parse(R"(
environment:
  - {name: soft, shape: box, size: [0.08, 0.08, 0.08], pose: {position: [0.08, 0.08, 0.08]}, material: {deformability: 0.6, sensitivity: 1}}
  - {name: hard, shape: box, size: [0.016, 0.016, 0.016], pose: {position: [0.08, 0.08, 0.08]}, material: {deformability: 0.2, sensitivity: 5}}
)");
  auto w = build_world(c);
  ASSERT_EQ(w->objects.size(), 2u);
  EXPECT_EQ(w->objects[0].voxels, 1000u);
  EXPECT_EQ(w->objects[1].voxels, 8u);
  const std::size_t centre = voxel(*w, 0.084, 0.084, 0.084);
  EXPECT_FLOAT_EQ(w->grid->deformability(centre), 0.2f);  // lowest D wins
  EXPECT_FLOAT_EQ(w->grid->sensitivity(centre), 5.0f);    // highest S wins
  const std::size_t shell = voxel(*w, 0.05, 0.05, 0.05);
  EXPECT_FLOAT_EQ(w->grid->deformability(shell), 0.6f);
  EXPECT_FALSE(w->grid->occupied(voxel(*w, 0.02, 0.02, 0.02)));
  std::size_t occ = 0;
  for (auto o : w->occupancy) occ += o;
  EXPECT_EQ(occ, 1000u);
}

TEST(ScenarioBuild, PaddingDecaysToFreeSpace) {
  const ScenarioConfig c = parse(R"(
environment:
  - {name: wall, shape: box, size: [0.16, 0.016, 0.16], pose: {position: [0.08, 0.08, 0.08]}, material: rigid,
     padding: {distance: 0.032, deformability: 0.2, sensitivity: 4}}
)");
  auto w = build_world(c);
  // wall occupies y ∈ [0.072, 0.088]; voxel centres beyond it at 4, 12, 20, 28, 36 mm
  double prev_d = 0.0, prev_s = 1e9;
  for (double dist : {0.004, 0.012, 0.020, 0.028}) {
    const std::size_t v = voxel(*w, 0.084, 0.088 + dist, 0.084);
    const double t = dist / 0.032;
    EXPECT_NEAR(w->grid->deformability(v), 0.2 + 0.8 * t, 1e-5) << dist;
    EXPECT_NEAR(w->grid->sensitivity(v), 4.0 * (1 - t), 1e-5) << dist;
    EXPECT_GT(w->grid->deformability(v), prev_d);
    EXPECT_LT(w->grid->sensitivity(v), prev_s);
    prev_d = w->grid->deformability(v);
    prev_s = w->grid->sensitivity(v);
  }
  EXPECT_FALSE(w->grid->occupied(voxel(*w, 0.084, 0.088 + 0.036, 0.084)));
  EXPECT_FLOAT_EQ(w->grid->deformability(voxel(*w, 0.084, 0.084, 0.084)), 0.0f);  // interior untouched
  EXPECT_GT(w->objects[0].padding_voxels, 0u);
  // a rigid robot now pays in the pad instead of colliding at once
  EXPECT_TRUE(std::isfinite(w->cost.evaluate(Pose{{0.08, 0.104, 0.08}, Eigen::Quaterniond::Identity()}.isometry())));
  EXPECT_GT(w->cost.evaluate(Pose{{0.08, 0.104, 0.08}, Eigen::Quaterniond::Identity()}.isometry()), 0.0);
}

TEST(ScenarioBuild, SensitivityProfileRisesWithDepth) {
  const ScenarioConfig c = parse(R"(
environment:
  - {name: organ, shape: box, size: [0.128, 0.128, 0.128], pose: {position: [0.08, 0.08, 0.08]},
     material: {deformability: 0.8, sensitivity: 1}, sensitivity_profile: {surface: 1, core: 9, depth: 0.032}}
)");
  auto w = build_world(c);
  // box spans [0.016, 0.144]; voxel centres at depth 4, 12, 20, 28, 36 mm from the -x face
  for (double depth : {0.004, 0.012, 0.020, 0.028}) {
    const std::size_t v = voxel(*w, 0.016 + depth, 0.08, 0.08);
    EXPECT_NEAR(w->grid->sensitivity(v), 1.0 + 8.0 * depth / 0.032, 1e-4) << depth;
  }
  EXPECT_NEAR(w->grid->sensitivity(voxel(*w, 0.08, 0.08, 0.08)), 9.0, 1e-5);
}

TEST(ScenarioBuild, RobotCoreAndMemoryLimit) {
  ScenarioConfig c = parse("");
  c.robot.shape.size = Eigen::Vector3d(0.08, 0.08, 0.08);
  c.robot.material = {0.5, 1.0};
  c.robot.has_core = true;
  c.robot.core_shape.kind = "box";
  c.robot.core_shape.size = Eigen::Vector3d(0.016, 0.016, 0.016);
  const RobotModel r = build_robot(c.robot, 0.008);
  EXPECT_EQ(r.size(), 1000u);
  ASSERT_EQ(r.groups().size(), 2u);
  EXPECT_EQ(r.groups()[1].end - r.groups()[1].begin, 8u);
  EXPECT_EQ(r.groups()[1].material.deformability, 0.0);
  c.grid.max_memory_mb = 0.01;
  try {
    build_world(c);
    FAIL() << "memory limit not enforced";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_memory_mb"), std::string::npos);
  }
}

TEST(ScenarioBuild, BundledScenariosBuildAndHashTracksContent) {
  const std::string root = PLIANT_SOURCE_ROOT;
  auto tw = build_world(load_scenario(root + "/configs/triple_wall.yaml"));
  EXPECT_EQ(tw->grid->size(), 54000u);
  EXPECT_NO_THROW(check_endpoints(*tw));
  auto mesh = build_world(load_scenario(root + "/configs/foam_blocks_mesh.yaml"));
  EXPECT_NO_THROW(check_endpoints(*mesh));
  ASSERT_EQ(mesh->objects.size(), 4u);
  // the foam block is 60 x 40 x 100 mm in a millimetre OBJ, scaled by 0.001: 12 x 8 x 20 voxels at 5 mm
  EXPECT_EQ(mesh->objects[1].voxels, 12u * 8u * 20u);
  EXPECT_GT(mesh->objects[3].padding_voxels, 0u);
  EXPECT_GT(mesh->robot.size(), 100u);
  // changing the scenario text changes the hash
  const std::string tmp = (std::filesystem::temp_directory_path() / "pliant_hash_test.yaml").string();
  std::filesystem::copy_file(root + "/configs/triple_wall.yaml", tmp,
                             std::filesystem::copy_options::overwrite_existing);
  const std::string h1 = build_world(load_scenario(tmp))->scenario_sha256;
  EXPECT_EQ(h1, tw->scenario_sha256);
  { std::ofstream(tmp, std::ios::app) << "# changed\n"; }
  EXPECT_NE(build_world(load_scenario(tmp))->scenario_sha256, h1);
  std::filesystem::remove(tmp);
}

TEST(ScenarioBuild, SdfOfWorldHasRightSigns) {
  auto w = build_world(load_scenario(std::string(PLIANT_SOURCE_ROOT) + "/configs/triple_wall.yaml"));
  const SignedDistanceField& sdf = w->sdf();
  EXPECT_LT(sdf.distance({0.088, 0.128, 0.12}), 0.0);                          // inside wall1
  EXPECT_NEAR(sdf.distance({0.088, 0.128 + 0.008 + 0.02, 0.12}), 0.02, 1e-3);  // 2 cm in front of it
}

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Trajectory, JsonRoundTripAndValidation) {
  TrajectoryFile t;
  t.planner = "direct";
  t.params = {{"step", "0.008"}};
  t.seed = 42;
  t.status = PlanStatus::Solved;
  t.scenario_path = "/x.yaml";
  t.scenario_sha256 = "ab";
  for (int i = 0; i < 3; ++i) {
    Waypoint w;
    w.pose.position = Eigen::Vector3d(0.01 * i, 0, 0);
    w.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()));
    w.cost = double(i);
    t.waypoints.push_back(w);
  }
  t.totals = compute_totals(t.waypoints, 0.5);
  EXPECT_NEAR(t.totals.length_m, 0.02, 1e-12);
  EXPECT_NEAR(t.totals.rotation_rad, 0.2, 1e-12);
  EXPECT_NEAR(t.totals.deformation, 3.0, 1e-12);
  EXPECT_NEAR(t.totals.cost_integral, 0.5 * 1 * (0.01 + 0.05) + 0.5 * 3 * (0.01 + 0.05), 1e-12);
  const TrajectoryFile r = trajectory_from_json(trajectory_to_json(t), "mem");
  EXPECT_EQ(r.seed, 42u);
  EXPECT_EQ(r.status, PlanStatus::Solved);
  ASSERT_EQ(r.waypoints.size(), 3u);
  EXPECT_NEAR(r.waypoints[2].pose.orientation.angularDistance(t.waypoints[2].pose.orientation), 0.0, 1e-12);
  EXPECT_EQ(r.waypoints[1].cost, 1.0);
  EXPECT_NEAR(r.totals.cost_integral, t.totals.cost_integral, 1e-12);
  EXPECT_THROW(trajectory_from_json("{", "f.json"), Error);
  EXPECT_THROW(trajectory_from_json(R"({"format": "other"})", "f.json"), Error);
  std::string bad = trajectory_to_json(t);
  bad.replace(bad.find("\"solved\""), 8, "\"maybe\"");
  EXPECT_THROW(trajectory_from_json(bad, "f.json"), Error);
}

TEST(Png, EncodesValidHeader) {
  Image im(3, 2);
  im.set(0, 0, 255, 0, 0);
  const std::string png = encode_png(im);
  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ((unsigned char)png[19], 3u);  // width
  EXPECT_EQ((unsigned char)png[23], 2u);  // height
  EXPECT_EQ(png.substr(png.size() - 8, 4), "IEND");
}
