"""Version checks between an extension point and the extensions written against it."""

from __future__ import annotations

from packaging.version import Version


class PluginException(Exception):  # noqa: N818 - the name launch_ros's users catch
    """An extension does not fit the extension point it is loaded into."""


def get_upper_bound_caret_version(version: Version) -> Version:
    """Return the first version a caret range `^version` excludes (^1.2 → 2.0.0, ^0.3 → 0.4.0)."""
    parts = [int(p) for p in version.base_version.split(".")[:2]]
    major, minor = (parts + [0, 0])[:2]
    # Below 1.0 the minor number is the breaking one, as in npm's caret ranges.
    return Version(f"{major + 1}.0.0" if major > 0 else f"0.{minor + 1}.0")


def satisfies_version(version: str, caret_range: str) -> None:
    """Raise PluginException unless extension point `version` lies in `caret_range` ('^1.0')."""
    if not caret_range.startswith("^"):
        raise PluginException(f"version range '{caret_range}' is not a caret range ('^X.Y')")
    point = Version(version)
    wanted = Version(caret_range[1:])
    if point < wanted:
        raise PluginException(
            f"Extension point is too old ({point}), the extension requires '{wanted}'"
        )
    if point >= get_upper_bound_caret_version(wanted):
        raise PluginException(
            f"Extension point is newer ({point}), than what the extension supports '{wanted}'"
        )
