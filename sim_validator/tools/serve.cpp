// serve.cpp — the pliant-validator gRPC service: request checks (sizes, settings, paths confined to
// the asset root), a bounded worker pool with a queue, one child process per replay with streamed
// progress, deadlines, cancellation, and SIGTERM draining.
#include "serve.h"

#include <fcntl.h>
#include <grpcpp/grpcpp.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "pliant/core/error.h"
#include "pliant/core/scenario.h"
#include "pliant/core/text.h"
#include "pliant/core/trajectory.h"
#include "pliant/sim_validator/replay.h"
#include "pliant_validator.grpc.pb.h"

extern char** environ;

namespace pliant::sim_validator::tools {

namespace {

namespace fs = std::filesystem;
namespace pb = ::pliant::validator::v1;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

grpc::Status invalid(const std::string& msg) { return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, msg); }

using core::one_line;

/// True when `p` (canonical) lies inside `root` (canonical).
bool inside(const fs::path& root, const fs::path& p) {
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q)
    if (q == p.end() || *r != *q) return false;
  return true;
}

/// Resolve a client path against the asset root: no ".." components, and the real file (symlinks
/// followed) must be a regular file inside the root. Returns an empty string and sets `why` otherwise.
std::string resolve(const fs::path& root, const std::string& given, const char* field, std::string& why) {
  if (given.empty()) {
    why = std::string(field) + " is empty";
    return {};
  }
  if (given.size() > 4096 || given.find('\0') != std::string::npos) {
    why = std::string(field) + ": not a valid path";
    return {};
  }
  const fs::path p(given);
  for (const auto& part : p)
    if (part == "..") {
      why = std::string(field) + ": '" + given + "' contains '..'; paths must stay inside the asset root";
      return {};
    }
  const fs::path full = p.is_absolute() ? p : root / p;
  std::error_code ec;
  const fs::path canon = fs::weakly_canonical(full, ec);
  if (ec || !inside(root, canon)) {
    why = std::string(field) + ": '" + given + "' is outside the asset root " + root.string();
    return {};
  }
  if (!fs::exists(canon, ec)) {
    why = std::string(field) + ": '" + given + "' not found under the asset root";
    return {};
  }
  if (!fs::is_regular_file(canon, ec)) {
    why = std::string(field) + ": '" + given + "' is not a regular file";
    return {};
  }
  return canon.string();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  if (in) ss << in.rdbuf();
  return ss.str();
}

/// A child `pliant-validator replay` with its progress and stderr pipes.
struct Child {
  pid_t pid = -1;
  int progress_fd = -1;
  int stderr_fd = -1;
  std::string err;

  ~Child() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
    if (progress_fd >= 0) close(progress_fd);
    if (stderr_fd >= 0) close(stderr_fd);
  }
  void drain_stderr() {
    char buf[4096];
    for (;;) {
      const ssize_t n = read(stderr_fd, buf, sizeof buf);
      if (n <= 0) break;
      if (err.size() < 65536) err.append(buf, std::size_t(n));
    }
  }
};

class Service final : public pb::Validator::Service {
 public:
  Service(const ServeOptions& o, std::string self, fs::path root, fs::path tmp)
      : opt_(o), self_(std::move(self)), root_(std::move(root)), tmp_(std::move(tmp)) {}

  void set_draining() { draining_ = true; }

  grpc::Status Health(grpc::ServerContext*, const pb::HealthRequest*, pb::HealthReply* rep) override {
    std::lock_guard<std::mutex> lk(mu_);
    rep->set_status(draining_ ? "DRAINING" : "SERVING");
    rep->set_active(active_);
    rep->set_queued(queued_);
    rep->set_workers(opt_.workers);
    rep->set_served(served_);
    return grpc::Status::OK;
  }

  grpc::Status ServerInfo(grpc::ServerContext*, const pb::ServerInfoRequest*, pb::ServerInfoReply* rep) override {
    rep->set_version(PLIANT_VERSION);
    rep->set_bullet_version(bullet_version());
    rep->set_bullet_double_precision(bullet_double_precision());
    rep->set_workers(opt_.workers);
    rep->set_max_request_bytes(max_bytes());
    rep->set_max_request_seconds(opt_.max_request_seconds);
    for (const auto& [name, value] : setting_values(ReplayConfig())) (*rep->mutable_default_settings())[name] = value;
    for (const auto& n : setting_names()) rep->add_settings(n);
    rep->set_default_world("fem");
    return grpc::Status::OK;
  }

  grpc::Status Validate(grpc::ServerContext* ctx, const pb::ValidateRequest* req,
                        grpc::ServerWriter<pb::ValidateReply>* writer) override {
    const grpc::Status st = validate(ctx, req, writer);
    std::lock_guard<std::mutex> lk(mu_);
    ++served_;
    return st;
  }

