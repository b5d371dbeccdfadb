"""`ar4sim pkg`: list, prefix, executables and xml, with the syntax and output of ros2 pkg."""

from __future__ import annotations

import argparse
import sys

from ar4sim.packages.index import (
    PackageNotFoundError,
    get_package_prefix,
    get_package_share_directory,
    get_packages_with_prefixes,
)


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
        "--full-path", action="store_true", help="output the entry point instead of the package"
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

    registry = default_registry()
    if args.package_name is not None:
        try:
            get_package_prefix(args.package_name)
        except PackageNotFoundError as exc:
            if args.package_name not in registry.packages():
                return _not_found(exc)
        packages = [args.package_name]
    else:
        packages = registry.packages()
    for package in packages:
        for name in registry.executables(package):
            if args.full_path:
                print(f"{package} {name} {registry.get(package, name).target}")
            else:
                print(f"{package} {name}")
    return 0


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
