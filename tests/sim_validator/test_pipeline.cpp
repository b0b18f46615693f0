// test_pipeline.cpp — `pliant pipeline` end to end with real pliant-validator processes on a small
// 3-DOF scene (tests/data/scenarios/pipeline_small.yaml, 4 A* path classes per variant): the output
// files exist and agree with each other (trajectory and validation files vs results.csv, calibrated =
// scale × planned from calibration.yaml, summary.md = means of the csv rows), and a server killed in
// the middle of a two-server run loses no trajectory and validates none twice.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "pliant/core/calibration.h"
#include "pliant/sim_validator/client.h"
#include "pliant/sim_validator/pool.h"

namespace fs = std::filesystem;
using namespace pliant;

namespace {

const std::string kScene = std::string(PLIANT_TEST_DATA) + "/scenarios/pipeline_small.yaml";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream ss(line);
  while (std::getline(ss, item, sep)) out.push_back(item);
  if (!line.empty() && line.back() == sep) out.push_back("");
  return out;
}

/// results.csv as one map per row (column name -> text).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
  std::istringstream in(slurp(p));
  std::string line;
  std::getline(in, line);
  const auto head = split(line, ',');
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const auto cells = split(line, ',');
    EXPECT_EQ(cells.size(), head.size()) << line;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < head.size() && i < cells.size(); ++i) row[head[i]] = cells[i];
    rows.push_back(row);
  }
  return rows;
}

double num(const std::string& s) { return s.empty() ? std::nan("") : std::stod(s); }

void expect_rel(double a, double b, double tol, const std::string& what) {
  EXPECT_LE(std::abs(a - b), tol * std::max({std::abs(a), std::abs(b), 1e-300})) << what << ": " << a << " vs " << b;
}

std::string run(const std::string& args) {
  const std::string cmd = std::string(PLIANT_CLI_EXE) + " pipeline " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return rc == 0 ? "" : cmd + " -> " + std::to_string(rc);
}

std::uint64_t served(const std::string& target) { return sim_validator::Client(target).health().served; }

}  // namespace

