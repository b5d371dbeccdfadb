"""Run the real xacro on a file: as a library call in this process, or as its own process.

The subprocess form is what a launch file's `Command([FindExecutable("xacro"), ...])` runs; both
resolve `$(find pkg)` through `ament_index_python`, which ar4sim answers from its package index.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import threading
from collections.abc import Mapping
from pathlib import Path

from ar4sim.description.errors import DescriptionFileError, MalformedDescriptionError, XacroError

# xacro keeps its state (file stack, arguments, includes) in module globals, so two documents
# must never be processed at once in one process.
_XACRO_LOCK = threading.Lock()
_MISSING_ARG = re.compile(r"Undefined substitution argument (\S+)")


def xacro_executable() -> str:
    """Return the path of the `xacro` program: beside this Python first, then on PATH."""
    beside = Path(sys.executable).parent / "xacro"
    if beside.is_file() and os.access(beside, os.X_OK):
        return str(beside)
    found = shutil.which("xacro")
    if found is None:
        raise XacroError(
            "the xacro program was not found beside "
            f"{sys.executable} nor on PATH; install it with `pip install xacro`"
        )
    return found


def xacro_command(path: str | Path, mappings: Mapping[str, str] | None = None) -> list[str]:
    """Return the argv that runs xacro on `path` with `name:=value` arguments."""
    args = [f"{k}:={v}" for k, v in (mappings or {}).items()]
    return [xacro_executable(), str(path), *args]


def _check_file(path: Path) -> None:
    if not path.is_file():
        raise DescriptionFileError(
            "xacro file not found (give the path of an existing .xacro or .urdf file)", str(path)
        )


def _explain(message: str) -> str:
    missing = _MISSING_ARG.search(message)
    if missing:
        name = missing.group(1)
        return (
            f"xacro argument '{name}' is required and was not given; pass it as {name}:=VALUE"
            f" ({message.strip()})"
        )
    return message.strip()


def process_xacro(path: str | Path, mappings: Mapping[str, str] | None = None) -> str:
    """Return the XML that xacro makes of `path` with `mappings`, run in this process."""
    import xml.parsers.expat

    import xacro

    file = Path(path).resolve()
    _check_file(file)
    with _XACRO_LOCK:
        try:
            doc = xacro.process_file(str(file), mappings=dict(mappings or {}))
            text: str = doc.toprettyxml(indent="  ")
        except xml.parsers.expat.ExpatError as exc:
            where = xacro.filestack[-1] if xacro.filestack else str(file)
            raise MalformedDescriptionError(
                f"not well-formed XML ({xml.parsers.expat.ErrorString(exc.code)})",
                str(where or file),
                exc.lineno,
            ) from exc
        except Exception as exc:  # xacro raises XacroException, KeyError, NameError, OSError ...
            where = xacro.filestack[-1] if xacro.filestack else str(file)
            raise XacroError(_explain(str(exc) or repr(exc)), str(where or file)) from exc
        finally:
            # xacro appends every included file here and never clears it.
            xacro.all_includes = []
    return text


def run_xacro(
    path: str | Path,
    mappings: Mapping[str, str] | None = None,
    timeout_s: float = 60.0,
    environ: Mapping[str, str] | None = None,
) -> str:
    """Return the XML that the xacro program prints for `path`, run as its own process."""
    file = Path(path)
    _check_file(file)
    argv = xacro_command(file, mappings)
    try:
        done = subprocess.run(
            argv,
            capture_output=True,
            text=True,
            timeout=timeout_s,
            env=dict(os.environ if environ is None else environ),
            check=False,
        )
    except subprocess.TimeoutExpired as exc:
        raise XacroError(f"xacro did not finish within {timeout_s} s", str(file)) from exc
    if done.returncode != 0:
        detail = done.stderr.strip() or f"exit status {done.returncode}"
        raise XacroError(_explain(detail), str(file))
    return done.stdout
