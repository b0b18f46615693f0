#!/usr/bin/python3
"""python_client.py — Python reaches pliant-validator with python3-grpcio from the same proto:
generate stubs with protoc + grpc_python_plugin, start a server on a free loopback port, call
Health, ServerInfo and Validate (inline trajectory), check the reply, SIGTERM the server.
Usage: python_client.py PROTO VALIDATOR PLIANT SCENARIO WORKDIR"""
import json, os, shutil, signal, subprocess, sys

proto, validator, pliant, scenario, work = sys.argv[1:6]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
subprocess.run(["protoc", "-I", os.path.dirname(proto), "--python_out=" + work, "--grpc_out=" + work,
                "--plugin=protoc-gen-grpc=/usr/bin/grpc_python_plugin", proto], check=True)
sys.path.insert(0, work)
import grpc  # noqa: E402
import pliant_validator_pb2 as pb  # noqa: E402
import pliant_validator_pb2_grpc as rpc  # noqa: E402

root = os.path.join(work, "assets")
os.makedirs(root)
shutil.copy(scenario, root)
name = os.path.basename(scenario)
traj = os.path.join(work, "traj.json")
subprocess.run([pliant, "plan", os.path.join(root, name), "--planner", "direct", "-o", traj], check=True,
               stdout=subprocess.DEVNULL)
server = subprocess.Popen([validator, "serve", "--listen", "127.0.0.1:0", "--asset-root", root],
                          stdout=subprocess.PIPE, text=True)
try:
    port = server.stdout.readline().split("127.0.0.1:")[1].split()[0]
    channel = grpc.insecure_channel("127.0.0.1:" + port)
    grpc.channel_ready_future(channel).result(timeout=10)
    stub = rpc.ValidatorStub(channel)
    assert stub.Health(pb.HealthRequest(), timeout=5).status == "SERVING"
    info = stub.ServerInfo(pb.ServerInfoRequest(), timeout=5)
    assert info.bullet_version == 324, info
    progress, result = 0, None
    for reply in stub.Validate(pb.ValidateRequest(scenario_path=name, trajectory_json=open(traj).read()), timeout=120):
        if reply.HasField("progress"):
            progress += 1
        else:
            result = reply.result
    assert result is not None and result.status == "ok", result
    full = json.loads(result.result_json)
    assert len(full["waypoints"]) == len(json.load(open(traj))["waypoints"])
    try:
        list(stub.Validate(pb.ValidateRequest(scenario_path="../" + name, trajectory_json="{}"), timeout=10))
        raise AssertionError("expected INVALID_ARGUMENT")
    except grpc.RpcError as e:
        assert e.code() == grpc.StatusCode.INVALID_ARGUMENT, e
    print("python client ok: status %s, %d progress messages, sim_cost %.3g" % (result.status, progress, result.sim_cost))
finally:
    server.send_signal(signal.SIGTERM)
    assert server.wait(timeout=30) == 0