TEST(Pipeline, EndToEndFilesAgree) {
  const fs::path dir = fs::temp_directory_path() / ("pliant_pipeline_" + std::to_string(getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(run(kScene + " -o " + dir.string() + " --variants all --p 0:1:0.05 -q"), "");
  for (const char* f :
       {"results.json", "results.csv", "summary.md", "calibration_foam.yaml", "calibration_softer_foam.yaml",
        "calibration_foam_scatter.png", "calibration_softer_foam_trajectory.png"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  const auto rows = read_csv(dir / "results.csv");
  ASSERT_EQ(rows.size(), 8u) << "4 path classes in each of the 2 variants";
  std::size_t ok = 0;
  std::map<std::string, double> scale;
  for (const char* v : {"foam", "softer_foam"}) {
    const core::CalibrationFile c =
        core::read_calibration((dir / ("calibration_" + std::string(v) + ".yaml")).string());
    EXPECT_EQ(c.scenario_variant, v);
    scale[v] = c.result.scale;
    EXPECT_GT(scale[v], 0.0);
  }
  std::map<std::pair<std::string, std::string>, std::vector<const std::map<std::string, std::string>*>> groups;
  for (const auto& r : rows) {
    const std::string id = r.at("id");
    EXPECT_EQ(r.at("attempts"), "1") << id;
    const auto traj = nlohmann::json::parse(slurp(dir / "trajectories" / (id + ".json")));
    const auto val = nlohmann::json::parse(slurp(dir / "validations" / (id + ".json")));
    EXPECT_EQ(val["scenario"]["variant"], r.at("variant"));
    EXPECT_EQ(val["status"], r.at("status")) << id;
    expect_rel(num(r.at("planned_cost")), traj["totals"]["deformation"].get<double>(), 1e-6, id + " planned");
    if (r.at("status") != "ok") {  // a diverged replay is excluded: no simulated or calibrated cost
      EXPECT_EQ(r.at("simulated_cost_m3"), "") << id;
      EXPECT_EQ(r.at("calibrated_cost_m3"), "") << id;
      continue;
    }
    ++ok;
    expect_rel(num(r.at("simulated_cost_m3")), val["totals"]["volume_lost_sum_m3"].get<double>(), 1e-6,
               id + " simulated");
    expect_rel(num(r.at("calibrated_cost_m3")), scale.at(r.at("variant")) * num(r.at("planned_cost")), 1e-6,
               id + " calibrated = scale x planned");
    groups[{r.at("variant"), r.at("class")}].push_back(&r);
  }
  // summary.md: one Table I row per (variant, class), each cell the mean of the csv rows
  std::istringstream md(slurp(dir / "summary.md"));
  std::string line;
  std::size_t table_rows = 0;
  while (std::getline(md, line)) {
    const auto cells = split(line, '|');
    if (cells.size() < 9 || cells[2].find(" C") != 0) continue;
    const auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(' '));
      s.erase(s.find_last_not_of(' ') + 1);
      return s;
    };
    const auto key = std::make_pair(trim(cells[1]), trim(cells[2]));
    ASSERT_TRUE(groups.count(key)) << line;
    const auto& members = groups.at(key);
    EXPECT_EQ(std::stoul(trim(cells[3])), members.size());
    const char* columns[] = {"plan_time_s", "planned_cost", "calibrated_cost_m3", "simulated_cost_m3"};
    for (int c = 0; c < 4; ++c) {
      double mean = 0;
      for (const auto* m : members) mean += num(m->at(columns[c]));
      mean /= double(members.size());
      expect_rel(std::stod(trim(cells[4 + std::size_t(c)])), mean, 1e-3, line + " " + columns[c]);
    }
    ++table_rows;
  }
  EXPECT_EQ(table_rows, groups.size());
  EXPECT_GE(ok, 4u);
  const auto results = nlohmann::json::parse(slurp(dir / "results.json"));
  EXPECT_EQ(results["format"], "pliant.pipeline");
  EXPECT_EQ(results["rows"].size(), rows.size());
  EXPECT_EQ(results["excluded"].size(), rows.size() - ok);  // and each is listed in summary.md:
  const std::string summary = slurp(dir / "summary.md");
  for (const auto& e : results["excluded"])
    EXPECT_NE(summary.find("`" + e["id"].get<std::string>() + "` — " + e["status"].get<std::string>()),
              std::string::npos)
        << e;
  fs::remove_all(dir);
}

TEST(Pipeline, ServerKilledMidRunEveryTrajectoryValidatedOnce) {
  const fs::path dir = fs::temp_directory_path() / ("pliant_pipeline_kill_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const std::string root = fs::path(kScene).parent_path().string();
  auto a = std::make_unique<sim_validator::LocalServer>(PLIANT_VALIDATOR_EXE, root, 1);
  sim_validator::LocalServer b(PLIANT_VALIDATOR_EXE, root, 1);
  const std::string a_target = a->target();
  std::string failure = "not run";
  std::thread pipeline([&] {
    failure = run(kScene + " -o " + dir.string() + " --variants all --p 0:1:0.05 --set speed=0.04 -q --server " +
                  a_target + " --server " + b.target());
  });
  {  // kill server a while it runs a replay
    sim_validator::Client watch(a_target);
    const auto t0 = std::chrono::steady_clock::now();
    while (watch.health(1.0).active == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(a->pid(), SIGKILL);
  }
  pipeline.join();
  ASSERT_EQ(failure, "");
  const auto rows = read_csv(dir / "results.csv");
  ASSERT_EQ(rows.size(), 8u);
  std::size_t attempts = 0, on_b = 0;
  std::set<std::string> ids;
  for (const auto& r : rows) {
    EXPECT_TRUE(ids.insert(r.at("id")).second) << r.at("id") << " listed twice";
    EXPECT_TRUE(r.at("status") == "ok" || r.at("status") == "diverged") << r.at("id") << ": " << r.at("status");
    EXPECT_TRUE(fs::is_regular_file(dir / "validations" / (r.at("id") + ".json"))) << r.at("id");
    attempts += std::stoul(r.at("attempts"));
    on_b += r.at("server") == b.target();
    if (r.at("attempts") != "1") {
      EXPECT_EQ(r.at("server"), b.target()) << "retried on the surviving server";
    }
  }
  EXPECT_EQ(attempts, rows.size() + 1) << "exactly the replay running on the killed server was retried";
  EXPECT_EQ(served(b.target()), on_b) << "the survivor validated each of its trajectories once";
  fs::remove_all(dir);
}
