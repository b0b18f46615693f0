// pool.h — a validation pool over several pliant-validator servers (docs/protocol.md, "Validation
// pool"): every job is validated exactly once, requests that die with their server are retried on
// another one; and LocalServer, a `pliant-validator serve` child process on a free loopback port.
// No gRPC type appears here.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pliant/sim_validator/client.h"

namespace pliant::sim_validator {

/// @brief One trajectory to validate; `id` names it in outcomes and errors.
struct PoolJob {
  std::string id;
  ValidateRequest request;
};

/// @brief The one outcome of a job. `result.ok() == false`: the job failed — a request error
/// answered by a server (final, never retried), or a transport failure on every attempt / no live
/// server left.
struct PoolOutcome {
  std::string id;
  std::string server;  ///< the server that gave the final answer (the last one tried when it failed)
  int attempts = 0;    ///< Validate calls made for this job (0: no live server was left to try it)
  ValidateResult result;
  std::vector<std::string> failures;  ///< "SERVER: CODE: message" of each retried attempt, in order
};

/// @brief Pool settings.
struct PoolOptions {
  std::vector<std::string> servers;  ///< HOST:PORT of each pliant-validator serve
  double deadline_s = 0.0;           ///< gRPC deadline of each attempt (0 = none; the server's own limit applies)
  int max_attempts = 3;              ///< Validate calls per job at most (transport failures only)
  double health_deadline_s = 5.0;    ///< deadline of the ServerInfo / Health checks
  /// Keepalive ping interval of the pool's channels: a server that stops answering (stopped process,
  /// lost host) fails its calls with UNAVAILABLE after about twice this (0 = gRPC's default, none).
  double keepalive_s = 10.0;
};

/// @brief Called after each job's outcome is final (from a pool thread, one call at a time).
using PoolProgress = std::function<void(std::size_t done, std::size_t total, const PoolOutcome& last)>;

/// @brief True for gRPC codes the pool retries on another server: the server or its replay process
/// went away (UNAVAILABLE, INTERNAL, CANCELLED by the server, ABORTED, UNKNOWN). Every other answer —
/// a result, INVALID_ARGUMENT, DEADLINE_EXCEEDED, … — is final.
bool is_transport_failure(int grpc_code);

/// @brief Runs every job once across the servers (as many at once as each server's workers, from
/// ServerInfo), retrying on another server when one dies or is unavailable; outcomes in job order.
/// A server whose call failed in transport is marked dead and used again only after a Health check
/// answers SERVING. When no server is left, the remaining jobs fail with UNAVAILABLE. Never throws
/// for server failures; returns when every job has its outcome.
std::vector<PoolOutcome> validate_all(const std::vector<PoolJob>& jobs, const PoolOptions& options,
                                      const PoolProgress& progress = {});

/// @brief A `pliant-validator serve --listen 127.0.0.1:0` child process on a free loopback port
/// (reads the port from its first stdout line "pliant-validator listening on HOST:PORT (...)"),
/// stopped (SIGTERM, then SIGKILL) on destruction. Its stderr is kept (last lines) for error messages.
class LocalServer {
 public:
  /// @throws core::Error when the executable cannot be started or does not report its port.
  LocalServer(const std::string& validator_exe, const std::string& asset_root, unsigned workers);
  ~LocalServer();
  LocalServer(const LocalServer&) = delete;
  LocalServer& operator=(const LocalServer&) = delete;

  /// @brief "127.0.0.1:PORT".
  const std::string& target() const;
  pid_t pid() const;
  /// @brief The last lines the server wrote to stderr.
  std::string stderr_tail() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pliant::sim_validator
