"""Securing the router's links: TLS, users with passwords, and what remote hosts may command.

ROS 2 graphs usually run open. Zenoh can do better on the router that hosts join through:

- *TLS* on its `tls/…` endpoints, from certificate files (`make_test_certificates` writes a
  self-signed authority and a router certificate for trying it out);
- *users*: a file of `user:password` lines; a process joins only with one of them
  (`AR4SIM_USER`/`AR4SIM_PASSWORD` on its side);
- *access control* (`AccessPolicy`): a small YAML file naming the ROS names remote hosts may
  command; they read everything else. Processes on the router's own host (plain TCP over the
  loopback interface) may do anything.

Everything is rendered into Zenoh's own configuration (`transport/link/tls`,
`transport/auth/usrpwd`, `access_control`), which Zenoh enforces on each message.
"""

from __future__ import annotations

import datetime
import ipaddress
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ar4sim.graph.transport import TransportError

LOOPBACK_INTERFACE = "lo"

# What a remote subject may always do: declare what it reads, take part in discovery, serve
# its own services, and get replies and samples back.
_READ_INGRESS = ("declare_subscriber", "declare_liveliness_subscriber", "liveliness_query",
                 "liveliness_token", "declare_queryable", "reply")
_READ_EGRESS = ("put", "delete", "reply", "liveliness_token", "declare_subscriber",
                "declare_queryable", "declare_liveliness_subscriber", "query",
                "liveliness_query")
_COMMAND = ("put", "delete", "query")
# Services that only read: parameters, controllers and hardware listings, lifecycle state,
# late-joining readers' queries of publishers' caches (transient local topics).
READ_ONLY_SERVICES = ("get_parameters", "list_parameters", "describe_parameters",
                      "get_parameter_types", "list_controllers", "list_controller_types",
                      "list_hardware_interfaces", "list_hardware_components", "get_state",
                      "get_available_states", "get_available_transitions", "@adv")


def ros_pattern_to_keys(pattern: str) -> list[str]:
    """Return the key expressions of every domain that a ROS name pattern covers.

    `/right/**` covers `<domain>/right/<anything>`; `/left/joint_trajectory_controller/**` the
    trajectory controller's topics, services and actions alone.
    """
    name = pattern.strip()
    if not name.startswith("/") or name == "/":
        raise TransportError(
            f"access control: {pattern!r} is not an absolute ROS name pattern "
            "(e.g. '/right/**' or '/left/joint_trajectory_controller/**')")
    chunks = name.strip("/").split("/")
    for chunk in chunks:
        if not chunk or any(c in chunk for c in "?#$ "):
            raise TransportError(
                f"access control: {pattern!r} has an empty or invalid part {chunk!r}; parts "
                "are names, '*' (one part) or '**' (any number)")
    keys = ["*/" + "/".join(chunks)]
    if chunks[-1] != "**":
        keys.append(keys[0] + "/**")  # the name's own type and hash chunks follow it
    return keys


