"""`ar4sim demo`: a small graph (talker and listener in one process) to see the system work.

It prints a line containing `ready` once both nodes are up, then runs until Ctrl-C or SIGTERM
and exits 0.
"""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from types import FrameType

DEMO_EXECUTABLES = (("demo_nodes", "talker"), ("demo_nodes", "listener"))
_START_TIMEOUT_S = 10.0


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the `demo` verb."""
    parser = subparsers.add_parser(
        "demo",
        help="run a talker and a listener in one process",
        description="Start demo_nodes talker and listener on /chatter; Ctrl-C stops them.",
    )
    parser.add_argument(
        "--period", type=float, default=1.0, metavar="S", help="seconds between messages"
    )
    parser.add_argument(
        "--duration", type=float, default=None, metavar="S", help="stop after S seconds"
    )
    parser.set_defaults(func=run_demo)


def run_demo(args: argparse.Namespace) -> int:
    """Run the demo graph until interrupted; return 0."""
    import logging

    from ar4sim.graph import Context
    from ar4sim.nodes.catalog import default_registry
    from ar4sim.nodes.registry import RunContext

    if not args.period > 0:
        print(f"ar4sim demo: --period must be > 0 s, got {args.period}", file=sys.stderr)
        return 2
    logging.basicConfig(level=logging.INFO, format="[%(levelname)s] [%(name)s]: %(message)s")
    registry = default_registry()
    stop = threading.Event()

    def on_signal(_signum: int, _frame: FrameType | None) -> None:
        stop.set()

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    context = Context()
    threads: list[threading.Thread] = []
    codes: dict[str, int] = {}
    try:
        readies = []
        for package, name in DEMO_EXECUTABLES:
            main = registry.get(package, name).load()
            argv = ["--ros-args", "-p", f"period_s:={args.period}"] if name == "talker" else []
            run = RunContext(argv=argv, graph=context, shutdown=stop)
            ready = threading.Event()
            run.ready = ready  # type: ignore[attr-defined]
            readies.append(ready)

            def target(main: object = main, run: RunContext = run, name: str = name) -> None:
                try:
                    codes[name] = int(main(run) or 0)  # type: ignore[operator]
                except Exception:
                    logging.getLogger("ar4sim.demo").exception("%s failed", name)
                    codes[name] = 1
                    stop.set()

            thread = threading.Thread(target=target, name=name, daemon=True)
            thread.start()
            threads.append(thread)
        if not all(r.wait(_START_TIMEOUT_S) for r in readies):
            print("ar4sim demo: the nodes did not start", file=sys.stderr)
            return 1
        role = "holds" if context.holds_router else "joined"
        print(
            f"ar4sim demo ready: talker and listener on /chatter, domain {context.domain_id}, "
            f"{role} router {context.settings.router_endpoint}; Ctrl-C to stop",
            flush=True,
        )
        stop.wait(args.duration)
        stop.set()
        for thread in threads:
            thread.join(5.0)
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        context.close()
    return max(codes.values(), default=0)
