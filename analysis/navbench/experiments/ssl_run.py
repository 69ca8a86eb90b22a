"""`navbench run --simulator ssl`: the coach, both planners, the referee and the recorder
against an external SSL simulator (grSim, ER-Force's) or a field, in real time, through
``navbench-ssl-gateway --client`` (docs/ssl_protocols.md, "navbench on an external
simulator").

What differs from a navbench-sim run (prepare.prepare builds the rest the same way):

- the process ``sim`` is ``navbench-ssl-gateway --client``, the run's one link to the
  simulator: it turns SSL vision into VISION, COMMANDS into RobotControl, the coach's
  placements into SimulatorCommand teleports, and ends the run when the coach is done;
- there is no SIM_TRUTH and no lockstep: the planners, the referee and the coach close
  their frames on VISION (``--tick vision --tick-owner ssl-gateway``, docs/lockstep.md), the
  referee judges VISION through its filter (``--input vision``), the recorder records
  without taking part;
- the manifest names the simulator (``simulator: ssl`` and ``ssl``: where it was).
"""

from __future__ import annotations

import re
import socket
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Dict, List, Optional, Tuple

from navbench import paths
from navbench.experiments.spec import RunSpec, SpecError

GATEWAY_NAME = "ssl-gateway"  # its participant name, the tick owner
# A run with no SSL vision this long after the start fails with that reason instead of
# waiting for its wall-clock timeout.
FIRST_VISION_TIMEOUT_S = 10.0
SIMULATORS = ("navbench", "ssl")


@dataclass(frozen=True)
class SslEndpoints:
    """Where the external simulator and the game controller are (the league's defaults)."""

    vision_address: str = "224.5.23.2"
    vision_port: int = 10020  # grSim's; ssl-vision's is 10006
    control_host: str = "127.0.0.1"
    simulator_port: int = 10300
    blue_port: int = 10301
    yellow_port: int = 10302
    referee_address: str = "224.5.23.1"
    referee_port: int = 10003

    def as_dict(self) -> Dict:
        return asdict(self)

    def describe(self) -> Dict[str, str]:
        """The manifest's ``ssl`` entry."""
        return {
            "vision": f"{self.vision_address}:{self.vision_port}",
            "control": f"{self.control_host}:{self.simulator_port}/{self.blue_port}/"
            f"{self.yellow_port} (simulator/blue/yellow)",
            "referee": f"{self.referee_address}:{self.referee_port}",
        }


def _port(text: str, what: str) -> int:
    if not re.fullmatch(r"\d{1,5}", text) or not 1 <= int(text) <= 65535:
        raise SpecError(f"{what}: '{text}' is no UDP port (1..65535)")
    return int(text)


def _ipv4(text: str, what: str) -> str:
    try:
        socket.inet_aton(text)
    except OSError:
        try:
            return socket.gethostbyname(text)
        except OSError:
            raise SpecError(f"{what}: '{text}' is no IPv4 address or known host") from None
    if text.count(".") != 3:
        raise SpecError(f"{what}: '{text}' is no dotted IPv4 address")
    return text


def parse_group(text: str, what: str) -> Tuple[str, int]:
    """ADDRESS:PORT (a multicast group and its port)."""
    address, sep, port = text.rpartition(":")
    if not sep:
        raise SpecError(f"{what}: '{text}' is not ADDRESS:PORT (e.g. 224.5.23.2:10020)")
    return _ipv4(address, what), _port(port, what)


def parse_control(text: str) -> Tuple[str, int, int, int]:
    """HOST, HOST:P (simulator P, blue P+1, yellow P+2: grSim's and ER-Force's layout) or
    HOST:S,B,Y -> (host, simulator, blue, yellow ports)."""
    what = "--ssl-control"
    host, sep, ports = text.partition(":")
    host = _ipv4(host, what)
    if not sep:
        return host, 10300, 10301, 10302
    numbers = [_port(p, what) for p in ports.split(",")]
    if len(numbers) == 1 and numbers[0] + 2 <= 65535:
        return host, numbers[0], numbers[0] + 1, numbers[0] + 2
    if len(numbers) == 3:
        return host, numbers[0], numbers[1], numbers[2]
    raise SpecError(f"{what}: '{text}' is not HOST, HOST:PORT or HOST:SIM,BLUE,YELLOW")


