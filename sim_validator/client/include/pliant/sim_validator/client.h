// client.h — C++ client of the pliant-validator gRPC service (docs/protocol.md). No gRPC or
// protobuf type appears here; the generated code stays inside the library.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace pliant::sim_validator {

/// @brief One Validate call.
struct ValidateRequest {
  std::string scenario_path;    ///< as the server sees it: relative to its --asset-root, or absolute inside it
  std::string trajectory_path;  ///< a trajectory file inside the asset root, or …
  std::string trajectory_json;  ///< … the trajectory JSON itself (exactly one of the two)
  std::string variant;          ///< scenario variant the trajectory was planned with
  std::map<std::string, std::string> settings;  ///< simulation setting overrides
  double timeout_s = 0.0;                       ///< server-side limit (0 = server default)
};

/// @brief A progress message of a running Validate call.
struct ValidateProgress {
  std::uint64_t step = 0, total_steps = 0, waypoint = 0, waypoints = 0;
  double sim_time = 0.0;
  std::string phase;  ///< "queued" | "tow" | "settle"
};

/// @brief Outcome of a call: the gRPC status, then (when it is OK) the replay's result.
struct ValidateResult {
  int code = 0;           ///< gRPC status code (0 = OK)
  std::string code_name;  ///< "OK", "INVALID_ARGUMENT", "DEADLINE_EXCEEDED", …
  std::string error;      ///< gRPC error message, empty when OK
  std::size_t progress_messages = 0;
  std::string status;  ///< replay status: "ok" | "diverged" | "cancelled"
  std::string message;
  std::int64_t diverged_step = -1;
  double sim_cost = 0.0;
  double max_robot_volume_lost_m3 = 0.0;
  double max_env_volume_lost_m3 = 0.0;
  std::uint64_t waypoints = 0;
  double sim_time = 0.0;
  double wall_time = 0.0;
  std::string result_json;  ///< the full validation result (docs/formats.md)
  bool ok() const { return code == 0; }
};

/// @brief Health of a server.
struct HealthInfo {
  int code = 0;
  std::string error;
  std::string status;  ///< "SERVING" | "DRAINING"
  unsigned active = 0, queued = 0, workers = 0;
  std::uint64_t served = 0;
};

/// @brief What a server runs.
struct ServerInfo {
  int code = 0;
  std::string error;
  std::string version;
  int bullet_version = 0;
  bool bullet_double_precision = false;
  unsigned workers = 0;
  std::uint64_t max_request_bytes = 0;
  double max_request_seconds = 0.0;
  std::map<std::string, std::string> default_settings;
  std::string default_world;
};

/// @brief Return false to cancel the call (the server stops the replay).
using ValidateProgressCallback = std::function<bool(const ValidateProgress&)>;

/// @brief Connection to one pliant-validator (insecure channel, e.g. "127.0.0.1:50051"). Thread-safe:
/// one Client may run several calls at once.
class Client {
 public:
  /// @brief `keepalive_s` > 0 pings the server that often during calls and fails them with
  /// UNAVAILABLE when a ping goes unanswered for as long (a stopped or unreachable server).
  explicit Client(const std::string& target, double keepalive_s = 0.0);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  /// @brief Run Validate; `deadline_s` > 0 sets the gRPC deadline.
  ValidateResult validate(const ValidateRequest& request, const ValidateProgressCallback& progress = {},
                          double deadline_s = 0.0);
  HealthInfo health(double deadline_s = 5.0);
  ServerInfo server_info(double deadline_s = 5.0);
  /// @brief Wait until the channel is connected (false on timeout).
  bool wait_connected(double timeout_s);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// @brief Name of a gRPC status code ("INVALID_ARGUMENT", …).
std::string grpc_code_name(int code);

}  // namespace pliant::sim_validator