 private:
  std::uint64_t max_bytes() const { return std::uint64_t(opt_.max_request_mb * 1024.0 * 1024.0); }

  grpc::Status validate(grpc::ServerContext* ctx, const pb::ValidateRequest* req,
                        grpc::ServerWriter<pb::ValidateReply>* writer) {
    const auto t0 = Clock::now();
    // 1. the request itself
    if (req->ByteSizeLong() > max_bytes())
      return invalid("request of " + std::to_string(req->ByteSizeLong()) + " bytes exceeds the server limit of " +
                     std::to_string(max_bytes()) + " bytes (--max-request-mb)");
    if (!std::isfinite(req->timeout_s()) || req->timeout_s() < 0.0)
      return invalid("timeout_s must be a finite number >= 0");
    const double limit =
        req->timeout_s() > 0.0 ? std::min(req->timeout_s(), opt_.max_request_seconds) : opt_.max_request_seconds;
    if (req->trajectory_path().empty() == req->trajectory_json().empty())
      return invalid("give exactly one of trajectory_path or trajectory_json");
    if (req->variant().size() > 256) return invalid("variant: longer than 256 characters");
    if (req->settings_size() > 64) return invalid("settings: more than 64 entries");
    ReplayConfig scratch;
    std::vector<std::string> sets;
    for (const auto& [k, v] : req->settings()) {
      try {
        apply_setting(scratch, k, v);
      } catch (const core::Error& e) {
        return invalid(one_line(e.what()));
      }
      sets.push_back(k + "=" + v);
    }
    std::sort(sets.begin(), sets.end());  // the map's order is unspecified; apply in a fixed order
    // 2. paths inside the asset root, scenario parse (cheap; the child builds the world)
    std::string why;
    const std::string scenario = resolve(root_, req->scenario_path(), "scenario_path", why);
    if (scenario.empty()) return invalid(why);
    try {
      const core::ScenarioConfig sc = core::load_scenario(scenario, req->variant());
      std::vector<std::pair<std::string, std::string>> meshes;
      for (const auto& ob : sc.environment)
        if (ob.shape.kind == "mesh") meshes.push_back({"environment." + ob.name, ob.shape.mesh_resolved});
      if (sc.robot.shape.kind == "mesh") meshes.push_back({"robot", sc.robot.shape.mesh_resolved});
      if (sc.robot.has_core && sc.robot.core_shape.kind == "mesh")
        meshes.push_back({"robot.core", sc.robot.core_shape.mesh_resolved});
      for (const auto& [field, path] : meshes) {
        std::string mwhy;
        if (resolve(root_, path, field.c_str(), mwhy).empty()) return invalid("scenario " + mwhy);
      }
    } catch (const core::Error& e) {
      return invalid(one_line(e.what()));
    }
    std::string trajectory;
    std::string temp_file;
    if (!req->trajectory_path().empty()) {
      trajectory = resolve(root_, req->trajectory_path(), "trajectory_path", why);
      if (trajectory.empty()) return invalid(why);
    } else {
      try {
        core::trajectory_from_json(req->trajectory_json(), "trajectory_json");
      } catch (const core::Error& e) {
        return invalid(one_line(e.what()));
      }
      temp_file = (tmp_ / ("request_" + std::to_string(++counter_) + ".json")).string();
      std::ofstream(temp_file, std::ios::binary) << req->trajectory_json();
      trajectory = temp_file;
    }
    const std::string out_file = (tmp_ / ("result_" + std::to_string(++counter_) + ".json")).string();
    struct Cleanup {
      std::string a, b;
      ~Cleanup() {
        std::error_code ec;
        if (!a.empty()) fs::remove(a, ec);
        fs::remove(b, ec);
      }
    } cleanup{temp_file, out_file};

    // 3. wait for a worker
    {
      std::unique_lock<std::mutex> lk(mu_);
      ++queued_;
      auto last = Clock::now() - std::chrono::seconds(10);
      while (active_ >= opt_.workers) {
        if (ctx->IsCancelled()) {
          --queued_;
          return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled while queued");
        }
        if (since(t0) > limit) {
          --queued_;
          return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                              "server time limit of " + std::to_string(limit) + " s exceeded while queued");
        }
        if (since(last) >= 1.0) {
          last = Clock::now();
          lk.unlock();
          pb::ValidateReply rep;
          rep.mutable_progress()->set_phase("queued");
          writer->Write(rep);
          lk.lock();
          continue;
        }
        cv_.wait_for(lk, std::chrono::milliseconds(100));
      }
      --queued_;
      ++active_;
    }
    struct Slot {
      Service* s;
      ~Slot() {
        {
          std::lock_guard<std::mutex> lk(s->mu_);
          --s->active_;
        }
        s->cv_.notify_one();
      }
    } slot{this};

