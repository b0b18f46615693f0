// test_service.cpp — the pliant-validator gRPC service end to end: a server process on a free
// loopback port, a trajectory planned by `pliant plan`, and each robustness rule of issue 5
// (malformed/oversized requests, asset-root confinement, deadlines, cancellation, 8 concurrent
// clients, SIGTERM draining), checking after each that the server still serves.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "pliant/sim_validator/client.h"
#include "pliant/sim_validator/replay.h"

extern char** environ;

using namespace pliant::sim_validator;
namespace fs = std::filesystem;

namespace {

constexpr int kOk = 0, kCancelled = 1, kInvalid = 3, kDeadline = 4, kUnavailable = 14;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A pliant-validator serve process on 127.0.0.1:<free port>.
class Server {
 public:
  Server(const fs::path& root, std::vector<std::string> extra = {}) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    std::vector<std::string> args = {PLIANT_VALIDATOR_EXE, "serve", "--listen",     "127.0.0.1:0",
                                     "--workers",          "2",     "--asset-root", root.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    posix_spawn_file_actions_addclose(&fa, out[0]);
    if (posix_spawn(&pid_, PLIANT_VALIDATOR_EXE, &fa, nullptr, argv.data(), environ) != 0)
      throw std::runtime_error("spawn");
    posix_spawn_file_actions_destroy(&fa);
    close(out[1]);
    FILE* f = fdopen(out[0], "r");
    char line[512] = {0};
    if (!std::fgets(line, sizeof line, f)) throw std::runtime_error("server printed nothing");
    std::fclose(f);
    const std::string s(line);
    const auto colon = s.find("127.0.0.1:");
    port_ = std::stoi(s.substr(colon + 10));
    address_ = "127.0.0.1:" + std::to_string(port_);
  }
  ~Server() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  const std::string& address() const { return address_; }
  pid_t pid() const { return pid_; }
  /// Wait for the process to exit; returns its exit status or -1 on timeout.
  int wait_exit(double seconds) {
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < seconds) {
      int st = 0;
      if (waitpid(pid_, &st, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
  std::string address_;
};

/// Straight trajectory JSON in `scenario` (sha256 taken from a planned file), n waypoints along +y.
std::string line_json(const nlohmann::json& planned, int n, double y0, double y1) {
  nlohmann::json t = planned;
  t["waypoints"] = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    const double y = y0 + (y1 - y0) * i / std::max(1, n - 1);
    t["waypoints"].push_back({{"position", {0.06, y, 0.06}}, {"orientation", {1, 0, 0, 0}}, {"cost", 0.0}});
  }
  return t.dump();
}

class Service : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("pliant_service_test_" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "sub");
    for (const char* f : {"foam.yaml", "free_space.yaml"}) fs::copy_file(fs::path(PLIANT_SIM_TEST_DATA) / f, root_ / f);
    // planned by the planner: direct paths in both scenarios
    for (const char* f : {"foam", "free_space"}) {
      const std::string cmd = std::string(PLIANT_CLI_EXE) + " plan " + (root_ / (std::string(f) + ".yaml")).string() +
                              " --planner direct -o " + (root_ / (std::string(f) + "_planned.json")).string() +
                              " > /dev/null 2>&1";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
    fs::create_symlink("/etc/hostname", root_ / "sub" / "escape.yaml");
    // scenarios whose mesh lies outside the root: absolute, via '..', and via a symlink
    const fs::path outside = root_.parent_path() / ("pliant_outside_" + std::to_string(getpid()) + ".stl");
    fs::copy_file(fs::path(PLIANT_SOURCE_ROOT) / "assets/meshes/backing.stl", outside,
                  fs::copy_options::overwrite_existing);
    fs::create_symlink(outside, root_ / "sub" / "link.stl");
    const auto mesh_scenario = [&](const char* name, const std::string& mesh) {
      std::ofstream(root_ / name) << "grid: {size: [0.12, 0.16, 0.12], resolution: 0.01}\n"
                                     "environment:\n  - {shape: mesh, mesh: "
                                  << mesh
                                  << ", pose: {position: [0.06, 0.15, 0.06]}, material: rigid}\n"
                                     "robot: {shape: box, size: [0.04, 0.04, 0.04], material: rigid}\n"
                                     "start: {position: [0.06, 0.04, 0.06]}\ngoal: {position: [0.06, 0.08, 0.06]}\n";
    };
    mesh_scenario("mesh_abs.yaml", outside.string());
    mesh_scenario("mesh_dotdot.yaml", "../" + outside.filename().string());
    mesh_scenario("mesh_link.yaml", "sub/link.stl");
    server_ = new Server(root_, {"--max-request-mb", "1"});
    client_ = new Client(server_->address());
    ASSERT_TRUE(client_->wait_connected(10.0));
  }
  static void TearDownTestSuite() {
    delete client_;
    delete server_;
    fs::remove(root_.parent_path() / ("pliant_outside_" + std::to_string(getpid()) + ".stl"));
    fs::remove_all(root_);
  }
  void TearDown() override {
    // after every test: the server still serves, nothing left running
    HealthInfo h;
    for (int i = 0; i < 100; ++i) {
      h = client_->health();
      if (h.code == kOk && h.active == 0 && h.queued == 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    EXPECT_EQ(h.code, kOk) << h.error;
    EXPECT_EQ(h.status, "SERVING");
    EXPECT_EQ(h.active, 0u);
    EXPECT_EQ(h.queued, 0u);
  }
  static nlohmann::json planned(const char* name) { return nlohmann::json::parse(slurp(root_ / name)); }

  static fs::path root_;
  static Server* server_;
  static Client* client_;
};
fs::path Service::root_;
Server* Service::server_ = nullptr;
Client* Service::client_ = nullptr;

}  // namespace

TEST_F(Service, ValidatesAPlannedTrajectory) {
  ValidateRequest req;
  req.scenario_path = "foam.yaml";
  req.trajectory_path = "foam_planned.json";
  std::size_t progress = 0;
  const ValidateResult r = client_->validate(req, [&](const ValidateProgress& p) {
    EXPECT_LE(p.step, p.total_steps);
    ++progress;
    return true;
  });
  ASSERT_EQ(r.code, kOk) << r.code_name << ": " << r.error;
  EXPECT_EQ(r.status, "ok") << r.message;
  EXPECT_GT(progress, 0u);
  const auto traj = planned("foam_planned.json");
  EXPECT_EQ(r.waypoints, traj["waypoints"].size());
  EXPECT_GT(r.max_env_volume_lost_m3, 0.0);  // the direct path presses 10 mm into the foam
  EXPECT_EQ(r.max_robot_volume_lost_m3, 0.0);
  EXPECT_GT(r.sim_cost, 0.0);
  const auto j = nlohmann::json::parse(r.result_json);
  EXPECT_EQ(j["format"], "pliant.validation");
  EXPECT_EQ(j["scenario"]["sha256"], traj["scenario"]["sha256"]);
  EXPECT_EQ(j["planner"], "direct");
  EXPECT_EQ(j["waypoints"].size(), traj["waypoints"].size());

  // the same through the CLI: `pliant validate TRAJ --server HOST:PORT -o result.json`
  const fs::path out = root_ / "cli_result.json";
  const std::string cmd = std::string(PLIANT_CLI_EXE) + " validate " + (root_ / "foam_planned.json").string() +
                          " --server " + server_->address() + " -q -o " + out.string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto k = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(k["status"], "ok");
  EXPECT_EQ(k["totals"]["sim_cost"], j["totals"]["sim_cost"]);  // deterministic: same numbers
}

TEST_F(Service, HealthAndServerInfo) {
  const HealthInfo h = client_->health();
  ASSERT_EQ(h.code, kOk) << h.error;
  EXPECT_EQ(h.status, "SERVING");
  EXPECT_EQ(h.workers, 2u);
  const ServerInfo s = client_->server_info();
  ASSERT_EQ(s.code, kOk) << s.error;
  EXPECT_EQ(s.bullet_version, 324);
  EXPECT_TRUE(s.bullet_double_precision);
  EXPECT_EQ(s.workers, 2u);
  EXPECT_EQ(s.max_request_bytes, 1024u * 1024u);
  EXPECT_EQ(s.default_world, "fem");
  EXPECT_EQ(s.default_settings.at("substeps"), "4");
  EXPECT_EQ(s.default_settings.at("solver_iterations"), "15");  // every setting is reported
  EXPECT_EQ(s.default_settings.size(), pliant::sim_validator::setting_names().size());
}

TEST_F(Service, MalformedRequestsAreInvalidArgument) {
  const std::string traj = slurp(root_ / "free_space_planned.json");
  const auto expect_invalid = [&](ValidateRequest req, const std::string& needle) {
    const ValidateResult r = client_->validate(req);
    EXPECT_EQ(r.code, kInvalid) << needle << " → " << r.code_name << ": " << r.error;
    EXPECT_NE(r.error.find(needle), std::string::npos) << r.error;
    EXPECT_EQ(client_->health().code, kOk);
  };
  ValidateRequest base;
  base.scenario_path = "free_space.yaml";
  base.trajectory_json = traj;
  ValidateRequest r = base;
  r.scenario_path.clear();
  expect_invalid(r, "scenario_path is empty");
  r = base;
  r.trajectory_path = "free_space_planned.json";
  expect_invalid(r, "exactly one of trajectory_path or trajectory_json");
  r = base;
  r.trajectory_json.clear();
  expect_invalid(r, "exactly one of trajectory_path or trajectory_json");
  r = base;
  r.trajectory_json = "{not json";
  expect_invalid(r, "trajectory_json");
  r = base;
  r.settings["speeed"] = "1";
  expect_invalid(r, "speeed: unknown setting");
  r = base;
  r.settings["speed"] = "-3";
  expect_invalid(r, "speed: must be in");
  r = base;
  r.timeout_s = -1;
  expect_invalid(r, "timeout_s");
  r = base;
  r.variant = "squishy";
  expect_invalid(r, "unknown variant 'squishy'");
  r = base;
  r.trajectory_json = slurp(root_ / "foam_planned.json");  // planned in the other scenario
  expect_invalid(r, "scenario.sha256");
}

TEST_F(Service, OversizedRequestIsInvalidArgument) {
  ValidateRequest r;
  r.scenario_path = "free_space.yaml";
  r.trajectory_json = std::string(1536 * 1024, ' ') + slurp(root_ / "free_space_planned.json");  // 1.5 MB > 1 MB
  const ValidateResult res = client_->validate(r);
  EXPECT_EQ(res.code, kInvalid) << res.code_name << ": " << res.error;
  EXPECT_NE(res.error.find("exceeds the server limit"), std::string::npos) << res.error;
}

TEST_F(Service, PathsStayInsideTheAssetRoot) {
  const auto expect_invalid = [&](const std::string& scenario, const std::string& traj_path,
                                  const std::string& needle) {
    ValidateRequest r;
    r.scenario_path = scenario;
    if (traj_path.empty())
      r.trajectory_json = slurp(root_ / "free_space_planned.json");
    else
      r.trajectory_path = traj_path;
    const ValidateResult res = client_->validate(r);
    EXPECT_EQ(res.code, kInvalid) << scenario << " " << traj_path << " → " << res.code_name << ": " << res.error;
    EXPECT_NE(res.error.find(needle), std::string::npos) << res.error;
  };
  expect_invalid("../free_space.yaml", "", "contains '..'");
  expect_invalid("sub/../../etc/passwd", "", "contains '..'");
  expect_invalid("/etc/passwd", "", "outside the asset root");
  expect_invalid("sub/escape.yaml", "", "outside the asset root");  // a symlink pointing out
  expect_invalid("nope.yaml", "", "not found");
  expect_invalid("sub", "", "not a regular file");
  expect_invalid("free_space.yaml", "../free_space_planned.json", "contains '..'");
  expect_invalid("free_space.yaml", "/etc/hostname", "outside the asset root");
  // meshes referenced by a scenario are confined too
  expect_invalid("mesh_abs.yaml", "", "outside the asset root");
  expect_invalid("mesh_dotdot.yaml", "", "outside the asset root");
  expect_invalid("mesh_link.yaml", "", "outside the asset root");
  // absolute paths inside the root are fine
  ValidateRequest ok;
  ok.scenario_path = (root_ / "free_space.yaml").string();
  ok.trajectory_path = (root_ / "free_space_planned.json").string();
  const ValidateResult res = client_->validate(ok);
  EXPECT_EQ(res.code, kOk) << res.error;
  EXPECT_EQ(res.status, "ok");
}

TEST_F(Service, DeadlinesEndLongReplays) {
  ValidateRequest r;
  r.scenario_path = "free_space.yaml";
  r.trajectory_json = slurp(root_ / "free_space_planned.json");
  r.settings["speed"] = "0.002";  // 80 s of simulated towing
  const ValidateResult client_deadline = client_->validate(r, {}, 1.0);
  EXPECT_EQ(client_deadline.code, kDeadline) << client_deadline.code_name << ": " << client_deadline.error;
  r.timeout_s = 1.0;  // server-side limit
  const ValidateResult server_deadline = client_->validate(r);
  EXPECT_EQ(server_deadline.code, kDeadline) << server_deadline.code_name << ": " << server_deadline.error;
  EXPECT_NE(server_deadline.error.find("time limit"), std::string::npos) << server_deadline.error;
  // the stopped replays freed their workers: a normal request is served right after
  ValidateRequest quick;
  quick.scenario_path = "free_space.yaml";
  quick.trajectory_json = slurp(root_ / "free_space_planned.json");
  const ValidateResult after = client_->validate(quick);
  EXPECT_EQ(after.code, kOk) << after.code_name << ": " << after.error;
}

TEST_F(Service, CancellationStopsTheReplay) {
  ValidateRequest r;
  r.scenario_path = "free_space.yaml";
  r.trajectory_json = slurp(root_ / "free_space_planned.json");
  r.settings["speed"] = "0.002";
  int seen = 0;
  const ValidateResult res =
      client_->validate(r, [&](const ValidateProgress& p) { return p.phase != "tow" || ++seen < 3; });
  EXPECT_EQ(res.code, kCancelled) << res.code_name << ": " << res.error;
  EXPECT_EQ(seen, 3);
  // TearDown checks that the server's worker is free again (the child was killed)
}

TEST_F(Service, EightConcurrentClients) {
  const auto plan = planned("free_space_planned.json");
  constexpr int kClients = 8;
  std::vector<ValidateResult> results(kClients);
  std::atomic<int> queued{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < kClients; ++i)
    threads.emplace_back([&, i] {
      Client c(server_->address());  // each client its own channel
      ValidateRequest r;
      r.scenario_path = "free_space.yaml";
      r.trajectory_json = line_json(plan, 3 + i, 0.04, 0.04 + 0.005 * (2 + i));
      bool q = false;
      results[std::size_t(i)] = c.validate(r, [&](const ValidateProgress& p) {
        if (p.phase == "queued") q = true;
        return true;
      });
      if (q) ++queued;
    });
  for (auto& t : threads) t.join();
  for (int i = 0; i < kClients; ++i) {
    const ValidateResult& r = results[std::size_t(i)];
    ASSERT_EQ(r.code, kOk) << "client " << i << ": " << r.error;
    EXPECT_EQ(r.status, "ok");
    EXPECT_EQ(r.waypoints, std::uint64_t(3 + i)) << "client " << i << " got another client's reply";
    const auto j = nlohmann::json::parse(r.result_json);
    // the tow takes path / speed (whole frames); each waypoint may add a hold of up to hold_time
    const double tow = 0.005 * (2 + i) / 0.1, t_last = j["waypoints"].back()["sim_time"].get<double>();
    EXPECT_GE(t_last, tow - 1.0 / 60.0 - 1e-9);
    EXPECT_LE(t_last, tow + 1.0 / 60.0 + double(2 + i) * j["settings"]["hold_time"].get<double>() + 1e-9);
  }
  EXPECT_GT(queued.load(), 0) << "with 2 workers some of the 8 requests must have waited";
}

TEST(ServiceShutdown, SigtermDrainsRunningRequestsAndExits) {
  const fs::path root = fs::temp_directory_path() / ("pliant_drain_test_" + std::to_string(getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  fs::copy_file(fs::path(PLIANT_SIM_TEST_DATA) / "free_space.yaml", root / "free_space.yaml");
  const std::string cmd = std::string(PLIANT_CLI_EXE) + " plan " + (root / "free_space.yaml").string() +
                          " --planner direct -o " + (root / "t.json").string() + " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  Server server(root, {"--drain-seconds", "60"});
  Client client(server.address());
  ASSERT_TRUE(client.wait_connected(10.0));
  ValidateRequest r;
  r.scenario_path = "free_space.yaml";
  r.trajectory_path = "t.json";
  r.settings["speed"] = "0.02";  // a few seconds of work
  std::atomic<bool> started{false};
  ValidateResult res;
  std::thread call([&] {
    res = client.validate(r, [&](const ValidateProgress& p) {
      if (p.phase == "tow") started = true;
      return true;
    });
  });
  while (!started) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(server.pid(), SIGTERM);
  call.join();
  EXPECT_EQ(res.code, kOk) << res.code_name << ": " << res.error;  // the running request finished
  EXPECT_EQ(res.status, "ok");
  EXPECT_EQ(server.wait_exit(30.0), 0);  // then the server exited cleanly
  Client late(server.address());
  EXPECT_EQ(late.health(2.0).code, kUnavailable);
  fs::remove_all(root);
}
