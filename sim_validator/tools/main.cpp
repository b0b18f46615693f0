// main.cpp — the `pliant-validator` program: `replay` (one shot) and `serve` (gRPC service).
// CLI11 is compiled in this translation unit only. Every failure prints one line
// "pliant-validator: error: ..." and exits non-zero (1 bad input, 2 bad command line, 3 not ok).
// `settings` prints the setting table that docs/protocol.md carries (a ctest keeps them equal).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "pliant/core/error.h"
#include "pliant/core/text.h"
#include "replay_command.h"
#include "serve.h"

int main(int argc, char** argv) {
  using namespace pliant::sim_validator::tools;
  CLI::App app{"pliant-validator — replay planned trajectories in a Bullet soft-body simulation"};
  app.require_subcommand(1);

  ReplayOptions ro;
  auto* rep = app.add_subcommand("replay", "replay one trajectory and write the validation result JSON");
  rep->add_option("scenario", ro.scenario, "scenario YAML the trajectory was planned in")->required();
  rep->add_option("trajectory", ro.trajectory, "trajectory JSON (pliant plan -o)")->required();
  rep->add_option("-o,--output", ro.output, "validation result JSON to write");
  rep->add_option("--variant", ro.variant, "scenario variant the trajectory was planned with");
  rep->add_option("--set", ro.sets, "validation setting key=value (repeatable; see docs/protocol.md)");
  rep->add_flag("-q,--quiet", ro.quiet, "no progress on stderr");
  rep->add_option("--progress-fd", ro.progress_fd, "write progress lines to this file descriptor (used by serve)");

  ServeOptions so;
  auto* srv = app.add_subcommand("serve", "run the gRPC validation service (docs/protocol.md) until SIGTERM");
  srv->add_option("--listen", so.listen, "HOST:PORT to listen on (port 0 = any free port; default 127.0.0.1:50051)");
  srv->add_option("--workers", so.workers, "replays at once; more requests wait in a queue (default 2)");
  srv->add_option("--asset-root", so.asset_root, "scenario, mesh and trajectory paths must lie inside this folder")
      ->required();
  srv->add_option("--max-request-mb", so.max_request_mb, "larger requests get INVALID_ARGUMENT (default 16)");
  srv->add_option("--max-request-seconds", so.max_request_seconds, "wall-time limit per request (default 600)");
  srv->add_option("--drain-seconds", so.drain_seconds, "on SIGTERM, time given to running requests (default 30)");

  auto* settings =
      app.add_subcommand("settings", "print the simulation settings (name, type, range, default, meaning)");
  bool markdown = false;
  settings->add_flag("--markdown", markdown, "as the Markdown table of docs/protocol.md");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "pliant-validator: error: %s (see pliant-validator --help)\n",
                 pliant::core::one_line(e.what()).c_str());
    return 2;
  }
  return pliant::core::run_reporting_errors("pliant-validator", [&]() -> int {
    if (*rep) return run_replay(ro);
    if (*srv) return run_serve(so);
    if (*settings) return print_settings(markdown);
    return 0;
  });
}
