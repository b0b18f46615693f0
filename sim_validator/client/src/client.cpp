// client.cpp — the pliant-validator gRPC client (generated stubs from proto/pliant_validator.proto).
#include "pliant/sim_validator/client.h"

#include <grpcpp/grpcpp.h>

#include <algorithm>
#include <chrono>

#include "pliant_validator.grpc.pb.h"

namespace pliant::sim_validator {

namespace pb = ::pliant::validator::v1;

struct Client::Impl {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<pb::Validator::Stub> stub;
};

namespace {
void set_deadline(grpc::ClientContext& ctx, double seconds) {
  if (seconds > 0.0)
    ctx.set_deadline(std::chrono::system_clock::now() +
                     std::chrono::microseconds(static_cast<long long>(seconds * 1e6)));
}
}  // namespace

std::string grpc_code_name(int code) {
  static const char* names[] = {
      "OK",        "CANCELLED",      "UNKNOWN",           "INVALID_ARGUMENT",   "DEADLINE_EXCEEDED",
      "NOT_FOUND", "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
      "ABORTED",   "OUT_OF_RANGE",   "UNIMPLEMENTED",     "INTERNAL",           "UNAVAILABLE",
      "DATA_LOSS", "UNAUTHENTICATED"};
  if (code >= 0 && code < int(sizeof names / sizeof names[0])) return names[code];
  return "CODE_" + std::to_string(code);
}

Client::Client(const std::string& target, double keepalive_s) : impl_(std::make_unique<Impl>()) {
  grpc::ChannelArguments args;
  if (keepalive_s > 0.0) {
    const int ms = int(std::min(keepalive_s, 86400.0) * 1000.0);
    args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, ms);
    args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, ms);
    args.SetInt(GRPC_ARG_HTTP2_MAX_PINGS_WITHOUT_DATA, 0);  // keep pinging while a replay runs quietly
  }
  args.SetMaxReceiveMessageSize(256 * 1024 * 1024);
  args.SetMaxSendMessageSize(256 * 1024 * 1024);
  impl_->channel = grpc::CreateCustomChannel(target, grpc::InsecureChannelCredentials(), args);
  impl_->stub = pb::Validator::NewStub(impl_->channel);
}

Client::~Client() = default;

bool Client::wait_connected(double timeout_s) {
  return impl_->channel->WaitForConnected(std::chrono::system_clock::now() +
                                          std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000)));
}

ValidateResult Client::validate(const ValidateRequest& r, const ValidateProgressCallback& progress, double deadline_s) {
  pb::ValidateRequest req;
  req.set_scenario_path(r.scenario_path);
  req.set_trajectory_path(r.trajectory_path);
  req.set_trajectory_json(r.trajectory_json);
  req.set_variant(r.variant);
  for (const auto& [k, v] : r.settings) (*req.mutable_settings())[k] = v;
  req.set_timeout_s(r.timeout_s);
  grpc::ClientContext ctx;
  set_deadline(ctx, deadline_s);
  ValidateResult out;
  auto reader = impl_->stub->Validate(&ctx, req);
  pb::ValidateReply reply;
  bool cancelled = false;
  while (reader->Read(&reply)) {
    if (reply.has_progress()) {
      ++out.progress_messages;
      const pb::Progress& p = reply.progress();
      ValidateProgress vp;
      vp.step = p.step();
      vp.total_steps = p.total_steps();
      vp.sim_time = p.sim_time();
      vp.waypoint = p.waypoint();
      vp.waypoints = p.waypoints();
      vp.phase = p.phase();
      if (progress && !cancelled && !progress(vp)) {
        cancelled = true;
        ctx.TryCancel();
      }
    } else if (reply.has_result()) {
      const pb::Result& res = reply.result();
      out.status = res.status();
      out.message = res.message();
      out.diverged_step = res.diverged_step();
      out.sim_cost = res.sim_cost();
      out.max_robot_volume_lost_m3 = res.max_robot_volume_lost_m3();
      out.max_env_volume_lost_m3 = res.max_env_volume_lost_m3();
      out.waypoints = res.waypoints();
      out.sim_time = res.sim_time();
      out.wall_time = res.wall_time();
      out.result_json = res.result_json();
    }
  }
  const grpc::Status st = reader->Finish();
  out.code = int(st.error_code());
  out.code_name = grpc_code_name(out.code);
  out.error = st.error_message();
  return out;
}

HealthInfo Client::health(double deadline_s) {
  grpc::ClientContext ctx;
  set_deadline(ctx, deadline_s);
  pb::HealthReply rep;
  const grpc::Status st = impl_->stub->Health(&ctx, pb::HealthRequest(), &rep);
  HealthInfo h;
  h.code = int(st.error_code());
  h.error = st.error_message();
  h.status = rep.status();
  h.active = rep.active();
  h.queued = rep.queued();
  h.workers = rep.workers();
  h.served = rep.served();
  return h;
}

ServerInfo Client::server_info(double deadline_s) {
  grpc::ClientContext ctx;
  set_deadline(ctx, deadline_s);
  pb::ServerInfoReply rep;
  const grpc::Status st = impl_->stub->ServerInfo(&ctx, pb::ServerInfoRequest(), &rep);
  ServerInfo s;
  s.code = int(st.error_code());
  s.error = st.error_message();
  s.version = rep.version();
  s.bullet_version = rep.bullet_version();
  s.bullet_double_precision = rep.bullet_double_precision();
  s.workers = rep.workers();
  s.max_request_bytes = rep.max_request_bytes();
  s.max_request_seconds = rep.max_request_seconds();
  for (const auto& [k, v] : rep.default_settings()) s.default_settings[k] = v;
  s.default_world = rep.default_world();
  return s;
}

}  // namespace pliant::sim_validator
