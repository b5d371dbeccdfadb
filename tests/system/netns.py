"""Two Linux network namespaces joined by a veth pair: two hosts on one machine.

Needs the privilege to make namespaces (root, or CAP_SYS_ADMIN with `ip netns`); `Hosts.skip_reason`
says why not where it is missing.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from collections.abc import Sequence


def _ip(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(["ip", *args], capture_output=True, text=True, timeout=10)


class Hosts:
    """Namespaces `world` (10.213.<n>.1) and `desk` (10.213.<n>.2) on a /24 of their own."""

    def __init__(self) -> None:
        tag = f"{os.getpid() % 100000}"
        self.world, self.desk = f"ar4w{tag}", f"ar4d{tag}"
        subnet = 1 + os.getpid() % 250
        self.world_ip, self.desk_ip = f"10.213.{subnet}.1", f"10.213.{subnet}.2"
        self._made: list[str] = []

    @staticmethod
    def skip_reason() -> str | None:
        """Return why namespaces cannot be made here, else None."""
        if shutil.which("ip") is None:
            return "the 'ip' command (iproute2) is not installed"
        probe = f"ar4probe{os.getpid() % 100000}"
        made = _ip("netns", "add", probe)
        if made.returncode != 0:
            return f"cannot make a network namespace here: {made.stderr.strip()}"
        _ip("netns", "del", probe)
        return None

    def __enter__(self) -> Hosts:
        veth_w, veth_d = f"vw{self.world[4:]}", f"vd{self.desk[4:]}"
        steps = [
            ("netns", "add", self.world), ("netns", "add", self.desk),
            ("link", "add", veth_w, "type", "veth", "peer", "name", veth_d),
            ("link", "set", veth_w, "netns", self.world),
            ("link", "set", veth_d, "netns", self.desk),
            ("-n", self.world, "addr", "add", f"{self.world_ip}/24", "dev", veth_w),
            ("-n", self.desk, "addr", "add", f"{self.desk_ip}/24", "dev", veth_d),
        ]
        for ns, veth in ((self.world, veth_w), (self.desk, veth_d)):
            steps += [("-n", ns, "link", "set", "lo", "up"), ("-n", ns, "link", "set", veth, "up")]
        try:
            for step in steps:
                done = _ip(*step)
                if done.returncode != 0:
                    raise RuntimeError(f"ip {' '.join(step)}: {done.stderr.strip()}")
                if step[:2] == ("netns", "add"):
                    self._made.append(step[2])
        except BaseException:
            self.__exit__()
            raise
        return self

    def popen(self, host: str, argv: Sequence[str], env: dict[str, str],
              **kwargs: object) -> subprocess.Popen[str]:
        """Start `argv` on `host` (a namespace name)."""
        return subprocess.Popen(["ip", "netns", "exec", host, *argv], env=env, text=True,
                                **kwargs)  # type: ignore[call-overload]

    def run(self, host: str, argv: Sequence[str], env: dict[str, str],
            timeout_s: float) -> subprocess.CompletedProcess[str]:
        """Run `argv` on `host` to its end."""
        return subprocess.run(["ip", "netns", "exec", host, *argv], env=env, text=True,
                              capture_output=True, timeout=timeout_s)

    def __exit__(self, *_exc: object) -> None:
        for ns in reversed(self._made):  # removing a namespace removes its end of the veth
            _ip("netns", "del", ns)
        self._made.clear()
