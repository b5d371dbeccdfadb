"""Zenoh key expressions of topics and services, as rmw_zenoh builds them."""

from __future__ import annotations


def strip_slashes(name: str) -> str:
    """Return `name` without one leading and one trailing '/' (rmw's strip_slashes)."""
    if name.startswith("/"):
        name = name[1:]
    if name.endswith("/"):
        name = name[:-1]
    return name


def data_key(domain_id: int, fq_name: str, dds_type: str, type_hash: str) -> str:
    """Return `<domain>/<fq_name>/<dds_type>/<type_hash>`, the key samples and queries use."""
    return f"{domain_id}/{strip_slashes(fq_name)}/{dds_type}/{type_hash}"


def any_type_key(domain_id: int, fq_name: str) -> str:
    """Return the key that matches `fq_name` with any type, to notice type mismatches."""
    return f"{domain_id}/{strip_slashes(fq_name)}/*/*"


def type_of_key(key: str) -> tuple[str, str]:
    """Return (dds_type, type_hash), the last two chunks of a data key."""
    head, _, type_hash = key.rpartition("/")
    return head.rpartition("/")[2], type_hash
