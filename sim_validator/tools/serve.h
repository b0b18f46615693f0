// serve.h — `pliant-validator serve`: the gRPC service (docs/protocol.md). Each Validate runs the
// replay in a child process (`pliant-validator replay --progress-fd`), so a crashing, diverging or
// hung simulation never takes a worker or the server down, cancellation and deadlines end it with
// SIGKILL, and every replay is as deterministic as the one-shot command.
#pragma once

#include <string>

namespace pliant::sim_validator::tools {

/// @brief Options of `pliant-validator serve`.
struct ServeOptions {
  std::string listen = "127.0.0.1:50051";  ///< HOST:PORT; port 0 picks a free one (printed on stdout)
  unsigned workers = 2;                    ///< replays at once; further requests wait in a queue
  std::string asset_root;                  ///< scenario, mesh and trajectory paths must lie inside
  double max_request_mb = 16.0;            ///< larger requests get INVALID_ARGUMENT
  double max_request_seconds = 600.0;      ///< per-request wall-time limit (DEADLINE_EXCEEDED)
  double drain_seconds = 30.0;             ///< on SIGTERM/SIGINT: time given to running requests
};

/// @brief Serve until SIGTERM/SIGINT, then drain and return 0. @throws core::Error for bad options.
int run_serve(const ServeOptions& o);

}  // namespace pliant::sim_validator::tools
