r"""`ar4sim router`: a Zenoh router for ar4sim processes and ROS 2 nodes on rmw_zenoh, until Ctrl-C.

It stands in for `ros2 run rmw_zenoh_cpp rmw_zenohd`. On one host nothing needs it (the first
long-lived process is the meeting point); across hosts it is where every host joins:

    ar4sim router --listen tcp/127.0.0.1:7447 --listen tcp/0.0.0.0:7448   # on the world's host
    AR4SIM_ROUTER=tcp/<that host>:7448 ar4sim view                        # on another

With TLS, users and an access-control file, remote hosts read everything and command only
what the file allows:

    ar4sim router --make-certs certs --cert-host 10.0.0.1
    ar4sim router --listen tcp/127.0.0.1:7447 --listen tls/0.0.0.0:7448 \
        --tls-certificate certs/router.pem --tls-private-key certs/router.key \
        --access-control acl.yaml          # acl.yaml:  command: [/right/**]
"""

from __future__ import annotations

import argparse
import signal
import sys
import threading
from types import FrameType
from typing import Any

from ar4sim.cli._graph import CommandFailedError, command


def register(subparsers: Any) -> None:
    """Add the `router` verb."""
    parser = subparsers.add_parser(
        "router",
        help="run a Zenoh router (rmw_zenohd's stand-in) for several hosts",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "--listen", action="append", default=[], metavar="ENDPOINT",
        help="an endpoint to listen on, e.g. tcp/0.0.0.0:7447 or tls/0.0.0.0:7448 (repeatable; "
        "default AR4SIM_ROUTER's endpoint, else tcp/127.0.0.1:7447: loopback only)")
    parser.add_argument(
        "--connect", action="append", default=[], metavar="ENDPOINT",
        help="another router to connect to (repeatable)")
    parser.add_argument(
        "--config", metavar="FILE",
        help="a Zenoh router configuration (JSON5) instead of rmw_zenohd's defaults "
        "(default: ZENOH_ROUTER_CONFIG_URI)")
    tls = parser.add_argument_group("security")
    tls.add_argument("--tls-certificate", metavar="PEM",
                     help="the router's certificate for its tls/ endpoints")
    tls.add_argument("--tls-private-key", metavar="PEM", help="its private key")
    tls.add_argument("--users", metavar="FILE",
                     help="'user:password' lines: every process must join as one of them "
                     "(AR4SIM_USER, AR4SIM_PASSWORD)")
    tls.add_argument("--access-control", metavar="YAML",
                     help="what remote hosts may command ('command: [/right/**]'); they read "
                     "everything, processes on this host (TCP over loopback) do anything")
    tls.add_argument("--make-certs", metavar="DIR",
                     help="write a self-signed authority and router certificate for testing "
                     "into DIR, then exit")
    tls.add_argument("--cert-host", action="append", default=[], metavar="HOST",
                     help="a name or address the router certificate is for (repeatable; "
                     "default localhost and 127.0.0.1)")
    parser.set_defaults(func=command(run))


def run(args: argparse.Namespace) -> int:
    """Run the router until SIGINT or SIGTERM."""
    import os

    from ar4sim.graph.router import Router, RouterSettings
    from ar4sim.graph.security import AccessPolicy, RouterSecurity, make_test_certificates
    from ar4sim.graph.transport import ROUTER_ENV, TransportError

    if args.make_certs:
        paths = make_test_certificates(args.make_certs, args.cert_host or ("localhost",
                                                                          "127.0.0.1"))
        for what, path in paths.items():
            print(f"{what}: {path}")
        print(f"give the router --tls-certificate {paths['certificate']} --tls-private-key "
              f"{paths['private_key']}; give the hosts that join AR4SIM_TLS_ROOT_CA="
              f"{paths['ca']}")
        return 0
    try:
        security = None
        if any((args.tls_certificate, args.tls_private_key, args.users, args.access_control)):
            access = (AccessPolicy.from_file(args.access_control) if args.access_control
                      else None)
            security = RouterSecurity(args.tls_certificate, args.tls_private_key, args.users,
                                      access)
        listen = args.listen or ([os.environ[ROUTER_ENV]] if os.environ.get(ROUTER_ENV)
                                 else [])
        settings = RouterSettings.build(listen, args.config, args.connect, security)
        router = Router(settings)
    except TransportError as exc:
        raise CommandFailedError(str(exc)) from exc
    stop = threading.Event()

    def on_signal(_signum: int, _frame: FrameType | None) -> None:
        stop.set()

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        where = ", ".join(settings.listen) or "the endpoints of " + str(settings.config_file)
        extras = []
        if security is not None and security.tls_certificate:
            extras.append("TLS")
        if security is not None and security.users_file:
            extras.append("users")
        if security is not None and security.access is not None:
            allowed = ", ".join(security.access.command) or "nothing"
            extras.append(f"remote hosts command {allowed}")
        print(f"ar4sim router {router.zid} listening on {where}"
              + (f" ({'; '.join(extras)})" if extras else "") + "; Ctrl-C to stop", flush=True)
        # With a timeout: a signal that Zenoh's threads happen to receive leaves the main thread
        # blocked in a wait without one, and its Python handler would never run.
        while not stop.wait(0.25):
            pass
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        router.close()
    print("ar4sim router stopped", file=sys.stderr)
    return 0