def endpoints(
    vision: Optional[str], control: Optional[str], referee: Optional[str] = None
) -> SslEndpoints:
    """The --ssl-vision / --ssl-control / --ssl-referee options; SpecError naming a bad one."""
    values: Dict = {}
    if vision:
        values["vision_address"], values["vision_port"] = parse_group(vision, "--ssl-vision")
    if control:
        host, sim, blue, yellow = parse_control(control)
        values.update(control_host=host, simulator_port=sim, blue_port=blue, yellow_port=yellow)
    if referee:
        values["referee_address"], values["referee_port"] = parse_group(referee, "--ssl-referee")
    return SslEndpoints(**values)


def spec_endpoints(spec: RunSpec) -> SslEndpoints:
    return SslEndpoints(**(spec.ssl or {}))


def check(spec: RunSpec) -> None:
    """What prepare.preflight adds for an ssl run; raises SpecError."""
    if spec.simulator not in SIMULATORS:
        raise SpecError(f"unknown simulator '{spec.simulator}' (known: {', '.join(SIMULATORS)})")
    if spec.simulator != "ssl":
        if spec.ssl:
            raise SpecError("--ssl-vision/--ssl-control need --simulator ssl")
        return
    if spec.fault is not None:
        raise SpecError(
            "fault injection needs navbench-sim's SIM_TRUTH frames, not --simulator ssl"
        )
    if spec.extra_participants:
        raise SpecError("extra lockstep participants need navbench-sim, not --simulator ssl")
    spec_endpoints(spec)  # a bad entry raises TypeError here, not mid-run
    paths.binary("navbench-ssl-gateway")


def vision_ticked(argv: List[str]) -> List[str]:
    """A participant's argv, closing its frames on VISION and leaving with the gateway."""
    return [*argv, "--tick", "vision", "--tick-owner", GATEWAY_NAME]


def gateway_argv(spec: RunSpec, division: str, summary: Path) -> List[str]:
    e = spec_endpoints(spec)
    sets = {
        "division": division,
        "client.vision_address": e.vision_address,
        "client.vision_port": e.vision_port,
        "client.simulator_host": e.control_host,
        "client.simulator_port": e.simulator_port,
        "client.blue_port": e.blue_port,
        "client.yellow_port": e.yellow_port,
        "client.referee_address": e.referee_address,
        "client.referee_port": e.referee_port,
        "client.vision_timeout_s": FIRST_VISION_TIMEOUT_S,
    }
    argv = [
        str(paths.binary("navbench-ssl-gateway")),
        "--client",
        "--name",
        GATEWAY_NAME,
        "--summary-json",
        str(summary),
    ]
    for key, value in sets.items():
        argv += ["--set", f"{key}={value}"]
    return argv


def participants_argv(participants: Dict[str, List[str]]) -> Dict[str, List[str]]:
    """prepare.participant_argv's command lines made vision-ticked; the referee judges
    VISION (there is no SIM_TRUTH to judge)."""
    out = {name: vision_ticked(argv) for name, argv in participants.items()}
    out["referee"] = [*out["referee"], "--input", "vision"]
    return out


def manifest_entries(spec: RunSpec) -> Dict:
    """The manifest's keys that name the simulator."""
    if spec.simulator != "ssl":
        return {"simulator": "navbench-sim"}
    return {"simulator": "ssl", "ssl": spec_endpoints(spec).describe()}


def free_lcm_url() -> str:
    """A bus of the run's own on the host's network (an ssl run must reach the simulator,
    so it cannot live in a private namespace): LCM's group on a UDP port nobody holds now,
    ttl 0 (nothing leaves the host)."""
    from navbench.experiments.bus import RUN_LCM_URL

    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        probe.bind(("0.0.0.0", 0))
        port = probe.getsockname()[1]
    finally:
        probe.close()
    return RUN_LCM_URL.replace(":7667?", f":{port}?")


def host_network_bus(args, command: str = "run --simulator ssl") -> Optional[str]:
    """The LCM URL of an ssl run's processes: None (the namespace's own bus) inside a private
    namespace (tests; a simulator started in the same namespace); else the host's network,
    which the run must use to reach the simulator, with a bus of the run's own
    (free_lcm_url), or the host's default bus with --host-bus (to watch it with lcm-spy)."""
    import sys

    from navbench.experiments import bus

    if bus.in_private_namespace():
        return None
    url = bus.DEFAULT_LCM_URL if getattr(args, "host_bus", False) else free_lcm_url()
    print(
        f"navbench {command}: runs on the host's network (the SSL side must reach it); "
        f"its LCM bus is {url}",
        file=sys.stderr,
    )
    return url
