"""`navbench fuzz` and `navbench soak`: hostile traffic on a bus, and runs repeated until
the time is up (docs/reliability.md)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from navbench.cli import values
from navbench.experiments.hostile import CHANNEL_TYPES, KINDS


def cmd_fuzz(args) -> int:
    from navbench.experiments import bus, fuzz

    if not bus.in_private_namespace():
        bus.reexec_isolated()
    channels = args.channels.split(",") if args.channels else list(CHANNEL_TYPES)
    kinds = args.kinds.split(",") if args.kinds else list(KINDS)
    result = fuzz.fuzz(
        url=args.lcm_url or "",
        count=args.count,
        rate_hz=args.rate,
        duration_s=args.duration_s,
        seed=args.seed,
        channels=channels,
        kinds=kinds,
        wait_for_sim_s=args.wait_for_sim_s,
        per_frame=args.per_frame,
        on_ready=lambda: print("ready", flush=True),
        lockstep=args.lockstep or "",
        uplink_url=_uplink(args),
    )
    out = json.dumps(result.to_json(), sort_keys=True)
    if args.json:
        with open(args.json, "w") as fh:
            fh.write(out + "\n")
    print(out)
    if args.wait_for_sim_s > 0 and not result.started_with_run:
        print("navbench fuzz: no navbench process seen on the bus; nothing sent", file=sys.stderr)
        return 1
    return 0


def cmd_soak(args) -> int:
    from navbench import paths
    from navbench.experiments import bus, soak

    bus.reexec_isolated()  # every run of the soak is on one private bus
    scenario = (
        Path(args.scenario)
        if args.scenario
        else paths.repo_root() / "scenarios" / "demo" / "simple_scene1.yaml"
    )
    out = Path(args.out) if args.out else paths.repo_root() / "runs" / "soak"
    summary = soak.soak(
        args.minutes, out, scenario, args.strategy, args.first_seed, max_runs=args.max_runs
    )
    print(
        f"navbench soak: {summary['runs']} runs in {args.minutes:g} min, "
        f"{summary['failures']} failed -> {out / 'soak.json'}"
    )
    for name, g in summary["growth"].items():
        print(
            f"  {name:24s} peak RSS first third {g['first_kb'] / 1024:7.1f} MB, "
            f"last third {g['last_kb'] / 1024:7.1f} MB"
        )
    for problem in summary["problems"]:
        print(f"  FAIL: {problem}")
    return 1 if summary["problems"] or summary["runs"] == 0 else 0


def _uplink(args) -> str:
    """--uplink-url, or the uplink a run's bus has beside it (docs/lockstep.md)."""
    from navbench.experiments import bus

    if args.uplink_url == "none":
        return ""
    if args.uplink_url:
        return args.uplink_url
    return bus.uplink_url(args.lcm_url) if args.lcm_url else bus.RUN_UPLINK_URL


def configure_fuzz(p) -> None:
    p.add_argument(
        "--count", type=values.count, default=10_000, help="messages to send (default 10000)"
    )
    p.add_argument(
        "--rate", type=values.positive, default=5000.0, help="at most this many per second"
    )
    p.add_argument("--duration-s", type=values.positive, default=60.0, help="wall-clock limit")
    p.add_argument("--seed", type=values.seed, default=1)
    p.add_argument("--channels", help=f"comma-separated (default: {','.join(CHANNEL_TYPES)})")
    p.add_argument("--kinds", help=f"comma-separated (default: {','.join(KINDS)})")
    p.add_argument(
        "--wait-for-sim-s",
        type=values.non_negative,
        default=0.0,
        help="wait this long for a navbench process to announce itself; "
        "stop when the simulator stops",
    )
    p.add_argument(
        "--per-frame",
        type=values.non_negative_int,
        default=0,
        help="at most this many messages per simulator frame (0: no such limit)",
    )
    p.add_argument(
        "--lockstep",
        metavar="NAME",
        help="with --per-frame: take part in the run's lockstep under NAME, so that "
        "exactly --per-frame messages go out in every frame (the simulator "
        "must list NAME among its participants)",
    )
    p.add_argument("--lcm-url", help="LCM URL (default: LCM_DEFAULT_URL or LCM's default)")
    p.add_argument(
        "--uplink-url",
        default="",
        help="where the channels only the simulator reads go (SYNC, COMMANDS_*, SIM_CONTROL): "
        "default the uplink beside the bus, as navbench run splits it; 'none': one bus",
    )
    p.add_argument("--json", help="also write the counts to this file")
    # The fuzzer always runs on a private bus: there is deliberately no --host-bus.
    p.set_defaults(func=cmd_fuzz)


def configure_soak(p) -> None:
    p.add_argument(
        "--minutes", type=values.positive, required=True, help="wall-clock length of the soak"
    )
    p.add_argument("--scenario", help="scenario file (default scenarios/demo/simple_scene1.yaml)")
    p.add_argument("--strategy", default="tbbes")
    p.add_argument("--first-seed", type=values.seed, default=1000)
    p.add_argument("--max-runs", type=values.count, help="stop after this many runs")
    p.add_argument("--out", help="root of the run directories (default runs/soak)")
    p.set_defaults(func=cmd_soak)


CONFIGURE = {"fuzz": configure_fuzz, "soak": configure_soak}
