"""The type store's data on disk: what building a store computes, kept between processes.

Building a store parses every interface file, asks rosbags for its Jazzy tables and hashes every
type; a command that prints one message would spend most of its start-up doing so. All of it
depends only on its inputs, so it is kept in the user's cache folder (``$XDG_CACHE_HOME/ar4sim``,
else ``~/.cache/ar4sim``; ``AR4SIM_CACHE_DIR`` moves it, ``AR4SIM_CACHE_DIR=off`` turns it off),
one file per set of interface folders (and of users' package folders), with a fingerprint of
every input: Python, ar4sim's version and the code of ``ar4sim.msgs``, rosbags' code (any
install or upgrade rewrites it), and the name and content of every interface file. A file whose
fingerprint differs, or that cannot be read, is ignored and written anew; a write goes to a
temporary file first and is renamed into place, so processes that build at once never see half
a file.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import pickle
import sys
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import ar4sim

from .definitions import interface_paths, package_interface_paths
from .errors import DefinitionError

#: Names the cache folder; ``off`` turns the cache off.
CACHE_DIR_ENV = "AR4SIM_CACHE_DIR"
CACHE_OFF = "off"

# Bump when StoreData changes shape (the msgs code is in the fingerprint too, so this is a
# second line of defence for installs whose files keep their times).
_FORMAT = 1
_MSGS_DIR = Path(__file__).resolve().parent


@dataclass(frozen=True)
class StoreData:
    """Everything a TypeStore computes from its inputs: plain data, nothing made from it."""

    #: ``{type: (constants, fields)}`` of every message type, as rosbags registered it.
    definitions: dict[str, tuple[Any, Any]]
    #: Source text of every file-defined type and of each section of a .srv/.action.
    texts: dict[str, str]
    #: Field defaults, ``{type: {field: value}}``.
    defaults: dict[str, Mapping[str, Any]]
    #: ``{service: (request, response, event)}``.
    services: dict[str, tuple[str, str, str]]
    #: ``{action: (goal, result, feedback, send_goal, get_result, feedback_message)}``.
    actions: dict[str, tuple[str, str, str, str, str, str]]
    #: ``{name: "msg" | "srv" | "action"}`` of every known name.
    kinds: dict[str, str]
    #: The members rosidl hashes for each service and action type.
    composites: dict[str, list[tuple[str, Any]]]
    #: ``{name: RIHS01 hash}`` of every known name.
    hashes: dict[str, str]


@dataclass
class CacheStats:
    """What the caches of this process did: files read, builds without one, files written."""

    hits: int = 0
    misses: int = 0
    writes: int = 0


#: Counts for every StoreCache of this process (tests and diagnostics read them).
STATS = CacheStats()


def cache_folder(environ: Mapping[str, str] = os.environ) -> Path | None:
    """Return the folder the store cache lives in, None where it is turned off."""
    chosen = environ.get(CACHE_DIR_ENV, "")
    if chosen == CACHE_OFF:
        return None
    if chosen:
        return Path(chosen)
    # The XDG spec says a relative XDG_CACHE_HOME is to be ignored.
    xdg = environ.get("XDG_CACHE_HOME", "")
    base = Path(xdg) if os.path.isabs(xdg) else Path.home() / ".cache"
    return base / "ar4sim"


class StoreCache:
    """The cache file of one set of interface folders: load it if it is current, save it."""

    def __init__(
        self, roots: Sequence[Path], folder: Path | None = None, packages: Sequence[Path] = ()
    ) -> None:
        """Find the file for ``roots`` and package folders ``packages`` in ``folder``.

        ``folder`` defaults to :func:`cache_folder`.
        """
        folder = cache_folder() if folder is None else folder
        self.path: Path | None = None
        self._fingerprint: str | None = None
        self._roots: list[Path] = []
        self._packages: list[Path] = []
        if folder is None:
            return
        try:
            self._roots = [root.resolve() for root in roots]
            self._packages = [package.resolve() for package in packages]
        except (OSError, RuntimeError):  # a link loop: the build reports the folder, uncached
            return
        self._fingerprint = self._current()
        if self._fingerprint is None:
            return
        # One file per interface set, Python and environment, so that two virtual environments
        # (or two checkouts) do not overwrite each other's file at every start.
        where = "\0".join(
            [sys.prefix, sys.implementation.cache_tag, *map(str, self._roots)]
            + [f"package\0{package}" for package in self._packages]
        )
        key = hashlib.sha256(where.encode()).hexdigest()[:20]
        self.path = folder / f"store-{key}.pickle"

    def _current(self) -> str | None:
        """Return the fingerprint of the inputs as they are now, None where one is unreadable."""
        try:
            return _fingerprint(self._roots, self._packages)
        except (OSError, DefinitionError):
            # A folder that cannot be listed or read: the build reports it, uncached.
            return None

    def load(self) -> StoreData | None:
        """Return the data the file holds, None where it is absent, stale or unreadable."""
        data = self._read() if self.path is not None else None
        if data is None:
            STATS.misses += 1
        else:
            STATS.hits += 1
        return data

    def _read(self) -> StoreData | None:
        """Return the file's data if it was written for the inputs as they are now."""
        assert self.path is not None
        try:
            raw = self.path.read_bytes()
            fmt, fingerprint, data = pickle.loads(raw)
        except Exception:  # noqa: BLE001 - a damaged file can fail in many ways; it is rebuilt
            return None
        if fmt != _FORMAT or fingerprint != self._fingerprint or not isinstance(data, StoreData):
            return None
        return data

    def save(self, data: StoreData) -> None:
        """Write ``data`` to the file, atomically; a failure leaves the cache as it was."""
        # Inputs that changed while the store was built would file new data under old names.
        if self.path is None or self._current() != self._fingerprint:
            return
        import tempfile  # only a build without a cache writes; its import is not small

        folder = self.path.parent
        temp = None
        try:
            folder.mkdir(parents=True, exist_ok=True, mode=0o700)
            raw = pickle.dumps((_FORMAT, self._fingerprint, data), pickle.HIGHEST_PROTOCOL)
            handle, temp = tempfile.mkstemp(dir=folder, prefix=".store-", suffix=".tmp")
            with os.fdopen(handle, "wb") as out:
                out.write(raw)
            os.replace(temp, self.path)
            temp = None
            STATS.writes += 1
        except Exception:  # noqa: BLE001 - the cache is a shortcut; not writing it is no error
            pass
        finally:
            if temp is not None:
                with contextlib.suppress(OSError):
                    os.unlink(temp)


