// pool.cpp — validate_all (a job queue served by one thread per worker of every live server, with
// retries of transport failures on another server) and LocalServer (a serve child process).
#include "pliant/sim_validator/pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <mutex>
#include <set>
#include <thread>

#include "pliant/core/error.h"

extern char** environ;

namespace pliant::sim_validator {

namespace {

constexpr int kCancelled = 1, kUnknown = 2, kAborted = 10, kInternal = 13, kUnavailable = 14;

/// One server of the pool: its client, its worker count, and whether it is believed alive.
struct Server {
  std::string target;
  std::unique_ptr<Client> client;
  unsigned workers = 0;
  bool alive = false;
  std::string last_error;  ///< why it was marked dead
};

/// Shared state of one validate_all call; every field below `mu` is guarded by it.
struct Run {
  const std::vector<PoolJob>& jobs;
  const PoolOptions& options;
  const PoolProgress& progress;
  std::vector<Server> servers;

  std::mutex mu;
  std::condition_variable cv;
  std::deque<std::size_t> pending;           ///< job indices waiting for a server
  std::vector<std::set<std::size_t>> tried;  ///< servers each job failed on
  std::vector<PoolOutcome> outcomes;         ///< by job index
  std::vector<bool> final;                   ///< outcome recorded
  std::size_t done = 0, in_flight = 0, threads = 0;
  std::mutex progress_mu;  ///< one progress call at a time, outside `mu`

  Run(const std::vector<PoolJob>& j, const PoolOptions& o, const PoolProgress& p)
      : jobs(j), options(o), progress(p), tried(j.size()), outcomes(j.size()), final(j.size(), false) {}

  bool any_alive() const {
    for (const auto& s : servers)
      if (s.alive) return true;
    return false;
  }

  /// Next job for server `s` (under `mu`): the first pending job not yet failed on `s`, or, when
  /// every live server has already failed it, the first such job anyway. -1: none for now.
  long take(std::size_t s) {
    for (auto it = pending.begin(); it != pending.end(); ++it)
      if (!tried[*it].count(s)) {
        const std::size_t j = *it;
        pending.erase(it);
        return long(j);
      }
    for (auto it = pending.begin(); it != pending.end(); ++it) {
      bool other = false;
      for (std::size_t t = 0; t < servers.size(); ++t)
        if (t != s && servers[t].alive && !tried[*it].count(t)) other = true;
      if (!other) {
        const std::size_t j = *it;
        pending.erase(it);
        return long(j);
      }
    }
    return -1;
  }

  /// Record the final outcome of job `j` (under `mu` via `lk`), then report it outside the lock.
  void finish(std::unique_lock<std::mutex>& lk, std::size_t j, PoolOutcome o) {
    outcomes[j] = std::move(o);
    final[j] = true;
    const std::size_t d = ++done;
    const PoolOutcome copy = outcomes[j];
    cv.notify_all();
    if (progress) {
      lk.unlock();
      {
        std::lock_guard<std::mutex> plk(progress_mu);
        progress(d, jobs.size(), copy);
      }
      lk.lock();
    }
  }

  /// No live server is left: every pending job fails (under `mu` via `lk`).
  void fail_pending(std::unique_lock<std::mutex>& lk) {
    std::string why;
    for (const auto& s : servers) why += (why.empty() ? "" : "; ") + s.target + ": " + s.last_error;
    while (!pending.empty()) {
      const std::size_t j = pending.front();
      pending.pop_front();
      PoolOutcome o = std::move(outcomes[j]);  // keeps attempts and failures of earlier tries
      o.id = jobs[j].id;
      o.result = ValidateResult();
      o.result.code = kUnavailable;
      o.result.code_name = grpc_code_name(kUnavailable);
      o.result.error = "no live validator server left (" + why + ")";
      finish(lk, j, std::move(o));
    }
  }

