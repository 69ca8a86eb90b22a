"""`navbench run --simulator ssl` end to end, with navbench-sim behind `navbench-ssl-gateway
--serve` as the external simulator (the two modes back to back, on two LCM buses of one
private namespace): the coach, both planners, the referee and the recorder play
scenarios/e2e/three_tasks.yaml over the SSL protocols in real time, and reach the same
targets as a native lockstep run of the same scenario. Meanwhile hostile packets arrive
on --client's vision and game controller ports: each kind is counted and printed once,
and the run goes on.

Tolerance: every task finishes in both runs, and the robot's position at each Finish
(TASK_EVENT robot_x/y: the native coach's from SIM_TRUTH, the SSL run's coach's from
VISION) is within FINISH_TOLERANCE_M of the task's target and of the native run's
position. The planner reports Finish within 0.03 m of the target (finish-tolerance-m),
so both runs end within a few centimetres of each other; 0.1 m leaves room for the vision
noise and the real-time run's timing on a loaded machine."""

from __future__ import annotations

import json
import math
import socket
import subprocess
import sys
import threading

import pytest
from navbench import paths
from navbench.analysis import logs
from navbench.experiments import processes, ssl_proto

SCENARIO = paths.repo_root() / "scenarios" / "e2e" / "three_tasks.yaml"
NAVBENCH = [sys.executable, "-m", "navbench"]
SERVE_BUS = "udpm://239.255.76.68:7668?ttl=0"
FINISH_TOLERANCE_M = 0.1
EVENT_FINISH = 2
STRATEGY = "tbbes"


def finishes(run_dir):
    events = logs.read_log(run_dir / "run.lcmlog", ["TASK_EVENT"]).channel("TASK_EVENT")
    return {
        e.task_id: (e.robot_x, e.robot_y, e.target_x, e.target_y)
        for e in events
        if e.measured and e.event == EVENT_FINISH
    }


def run(out, *extra):
    done = subprocess.run(
        [
            *NAVBENCH,
            "run",
            "--scenario",
            str(SCENARIO),
            "--strategy",
            STRATEGY,
            "--out",
            str(out),
            *extra,
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads((out / "manifest.json").read_text())


def sim_args():
    printed = subprocess.run(
        [str(paths.binary("navbench-coach")), "--scenario", str(SCENARIO), "--print-sim-args"],
        capture_output=True,
        text=True,
        check=True,
    )
    return printed.stdout.split()


def hostile_vision_and_referee():
    """(group, port, kind, bytes): hostile packets for --client's two multicast inputs. None
    parses as a usable frame or Referee: the run must go on as if they were not there."""
    pb = ssl_proto.load()

    def frame(robot_x_mm=0.0, t_sent=1.0):
        packet = pb.ssl_vision_wrapper_pb2.SSL_WrapperPacket()
        det = packet.detection
        det.frame_number, det.t_capture, det.t_sent, det.camera_id = 1, 1.0, t_sent, 0
        det.robots_blue.add(
            confidence=1.0,
            robot_id=0,
            x=robot_x_mm,
            y=0.0,
            orientation=0.0,
            pixel_x=0.0,
            pixel_y=0.0,
        )
        return packet.SerializeToString()

    noise = bytes((i * 97 + 13) % 256 for i in range(80))
    control = pb.ssl_simulation_robot_control_pb2.RobotControl()
    control.robot_commands.add(id=1)
    vision, referee = ("224.5.23.2", 10020), ("224.5.23.1", 10003)
    return [
        (*vision, "random_bytes", noise),
        (*vision, "truncated", frame()[:-5]),
        (*vision, "nan_position", frame(robot_x_mm=float("nan"))),
        (*vision, "huge_position", frame(robot_x_mm=1e9)),
        (*vision, "bad_timestamps", frame(t_sent=0.0)),
        (*referee, "random_bytes", noise),
        (*referee, "wrong_type", control.SerializeToString()),
    ]


def send_hostile_until(stop: threading.Event) -> threading.Thread:
    """Every hostile packet every 0.5 s until `stop` (at most 120 rounds): the run's gateway
    starts some seconds after the run, and each kind must be printed once however often it
    comes."""

    def send():
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
        for _ in range(120):
            if stop.wait(0.5):
                break
            for group, port, _kind, data in hostile_vision_and_referee():
                sock.sendto(data, (group, port))
        sock.close()

    thread = threading.Thread(target=send, daemon=True)
    thread.start()
    return thread


def test_client_through_serve_reaches_the_native_runs_targets(private_bus, tmp_path):
    native = run(tmp_path / "native")
    assert native["simulator"] == "navbench-sim"
    division = sim_args()[sim_args().index("--division") + 1]
    with processes.ProcessGroup(tmp_path / "served", lcm_url=SERVE_BUS) as group:
        group.start("served-sim", [str(paths.binary("navbench-sim")), "--realtime", *sim_args()])
        group.start(
            "served-gateway",
            [
                str(paths.binary("navbench-ssl-gateway")),
                "--serve",
                "--set",
                f"division={division}",
                "--summary-json",
                str(tmp_path / "served" / "gateway.json"),
            ],
        )
        stop = threading.Event()
        hostile = send_hostile_until(stop)
        try:
            manifest = run(
                tmp_path / "ssl",
                "--simulator",
                "ssl",
                "--ssl-vision",
                "224.5.23.2:10020",
                "--ssl-control",
                "127.0.0.1",
            )
        finally:
            stop.set()
            hostile.join()
        assert not group.failed(), [p.tail() for p in group.failed()]
    assert manifest["status"] == "ok", manifest["reason"]
    assert manifest["simulator"] == "ssl"
    assert manifest["ssl"]["vision"] == "224.5.23.2:10020"
    native_at, ssl_at = finishes(tmp_path / "native"), finishes(tmp_path / "ssl")
    assert sorted(native_at) == sorted(ssl_at) == [1, 2, 3], (native_at, ssl_at)
    for task_id, (x, y, tx, ty) in ssl_at.items():
        nx, ny, ntx, nty = native_at[task_id]
        assert (tx, ty) == pytest.approx((ntx, nty))
        assert math.hypot(x - tx, y - ty) < FINISH_TOLERANCE_M, task_id
        assert math.hypot(x - nx, y - ny) < FINISH_TOLERANCE_M, task_id
    # the same tables from both run directories: time and speed from VISION in the SSL run
    tables = subprocess.run(
        [*NAVBENCH, "tables", str(tmp_path / "ssl"), "--json", "--out", str(tmp_path / "t")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert tables.returncode == 0, tables.stderr[-3000:]
    assert "no SIM_TRUTH" in tables.stderr
    # the hostile packets: each kind counted, printed once, and the run went on (above)
    rejected = json.loads((tmp_path / "ssl" / "sim_summary.json").read_text())["rejected"]
    for kind in (
        "vision:undecodable",
        "vision:not_finite",
        "vision:out_of_field",
        "vision:bad_timestamps",
    ):
        assert rejected.get(kind, 0) >= 1, (kind, rejected)
    assert any(k.startswith("referee") for k in rejected), rejected
    stderr = (tmp_path / "ssl" / "sim.stderr").read_text()
    for kind in rejected:
        assert stderr.count(f"[{kind}]") == 1, (kind, stderr[-2000:])
