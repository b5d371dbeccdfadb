"""`ar4sim pkg`: list, prefix, executables and xml, with the syntax and output of ros2 pkg."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from ar4sim.packages.index import (
    PackageNotFoundError,
    get_package_prefix,
    get_package_share_directory,
    get_packages_with_prefixes,
)

if TYPE_CHECKING:
    from ar4sim.nodes.registry import ExecutableRegistry


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the `pkg` verb and its sub-verbs."""
    parser = sub.add_parser("pkg", help="find packages and what they hold (as `ros2 pkg`)")
    verbs = parser.add_subparsers(dest="pkg_verb", metavar="SUBVERB")

    listing = verbs.add_parser("list", help="output the names of every package found")
    listing.set_defaults(func=_list)

    prefix = verbs.add_parser("prefix", help="output the prefix path of a package")
    prefix.add_argument("package_name", help="the package name")
    prefix.add_argument(
        "--share", action="store_true", help="output the share folder of the package instead"
    )
    prefix.set_defaults(func=_prefix)

    executables = verbs.add_parser("executables", help="output the executables of packages")
    executables.add_argument("package_name", nargs="?", help="only this package's executables")
    executables.add_argument(
        "--full-path", action="store_true",
        help="also output what runs: the entry point, or the installed file",
    )
    executables.set_defaults(func=_executables)

    xml = verbs.add_parser("xml", help="output the package.xml of a package")
    xml.add_argument("package_name", help="the package name")
    xml.add_argument("-t", "--tag", help="only the text of the elements with this tag")
    xml.set_defaults(func=_xml)

    parser.set_defaults(func=lambda args: _usage(parser))


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 2


def _not_found(exc: PackageNotFoundError) -> int:
    print(str(exc), file=sys.stderr)
    return 1


def _list(args: argparse.Namespace) -> int:
    for name in sorted(get_packages_with_prefixes()):
        print(name)
    return 0


def _prefix(args: argparse.Namespace) -> int:
    try:
        if args.share:
            print(get_package_share_directory(args.package_name))
        else:
            print(get_package_prefix(args.package_name))
    except PackageNotFoundError as exc:
        return _not_found(exc)
    return 0


def _executables(args: argparse.Namespace) -> int:
    from ar4sim.nodes.catalog import default_registry

    found = get_packages_with_prefixes()
    if args.package_name is not None:
        try:
            found = {args.package_name: get_package_prefix(args.package_name)}
        except PackageNotFoundError as exc:
            return _not_found(exc)
    registry = default_registry()
    for package, prefix in sorted(found.items()):
        for name, target in _executables_of(registry, package, prefix):
            print(f"{package} {name} {target}" if args.full_path else f"{package} {name}")
    return 0


def _executables_of(
    registry: ExecutableRegistry, package: str, prefix: Path
) -> list[tuple[str, str]]:
    """Return (name, entry point or file) of what `ar4sim run package NAME` runs, by name."""
    found: dict[str, str] = {}
    # `ar4sim run` tries an installed `lib/<package>/NAME` only where the registry has no NAME.
    installed = prefix / "lib" / package
    if installed.is_dir():
        for path in installed.iterdir():
            if path.is_file() and os.access(path, os.X_OK):
                found[path.name] = str(path)
    for name in registry.executables(package):
        found[name] = registry.get(package, name).target
    return sorted(found.items())


def _xml(args: argparse.Namespace) -> int:
    import xml.etree.ElementTree as ET

    try:
        path = get_package_share_directory(args.package_name) / "package.xml"
    except PackageNotFoundError as exc:
        return _not_found(exc)
    if not path.is_file():
        print(
            f"package '{args.package_name}' has no package.xml (looked for {path})", file=sys.stderr
        )
        return 1
    text = path.read_text(encoding="utf-8")
    if args.tag is None:
        print(text, end="" if text.endswith("\n") else "\n")
        return 0
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        print(f"{path}: not well-formed XML ({exc})", file=sys.stderr)
        return 1
    for element in root.iter(args.tag):
        print((element.text or "").strip())
    return 0