def _fingerprint(roots: Sequence[Path], packages: Sequence[Path] = ()) -> str:
    """Return the hash of every input of a store built from ``roots`` and ``packages``."""
    digest = hashlib.sha256()
    for part in (str(_FORMAT), sys.version, sys.implementation.cache_tag, ar4sim.__version__):
        digest.update(part.encode() + b"\0")
    for code in _code_files():
        stat = os.stat(code)
        digest.update(f"{code}\0{stat.st_size}\0{stat.st_mtime_ns}\0".encode())
    listed = [(f"root\0{root}", interface_paths(root)) for root in roots]
    listed += [(f"package\0{package}", package_interface_paths([package])) for package in packages]
    for where, paths in listed:
        digest.update(f"{where}\0".encode())
        for _, path in paths:
            # Contents, not times: a file rewritten within one tick of the clock keeps its time.
            content = path.read_bytes()
            digest.update(f"{path}\0{len(content)}\0".encode() + content)
    return digest.hexdigest()


def _code_files() -> list[str]:
    """Return the source files whose code decides what a store holds: ours and rosbags'."""
    import rosbags.interfaces
    import rosbags.typesys

    typesys = os.path.dirname(rosbags.typesys.__file__ or "")
    interfaces = os.path.dirname(rosbags.interfaces.__file__ or "")
    folders = [str(_MSGS_DIR), typesys, os.path.join(typesys, "stores"), interfaces]
    return sorted(_python_files(folders))


def _python_files(folders: Iterable[str]) -> Iterable[str]:
    """Yield the .py files directly in each of ``folders``."""
    for folder in folders:
        with contextlib.suppress(OSError), os.scandir(folder) as entries:
            yield from (entry.path for entry in entries if entry.name.endswith(".py"))