    // 4. the child replay
    Child child;
    int pfd[2], efd[2];
    if (pipe2(pfd, O_CLOEXEC) != 0 || pipe2(efd, O_CLOEXEC) != 0)
      return grpc::Status(grpc::StatusCode::INTERNAL, "cannot create pipes");
    std::vector<std::string> args = {self_, "replay", scenario, trajectory, "-q", "-o", out_file, "--progress-fd", "3"};
    if (!req->variant().empty()) args.insert(args.end(), {"--variant", req->variant()});
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, pfd[1], 3);
    posix_spawn_file_actions_adddup2(&fa, efd[1], 2);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    const int rc = posix_spawn(&child.pid, self_.c_str(), &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    close(pfd[1]);
    close(efd[1]);
    child.progress_fd = pfd[0];
    child.stderr_fd = efd[0];
    if (rc != 0) {
      child.pid = -1;
      return grpc::Status(grpc::StatusCode::INTERNAL, "cannot start the replay process");
    }
    fcntl(child.stderr_fd, F_SETFL, O_NONBLOCK);
    std::string buf;
    auto last_sent = Clock::now() - std::chrono::seconds(10);
    bool eof = false;
    while (!eof) {
      pollfd p{child.progress_fd, POLLIN, 0};
      const int n = poll(&p, 1, 100);
      if (n > 0) {
        char chunk[4096];
        const ssize_t got = read(child.progress_fd, chunk, sizeof chunk);
        if (got <= 0)
          eof = true;
        else
          buf.append(chunk, std::size_t(got));
        std::size_t nl;
        std::string latest;
        while ((nl = buf.find('\n')) != std::string::npos) {
          latest = buf.substr(0, nl);
          buf.erase(0, nl + 1);
        }
        if (!latest.empty() && since(last_sent) >= 0.1) {
          std::istringstream is(latest);
          unsigned long long step = 0, total = 0, wp = 0, wps = 0;
          double sim = 0;
          std::string phase;
          if (is >> step >> total >> sim >> wp >> wps >> phase) {
            pb::ValidateReply rep;
            pb::Progress* pr = rep.mutable_progress();
            pr->set_step(step);
            pr->set_total_steps(total);
            pr->set_sim_time(sim);
            pr->set_waypoint(wp);
            pr->set_waypoints(wps);
            pr->set_phase(phase);
            if (!writer->Write(rep)) return grpc::Status(grpc::StatusCode::CANCELLED, "client went away");
            last_sent = Clock::now();
          }
        }
      }
      child.drain_stderr();
      if (ctx->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client or deadline");
      if (since(t0) > limit)
        return grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                            "server time limit of " + std::to_string(limit) + " s exceeded");
    }
    int wstatus = 0;
    waitpid(child.pid, &wstatus, 0);
    child.pid = -1;
    fcntl(child.stderr_fd, F_SETFL, 0);
    child.drain_stderr();
    std::string err = child.err;
    // the child's error is its last line
    while (!err.empty() && err.back() == '\n') err.pop_back();
    if (auto nl = err.rfind('\n'); nl != std::string::npos) err = err.substr(nl + 1);
    const std::string prefix = "pliant-validator: error: ";
    if (err.compare(0, prefix.size(), prefix) == 0) err = err.substr(prefix.size());
    if (!WIFEXITED(wstatus))
      return grpc::Status(grpc::StatusCode::INTERNAL, "replay process ended by signal " +
                                                          std::to_string(WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0));
    const int code = WEXITSTATUS(wstatus);
    if (code != 0 && code != 3)
      return invalid(err.empty() ? "replay failed with exit status " + std::to_string(code) : err);
    const std::string text = read_file(out_file);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const std::exception&) {
      return grpc::Status(grpc::StatusCode::INTERNAL, "replay process wrote no result");
    }
    pb::ValidateReply rep;
    pb::Result* r = rep.mutable_result();
    r->set_status(j.value("status", ""));
    r->set_message(j.value("message", ""));
    r->set_diverged_step(j["diverged_step"].is_null() ? -1 : j["diverged_step"].get<long long>());
    const auto& t = j["totals"];
    r->set_sim_cost(t.value("sim_cost", 0.0));
    r->set_max_robot_volume_lost_m3(t.value("max_robot_volume_lost_m3", 0.0));
    r->set_max_env_volume_lost_m3(t.value("max_env_volume_lost_m3", 0.0));
    r->set_waypoints(t.value("waypoints", 0ull));
    r->set_sim_time(t.value("sim_time", 0.0));
    r->set_wall_time(t.value("wall_time", 0.0));
    r->set_result_json(text);
    if (!writer->Write(rep)) return grpc::Status(grpc::StatusCode::CANCELLED, "client went away");
    return grpc::Status::OK;
  }

  const ServeOptions opt_;
  const std::string self_;
  const fs::path root_, tmp_;
  std::mutex mu_;
  std::condition_variable cv_;
  unsigned active_ = 0, queued_ = 0;
  std::uint64_t served_ = 0;
  std::atomic<bool> draining_{false};
  std::atomic<std::uint64_t> counter_{0};
};

}  // namespace