@dataclass(frozen=True)
class AccessPolicy:
    """Remote hosts read everything and command only `command` (ROS name patterns)."""

    command: tuple[str, ...] = ()
    local_interfaces: tuple[str, ...] = (LOOPBACK_INTERFACE,)
    source: str = "access control"

    @classmethod
    def from_file(cls, path: str | Path) -> AccessPolicy:
        """Read a policy file: `command: [/right/**, …]`, optionally `local_interfaces`."""
        import yaml

        file = Path(path)
        try:
            data = yaml.safe_load(file.read_text())
        except OSError as exc:
            raise TransportError(f"access control file {file}: {exc.strerror}") from exc
        except yaml.YAMLError as exc:
            mark = getattr(exc, "problem_mark", None)
            where = f":{mark.line + 1}" if mark is not None else ""
            raise TransportError(f"access control file {file}{where}: not YAML: {exc}") from exc
        if not isinstance(data, dict) or set(data) - {"command", "local_interfaces"}:
            raise TransportError(
                f"access control file {file}: expected a mapping with 'command' (a list of ROS "
                f"name patterns remote hosts may command) and optionally 'local_interfaces'; "
                f"got {data!r}")
        command = data.get("command") or []
        local = data.get("local_interfaces") or [LOOPBACK_INTERFACE]
        for key, value in (("command", command), ("local_interfaces", local)):
            if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
                raise TransportError(f"access control file {file}: '{key}' must be a list of "
                                     f"strings, got {value!r}")
        policy = cls(tuple(command), tuple(local), f"access control file {file}")
        policy.zenoh_access_control()  # every pattern checked now
        return policy

    def zenoh_access_control(self) -> dict[str, Any]:
        """Return Zenoh's `access_control` section for this policy."""
        command_keys = [k for p in self.command for k in ros_pattern_to_keys(p)]
        read_keys = [f"**/{service}/**" for service in READ_ONLY_SERVICES]
        # `**` matches no chunk that starts with '@' (Zenoh's verbatim chunks): the graph's
        # liveliness tokens and the publishers' caches are named on their own.
        everything = ["**", "@ros2_lv/**", "**/@adv/**"]
        rules: list[dict[str, Any]] = [
            {"id": "local", "permission": "allow", "flows": ["ingress", "egress"],
             "messages": sorted({*_READ_INGRESS, *_READ_EGRESS, *_COMMAND}),
             "key_exprs": everything},
            {"id": "read", "permission": "allow", "flows": ["ingress"],
             "messages": list(_READ_INGRESS), "key_exprs": everything},
            {"id": "receive", "permission": "allow", "flows": ["egress"],
             "messages": list(_READ_EGRESS), "key_exprs": everything},
            {"id": "read-services", "permission": "allow", "flows": ["ingress"],
             "messages": ["query"], "key_exprs": read_keys},
        ]
        if command_keys:
            rules.append({"id": "command", "permission": "allow", "flows": ["ingress"],
                          "messages": list(_COMMAND), "key_exprs": command_keys})
        remote_rules = ["read", "receive", "read-services"] + (["command"] if command_keys
                                                                else [])
        return {
            "enabled": True,
            "default_permission": "deny",
            "rules": rules,
            # On the router's host, processes come over plain TCP on loopback; a TLS link or
            # another interface is remote. Subject fields must all match; no field matches all.
            "subjects": [{"id": "local", "interfaces": list(self.local_interfaces),
                          "link_protocols": ["tcp"]},
                         {"id": "anyone"}],
            "policies": [{"rules": ["local"], "subjects": ["local"]},
                         {"rules": remote_rules, "subjects": ["anyone"]}],
        }


def read_users(path: str | Path) -> dict[str, str]:
    """Return the `user:password` lines of a users file, checked."""
    file = Path(path)
    try:
        lines = file.read_text().splitlines()
    except OSError as exc:
        raise TransportError(f"users file {file}: {exc.strerror}") from exc
    users: dict[str, str] = {}
    for number, line in enumerate(lines, 1):
        text = line.strip()
        if not text:
            continue
        user, colon, password = text.partition(":")
        if not colon or not user or not password:
            # Zenoh reads the file itself and knows no comments: every line is a user.
            raise TransportError(f"users file {file}:{number}: expected 'user:password' (one "
                                 f"per line, no comments), got {text!r}")
        users[user] = password
    if not users:
        raise TransportError(f"users file {file}: no 'user:password' line")
    return users