  /// Is server `s` usable again? A Health call outside the lock; SERVING revives it.
  bool recheck(std::unique_lock<std::mutex>& lk, std::size_t s) {
    lk.unlock();
    const HealthInfo h = servers[s].client->health(options.health_deadline_s);
    lk.lock();
    if (h.code == 0 && h.status == "SERVING") {
      servers[s].alive = true;
      return true;
    }
    servers[s].last_error = h.code != 0 ? grpc_code_name(h.code) + ": " + h.error : "health " + h.status;
    return false;
  }

  /// One worker slot of server `s`: take jobs until none is left or the server is dead.
  void work(std::size_t s) {
    Server& server = servers[s];
    std::unique_lock<std::mutex> lk(mu);
    for (;;) {
      if (!server.alive && !recheck(lk, s)) break;
      long next = take(s);
      if (next < 0) {
        if (pending.empty() && in_flight == 0) break;  // all done
        cv.wait(lk);
        continue;
      }
      const std::size_t j = std::size_t(next);
      ++in_flight;
      PoolOutcome o = std::move(outcomes[j]);
      o.id = jobs[j].id;
      o.server = server.target;
      ++o.attempts;
      lk.unlock();
      ValidateResult r = server.client->validate(jobs[j].request, {}, options.deadline_s);
      lk.lock();
      --in_flight;
      if (r.ok() || !is_transport_failure(r.code)) {
        o.result = std::move(r);
        finish(lk, j, std::move(o));
        continue;
      }
      // the server or its replay went away: mark it dead, try the job elsewhere (bounded)
      const std::string what = r.code_name + ": " + r.error;
      o.failures.push_back(server.target + ": " + what);
      server.alive = false;
      server.last_error = what;
      tried[j].insert(s);
      if (o.attempts >= options.max_attempts) {
        o.result = std::move(r);
        o.result.error =
            "failed on " + std::to_string(o.attempts) + " attempt(s), last on " + server.target + ": " + o.result.error;
        finish(lk, j, std::move(o));
      } else {
        outcomes[j] = std::move(o);
        pending.push_front(j);  // first in line for the next live server
      }
      cv.notify_all();
    }
    --threads;
    if (threads == 0 && !pending.empty()) fail_pending(lk);
    cv.notify_all();
  }
};

}  // namespace

bool is_transport_failure(int code) {
  return code == kUnavailable || code == kInternal || code == kCancelled || code == kAborted || code == kUnknown;
}

std::vector<PoolOutcome> validate_all(const std::vector<PoolJob>& jobs, const PoolOptions& options,
                                      const PoolProgress& progress) {
  Run run(jobs, options, progress);
  // distinct servers, each asked for its worker count
  std::vector<std::string> targets;
  for (const auto& t : options.servers)
    if (std::find(targets.begin(), targets.end(), t) == targets.end()) targets.push_back(t);
  run.servers.resize(targets.size());
  {
    std::vector<std::thread> probes;
    for (std::size_t s = 0; s < targets.size(); ++s)
      probes.emplace_back([&, s] {
        Server& srv = run.servers[s];
        srv.target = targets[s];
        srv.client = std::make_unique<Client>(srv.target, options.keepalive_s);
        const ServerInfo info = srv.client->server_info(options.health_deadline_s);
        if (info.code != 0) {
          srv.last_error = grpc_code_name(info.code) + ": " + info.error;
        } else if (info.workers == 0) {
          srv.last_error = "reports 0 workers";
        } else {
          srv.workers = info.workers;
          srv.alive = true;
        }
      });
    for (auto& t : probes) t.join();
  }
  for (std::size_t j = 0; j < jobs.size(); ++j) run.pending.push_back(j);
  if (targets.empty()) run.servers.push_back(Server{"(none)", nullptr, 0, false, "no server given"});

  std::vector<std::thread> threads;
  {
    std::unique_lock<std::mutex> lk(run.mu);
    for (std::size_t s = 0; s < run.servers.size(); ++s)
      for (unsigned w = 0; w < run.servers[s].workers; ++w) ++run.threads;
    if (run.threads == 0) run.fail_pending(lk);
  }
  for (std::size_t s = 0; s < run.servers.size(); ++s)
    for (unsigned w = 0; w < run.servers[s].workers; ++w) threads.emplace_back([&run, s] { run.work(s); });
  for (auto& t : threads) t.join();
  return std::move(run.outcomes);
}

// ---------------------------------------------------------------------------------------------

struct LocalServer::Impl {
  pid_t pid = -1;
  std::string target;
  int stderr_fd = -1;
  std::thread drain;
  mutable std::mutex mu;
  std::string err;  ///< last bytes of the server's stderr

