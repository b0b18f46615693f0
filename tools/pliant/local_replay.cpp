// local_replay.cpp — forked children run sim_validator::replay and send the result JSON back through
// a pipe: one byte 'R' (result) or 'E' (error message), then the text; the child then _exit()s.
#include "local_replay.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <thread>

#include "pliant/core/calibration.h"
#include "pliant/core/error.h"

namespace pliant::tools {

namespace {

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += std::size_t(n);
  }
}

[[noreturn]] void child_main(int fd, const core::World& world, const core::TrajectoryFile& trajectory,
                             const sim_validator::ReplayConfig& config) {
  std::string message;
  try {
    const sim_validator::ReplayResult r = sim_validator::replay(world, trajectory, config);
    message = "R" + sim_validator::result_to_json(r);
  } catch (const std::exception& e) {
    message = std::string("E") + e.what();
  }
  write_all(fd, message);
  ::close(fd);
  ::_exit(0);
}

struct Running {
  pid_t pid = -1;
  int fd = -1;
  std::size_t index = 0;
  std::string data;
};

}  // namespace

std::vector<LocalReplayOutcome> replay_in_children(const core::World& world,
                                                   const std::vector<core::TrajectoryFile>& trajectories,
                                                   const sim_validator::ReplayConfig& config, unsigned jobs,
                                                   const LocalReplayProgress& progress) {
  if (jobs == 0) jobs = std::max(1u, std::thread::hardware_concurrency());
  std::vector<LocalReplayOutcome> out(trajectories.size());
  std::vector<Running> running;
  std::size_t next = 0, done = 0;
  std::fflush(stdout);  // children must not repeat buffered output (they _exit, but be safe)
  std::fflush(stderr);
  const auto finish = [&](Running& r) {
    int status = 0;
    while (::waitpid(r.pid, &status, 0) < 0 && errno == EINTR) {
    }
    ::close(r.fd);
    LocalReplayOutcome& o = out[r.index];
    if (!r.data.empty() && r.data[0] == 'R' && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      o.ok = true;
      o.result_json = r.data.substr(1);
    } else if (!r.data.empty() && r.data[0] == 'E') {
      o.error = r.data.substr(1);
    } else if (WIFSIGNALED(status)) {
      o.error = std::string("replay process ended by signal ") + std::to_string(WTERMSIG(status)) + " (" +
                strsignal(WTERMSIG(status)) + ")";
    } else {
      o.error = "replay process wrote no result (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
    }
    ++done;
    if (progress) progress(done, trajectories.size());
  };
  const auto fail = [&](const std::string& what) {  // stop the children still running, then report
    for (auto& r : running) {
      ::kill(r.pid, SIGKILL);
      ::waitpid(r.pid, nullptr, 0);
      ::close(r.fd);
    }
    throw core::Error(what + ": " + std::strerror(errno));
  };
  while (done < trajectories.size()) {
    while (running.size() < jobs && next < trajectories.size()) {
      int fds[2];
      if (::pipe(fds) != 0) fail("cannot create a pipe");
      const pid_t pid = ::fork();
      if (pid < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        fail("cannot fork a replay process");
      }
      if (pid == 0) {
        ::close(fds[0]);
        for (const auto& r : running) ::close(r.fd);
        child_main(fds[1], world, trajectories[next], config);
      }
      ::close(fds[1]);
      running.push_back({pid, fds[0], next, {}});
      ++next;
    }
    std::vector<pollfd> polls;
    for (const auto& r : running) polls.push_back({r.fd, POLLIN, 0});
    if (::poll(polls.data(), polls.size(), -1) < 0) {
      if (errno == EINTR) continue;
      fail("poll");
    }
    for (std::size_t i = polls.size(); i-- > 0;) {
      if (!(polls[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[65536];
      const ssize_t n = ::read(running[i].fd, buf, sizeof buf);
      if (n > 0) {
        running[i].data.append(buf, std::size_t(n));
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      finish(running[i]);  // end of file: the child is done
      running.erase(running.begin() + long(i));
    }
  }
  return out;
}

std::map<std::string, std::string> reported_settings(const sim_validator::ReplayConfig& config) {
  sim_validator::ReplayResult r;
  r.config = config;
  return core::validator_settings_text(sim_validator::result_to_json(r));
}

}  // namespace pliant::tools