@dataclass(frozen=True)
class RouterSecurity:
    """TLS, users and access control of a router."""

    tls_certificate: str | None = None
    tls_private_key: str | None = None
    users_file: str | None = None
    access: AccessPolicy | None = None

    def check(self, listen: Sequence[str]) -> None:
        """Raise TransportError for files missing or TLS settings without a `tls/` endpoint."""
        if (self.tls_certificate is None) != (self.tls_private_key is None):
            raise TransportError("TLS needs both --tls-certificate and --tls-private-key")
        for what, path in (("--tls-certificate", self.tls_certificate),
                           ("--tls-private-key", self.tls_private_key)):
            if path is not None and not Path(path).is_file():
                raise TransportError(f"{what} {path}: no such file")
        tls_endpoints = [e for e in listen if e.startswith("tls/")]
        if self.tls_certificate is not None and not tls_endpoints:
            raise TransportError(
                "a TLS certificate was given but no endpoint listens with TLS: add "
                "--listen tls/<host>:<port> (e.g. tls/0.0.0.0:7448)")
        if tls_endpoints and self.tls_certificate is None:
            raise TransportError(f"{tls_endpoints[0]} listens with TLS: give "
                                 "--tls-certificate and --tls-private-key")
        if self.users_file is not None:
            read_users(self.users_file)

    def entries(self) -> dict[str, Any]:
        """Return the Zenoh configuration entries (key path → value) of these settings."""
        out: dict[str, Any] = {}
        if self.tls_certificate is not None:
            out["transport/link/tls/listen_certificate"] = self.tls_certificate
            out["transport/link/tls/listen_private_key"] = self.tls_private_key
        if self.users_file is not None:
            out["transport/auth/usrpwd/dictionary_file"] = self.users_file
        if self.access is not None:
            out["access_control"] = self.access.zenoh_access_control()
        return out


def make_test_certificates(directory: str | Path, hosts: Sequence[str] = ("localhost",
                                                                             "127.0.0.1"),
                           days: int = 30) -> dict[str, Path]:
    """Write a self-signed authority and a router certificate for `hosts`; return the paths.

    For trying TLS out only: the authority's key is written beside the certificates.
    """
    from cryptography import x509
    from cryptography.hazmat.primitives import hashes, serialization
    from cryptography.hazmat.primitives.asymmetric import ec
    from cryptography.x509.oid import NameOID

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    now = datetime.datetime.now(datetime.UTC)
    ca_key = ec.generate_private_key(ec.SECP256R1())
    ca_name = x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, "ar4sim test authority")])
    ca = (x509.CertificateBuilder().subject_name(ca_name).issuer_name(ca_name)
          .public_key(ca_key.public_key()).serial_number(x509.random_serial_number())
          .not_valid_before(now - datetime.timedelta(minutes=5))
          .not_valid_after(now + datetime.timedelta(days=days))
          .add_extension(x509.BasicConstraints(ca=True, path_length=0), critical=True)
          .add_extension(x509.KeyUsage(digital_signature=True, key_cert_sign=True,
                                       crl_sign=True, content_commitment=False,
                                       key_encipherment=False, data_encipherment=False,
                                       key_agreement=False, encipher_only=False,
                                       decipher_only=False), critical=True)
          .sign(ca_key, hashes.SHA256()))
    names: list[x509.GeneralName] = []
    for host in hosts:
        try:
            names.append(x509.IPAddress(ipaddress.ip_address(host)))
        except ValueError:
            names.append(x509.DNSName(host))
    key = ec.generate_private_key(ec.SECP256R1())
    cert = (x509.CertificateBuilder()
            .subject_name(x509.Name([x509.NameAttribute(NameOID.COMMON_NAME, hosts[0])]))
            .issuer_name(ca_name).public_key(key.public_key())
            .serial_number(x509.random_serial_number())
            .not_valid_before(now - datetime.timedelta(minutes=5))
            .not_valid_after(now + datetime.timedelta(days=days))
            .add_extension(x509.SubjectAlternativeName(names), critical=False)
            .add_extension(x509.BasicConstraints(ca=False, path_length=None), critical=True)
            .sign(ca_key, hashes.SHA256()))
    pem = serialization.Encoding.PEM
    paths = {"ca": out / "ca.pem", "ca_key": out / "ca.key", "certificate": out / "router.pem",
             "private_key": out / "router.key"}
    paths["ca"].write_bytes(ca.public_bytes(pem))
    paths["certificate"].write_bytes(cert.public_bytes(pem))
    for which, private in (("ca_key", ca_key), ("private_key", key)):
        paths[which].write_bytes(private.private_bytes(
            pem, serialization.PrivateFormat.PKCS8, serialization.NoEncryption()))
        paths[which].chmod(0o600)
    return paths