  void read_stderr() {
    char buf[4096];
    for (;;) {
      const ssize_t n = read(stderr_fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      std::lock_guard<std::mutex> lk(mu);
      err.append(buf, std::size_t(n));
      if (err.size() > 8192) err.erase(0, err.size() - 8192);
    }
  }
  void stop() {
    if (pid > 0) {
      kill(pid, SIGTERM);
      int st = 0;
      bool gone = false;
      for (int i = 0; i < 100 && !gone; ++i) {  // 5 s to drain, then SIGKILL
        if (waitpid(pid, &st, WNOHANG) == pid) gone = true;
        if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      if (!gone) {
        kill(pid, SIGKILL);
        waitpid(pid, &st, 0);
      }
      pid = -1;
    }
    if (drain.joinable()) drain.join();
    if (stderr_fd >= 0) close(stderr_fd);
    stderr_fd = -1;
  }
};

LocalServer::LocalServer(const std::string& exe, const std::string& asset_root, unsigned workers)
    : impl_(std::make_unique<Impl>()) {
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0) throw core::Error("cannot create a pipe for " + exe);
  if (pipe2(err, O_CLOEXEC) != 0) {
    close(out[0]);
    close(out[1]);
    throw core::Error("cannot create a pipe for " + exe);
  }
  std::vector<std::string> args = {
      exe, "serve", "--listen", "127.0.0.1:0", "--workers", std::to_string(workers), "--asset-root", asset_root};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err[1], 2);
  const int rc = posix_spawn(&impl_->pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(out[1]);
  close(err[1]);
  impl_->stderr_fd = err[0];
  if (rc != 0) {
    impl_->pid = -1;
    close(out[0]);
    throw core::Error(exe + ": cannot start the validator (" + std::string(strerror(rc)) + ")");
  }
  impl_->drain = std::thread([this] { impl_->read_stderr(); });
  // the first stdout line names the port; 60 s for a server that never prints it
  std::string line;
  const auto t0 = std::chrono::steady_clock::now();
  while (line.find('\n') == std::string::npos && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    pollfd p{out[0], POLLIN, 0};
    if (poll(&p, 1, 200) <= 0) continue;
    char c[256];
    const ssize_t n = read(out[0], c, sizeof c);
    if (n <= 0) break;
    line.append(c, std::size_t(n));
  }
  close(out[0]);
  const std::string key = "listening on ";
  const auto at = line.find(key);
  const auto colon = at == std::string::npos ? std::string::npos : line.find(':', at + key.size());
  int port = 0;
  if (colon != std::string::npos) port = std::atoi(line.c_str() + colon + 1);
  if (port <= 0 || port > 65535) {
    impl_->stop();
    std::string why = stderr_tail();
    while (!why.empty() && why.back() == '\n') why.pop_back();
    if (auto nl = why.rfind('\n'); nl != std::string::npos) why = why.substr(nl + 1);
    throw core::Error(exe + ": the validator did not report its port" + (why.empty() ? "" : " (" + why + ")"));
  }
  impl_->target = "127.0.0.1:" + std::to_string(port);
}

LocalServer::~LocalServer() { impl_->stop(); }

const std::string& LocalServer::target() const { return impl_->target; }
pid_t LocalServer::pid() const { return impl_->pid; }
std::string LocalServer::stderr_tail() const {
  std::lock_guard<std::mutex> lk(impl_->mu);
  return impl_->err;
}

}  // namespace pliant::sim_validator
