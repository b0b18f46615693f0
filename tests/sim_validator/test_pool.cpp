// test_pool.cpp — the validation pool (validate_all) against real pliant-validator serve processes
// (LocalServer): jobs spread over two servers, a server SIGKILLed in the middle of a run (nothing
// lost, nothing done twice, counted with each server's own `served` counter), every server dead (no
// hang, a clear error), and request errors answered once, never retried.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "pliant/sim_validator/client.h"
#include "pliant/sim_validator/pool.h"

using namespace pliant::sim_validator;
namespace fs = std::filesystem;

namespace {

constexpr int kOk = 0, kInvalid = 3, kUnavailable = 14;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Pool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("pliant_pool_test_" + std::to_string(getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    fs::copy_file(fs::path(PLIANT_SIM_TEST_DATA) / "free_space.yaml", root_ / "free_space.yaml");
    const std::string cmd = std::string(PLIANT_CLI_EXE) + " plan " + (root_ / "free_space.yaml").string() +
                            " --planner direct -o " + (root_ / "planned.json").string() + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    planned_ = nlohmann::json::parse(slurp(root_ / "planned.json"));
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  /// Job `i`: a straight move of 3 + i waypoints (its result is recognisable by the count), towed
  /// slowly enough that a replay runs for about a second.
  static PoolJob job(int i, double speed = 0.01) {
    nlohmann::json t = planned_;
    t["waypoints"] = nlohmann::json::array();
    const int n = 3 + i;
    for (int k = 0; k < n; ++k)
      t["waypoints"].push_back(
          {{"position", {0.06, 0.04 + 0.03 * k / (n - 1), 0.06}}, {"orientation", {1, 0, 0, 0}}, {"cost", 0.0}});
    PoolJob j;
    j.id = "job" + std::to_string(i);
    j.request.scenario_path = "free_space.yaml";
    j.request.trajectory_json = t.dump();
    j.request.settings["speed"] = std::to_string(speed);
    return j;
  }
  static std::vector<PoolJob> jobs(int n, double speed = 0.01) {
    std::vector<PoolJob> v;
    for (int i = 0; i < n; ++i) v.push_back(job(i, speed));
    return v;
  }
  static std::uint64_t served(const std::string& target) { return Client(target).health().served; }

  static fs::path root_;
  static nlohmann::json planned_;
};
fs::path Pool::root_;
nlohmann::json Pool::planned_;

/// Each outcome belongs to its job and carries that job's replay.
void expect_own_results(const std::vector<PoolJob>& jobs, const std::vector<PoolOutcome>& out) {
  ASSERT_EQ(out.size(), jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    EXPECT_EQ(out[i].id, jobs[i].id);
    if (!out[i].result.ok()) continue;
    EXPECT_EQ(out[i].result.waypoints, 3 + i) << out[i].id << " got another job's result";
  }
}

}  // namespace

TEST_F(Pool, SpreadsJobsOverTwoServers) {
  LocalServer a(PLIANT_VALIDATOR_EXE, root_.string(), 1), b(PLIANT_VALIDATOR_EXE, root_.string(), 2);
  const auto work = jobs(6);
  std::vector<std::size_t> seen;
  const auto out = validate_all(work, PoolOptions{{a.target(), b.target()}, 120.0, 3},
                                [&](std::size_t done, std::size_t total, const PoolOutcome&) {
                                  EXPECT_EQ(total, work.size());
                                  seen.push_back(done);
                                });
  expect_own_results(work, out);
  std::map<std::string, std::size_t> per_server;
  for (const auto& o : out) {
    EXPECT_EQ(o.result.code, kOk) << o.id << ": " << o.result.error;
    EXPECT_EQ(o.result.status, "ok");
    EXPECT_EQ(o.attempts, 1);
    ++per_server[o.server];
  }
  EXPECT_EQ(per_server.size(), 2u) << "both servers took work";
  EXPECT_EQ(seen, (std::vector<std::size_t>{1, 2, 3, 4, 5, 6}));
  // nothing done twice: each server served exactly the jobs attributed to it
  EXPECT_EQ(served(a.target()), per_server[a.target()]);
  EXPECT_EQ(served(b.target()), per_server[b.target()]);
}

TEST_F(Pool, ServerKilledMidRunLosesNothing) {
  auto a = std::make_unique<LocalServer>(PLIANT_VALIDATOR_EXE, root_.string(), 1);
  LocalServer b(PLIANT_VALIDATOR_EXE, root_.string(), 1);
  const std::string a_target = a->target();
  const auto work = jobs(6);
  std::atomic<std::size_t> done{0};
  std::atomic<bool> killed{false};
  // kill server a with a replay running on it, once a first job is finished
  std::thread killer([&] {
    Client watch(a_target);
    while (!killed) {
      if (done >= 1 && watch.health(1.0).active > 0) {
        kill(a->pid(), SIGKILL);
        killed = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const auto out = validate_all(work, PoolOptions{{a_target, b.target()}, 120.0, 3},
                                [&](std::size_t d, std::size_t, const PoolOutcome&) { done = d; });
  killed = true;
  killer.join();
  expect_own_results(work, out);
  std::size_t on_b = 0, retried = 0;
  for (const auto& o : out) {
    EXPECT_EQ(o.result.code, kOk) << o.id << ": " << o.result.error;
    EXPECT_EQ(o.result.status, "ok");
    on_b += o.server == b.target();
    if (o.attempts > 1) {
      ++retried;
      EXPECT_EQ(o.server, b.target()) << "a retried job finishes on the surviving server";
      ASSERT_EQ(o.failures.size(), std::size_t(o.attempts - 1));
      EXPECT_EQ(o.failures[0].rfind(a_target + ": UNAVAILABLE", 0), 0u) << o.failures[0];
    }
  }
  EXPECT_EQ(retried, 1u) << "exactly the job running on the killed server is retried";
  EXPECT_GE(on_b, 4u);
  EXPECT_EQ(served(b.target()), on_b) << "the surviving server ran each of its jobs once";
}

TEST_F(Pool, ServerThatStopsAnsweringIsLeftBehind) {
  auto a = std::make_unique<LocalServer>(PLIANT_VALIDATOR_EXE, root_.string(), 1);
  LocalServer b(PLIANT_VALIDATOR_EXE, root_.string(), 1);
  const std::string a_target = a->target();
  const auto work = jobs(4);
  std::atomic<bool> stopped{false};
  std::thread stopper([&] {  // SIGSTOP server a while it runs a replay: it neither answers nor closes
    Client watch(a_target);
    while (!stopped) {
      if (watch.health(1.0).active > 0) {
        kill(a->pid(), SIGSTOP);
        stopped = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  PoolOptions options{{a_target, b.target()}, 120.0, 3};
  options.keepalive_s = 1.0;
  options.health_deadline_s = 1.0;
  const auto out = validate_all(work, options);
  stopped = true;
  stopper.join();
  expect_own_results(work, out);
  std::size_t retried = 0;
  for (const auto& o : out) {
    EXPECT_EQ(o.result.code, kOk) << o.id << ": " << o.result.error;
    if (o.attempts > 1) {
      ++retried;
      EXPECT_EQ(o.server, b.target());
      ASSERT_FALSE(o.failures.empty());
      EXPECT_EQ(o.failures[0].rfind(a_target + ": UNAVAILABLE", 0), 0u) << o.failures[0];
    }
  }
  EXPECT_EQ(retried, 1u);
  kill(a->pid(), SIGKILL);  // the destructor reaps it
}

TEST_F(Pool, AllServersDeadFailsTheRestWithoutHanging) {
  auto a = std::make_unique<LocalServer>(PLIANT_VALIDATOR_EXE, root_.string(), 1);
  auto b = std::make_unique<LocalServer>(PLIANT_VALIDATOR_EXE, root_.string(), 1);
  const std::vector<std::string> targets = {a->target(), b->target()};
  const auto work = jobs(6);
  std::atomic<bool> stop{false};
  const auto out =
      validate_all(work, PoolOptions{targets, 60.0, 3}, [&](std::size_t d, std::size_t, const PoolOutcome&) {
        if (d == 1 && !stop.exchange(true)) {
          kill(a->pid(), SIGKILL);
          kill(b->pid(), SIGKILL);
        }
      });
  expect_own_results(work, out);
  std::size_t ok = 0, failed = 0;
  for (const auto& o : out) {
    if (o.result.ok()) {
      ++ok;
      continue;
    }
    ++failed;
    EXPECT_EQ(o.result.code, kUnavailable) << o.id << ": " << o.result.error;
    EXPECT_NE(o.result.error.find("no live validator server left"), std::string::npos) << o.result.error;
    EXPECT_NE(o.result.error.find(targets[0]), std::string::npos) << o.result.error;
    EXPECT_NE(o.result.error.find(targets[1]), std::string::npos) << o.result.error;
    EXPECT_LE(o.attempts, 2);
  }
  EXPECT_GE(ok, 1u);
  EXPECT_GE(failed, 3u);
  EXPECT_EQ(ok + failed, work.size());

  // no server reachable at all: every job fails at once, none was attempted
  const auto none = validate_all(jobs(2), PoolOptions{{targets[0]}, 10.0, 3});
  ASSERT_EQ(none.size(), 2u);
  for (const auto& o : none) {
    EXPECT_EQ(o.result.code, kUnavailable);
    EXPECT_EQ(o.attempts, 0);
    EXPECT_NE(o.result.error.find(targets[0]), std::string::npos) << o.result.error;
  }
  EXPECT_EQ(validate_all(jobs(1), PoolOptions{{}, 10.0, 3}).at(0).result.code, kUnavailable);
}

TEST_F(Pool, RequestErrorsAreFinal) {
  LocalServer a(PLIANT_VALIDATOR_EXE, root_.string(), 1), b(PLIANT_VALIDATOR_EXE, root_.string(), 1);
  std::vector<PoolJob> work = jobs(3, 0.1);
  work[0].request.settings["speeed"] = "1";        // unknown setting
  work[2].request.scenario_path = "missing.yaml";  // not under the asset root
  const auto out = validate_all(work, PoolOptions{{a.target(), b.target()}, 60.0, 3});
  expect_own_results(work, out);
  EXPECT_EQ(out[0].result.code, kInvalid);
  EXPECT_NE(out[0].result.error.find("speeed: unknown setting"), std::string::npos) << out[0].result.error;
  EXPECT_EQ(out[1].result.code, kOk) << out[1].result.error;
  EXPECT_EQ(out[2].result.code, kInvalid);
  EXPECT_NE(out[2].result.error.find("not found"), std::string::npos) << out[2].result.error;
  for (const auto& o : out) {
    EXPECT_EQ(o.attempts, 1) << o.id;
    EXPECT_TRUE(o.failures.empty()) << o.id;
  }
  EXPECT_EQ(served(a.target()) + served(b.target()), 3u) << "each request reached a server once";
}

TEST_F(Pool, LocalServerReportsAFailedStart) {
  EXPECT_THROW(LocalServer(PLIANT_VALIDATOR_EXE, (root_ / "no_such_dir").string(), 1), std::runtime_error);
  EXPECT_THROW(LocalServer("/nonexistent/pliant-validator", root_.string(), 1), std::runtime_error);
}