int run_serve(const ServeOptions& o) {
  using core::Error;
  using core::format_error;
  if (o.workers < 1 || o.workers > 256)
    throw Error(format_error("--workers", std::to_string(o.workers), "must be in [1, 256]"));
  if (!(o.max_request_mb > 0.0 && o.max_request_mb <= 1024.0))
    throw Error(format_error("--max-request-mb", std::to_string(o.max_request_mb), "must be in (0, 1024]"));
  if (!(o.max_request_seconds > 0.0)) throw Error(format_error("--max-request-seconds", "", "must be > 0"));
  if (!(o.drain_seconds >= 0.0)) throw Error(format_error("--drain-seconds", "", "must be >= 0"));
  std::error_code ec;
  if (o.asset_root.empty() || !fs::is_directory(o.asset_root, ec))
    throw Error(format_error("--asset-root", o.asset_root, "is not a directory"));
  const fs::path root = fs::canonical(o.asset_root);
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) throw Error("cannot find the pliant-validator executable (/proc/self/exe)");
  self[n] = 0;
  char tmpl[] = "/tmp/pliant-validator-XXXXXX";
  if (!mkdtemp(tmpl)) throw Error("cannot create a temporary directory in /tmp");
  const fs::path tmp(tmpl);

  // a closed stdout/stderr or a client gone away must not kill the server
  signal(SIGPIPE, SIG_IGN);
  // SIGTERM / SIGINT are taken by one thread (blocked everywhere else, including gRPC's threads)
  sigset_t sigs;
  sigemptyset(&sigs);
  sigaddset(&sigs, SIGTERM);
  sigaddset(&sigs, SIGINT);
  pthread_sigmask(SIG_BLOCK, &sigs, nullptr);

  {  // HOST:PORT with a port in [0, 65535], checked here so gRPC neither wraps nor logs it
    const auto colon = o.listen.rfind(':');
    const std::string port_text = colon == std::string::npos ? "" : o.listen.substr(colon + 1);
    long long p = -1;
    if (colon == std::string::npos || colon == 0 || !core::parse_int(port_text, p) || p < 0 || p > 65535 ||
        port_text.find_first_not_of("0123456789") != std::string::npos)
      throw Error(format_error("--listen", o.listen, "expected HOST:PORT with PORT in [0, 65535]"));
  }
  Service service(o, self, root, tmp);
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(o.listen, grpc::InsecureServerCredentials(), &port);
  // the transport limit leaves room above --max-request-mb so oversized requests reach our check
  // and get INVALID_ARGUMENT with a message (beyond 4x gRPC itself answers RESOURCE_EXHAUSTED)
  builder.SetMaxReceiveMessageSize(int(std::min<double>(4.0 * o.max_request_mb * 1024 * 1024 + 65536, 2.0e9)));
  builder.SetMaxSendMessageSize(256 * 1024 * 1024);
  // clients may ping every few seconds during a call (the validation pool's keepalive detects a
  // stopped server that way); gRPC's default answers pings more often than 5 min with GOAWAY
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 1000);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MAX_PING_STRIKES, 0);
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    fs::remove_all(tmp, ec);
    throw Error(format_error("--listen", o.listen, "cannot listen on this address"));
  }
  const std::string host = o.listen.substr(0, o.listen.rfind(':'));
  std::printf("pliant-validator listening on %s:%d (workers %u, asset root %s)\n", host.c_str(), port, o.workers,
              root.c_str());
  std::fflush(stdout);

  std::thread waiter([&] {
    int sig = 0;
    sigwait(&sigs, &sig);
    std::fprintf(stderr, "pliant-validator: signal %d, draining (up to %.0f s)\n", sig, o.drain_seconds);
    service.set_draining();
    server->Shutdown(std::chrono::system_clock::now() +
                     std::chrono::milliseconds(static_cast<long long>(o.drain_seconds * 1000)));
  });
  server->Wait();
  waiter.join();
  fs::remove_all(tmp, ec);
  std::fprintf(stderr, "pliant-validator: stopped\n");
  return 0;
}

}  // namespace pliant::sim_validator::tools
