"""Where a URDF mesh filename points: `package://pkg/...`, `file:///...` or a plain path."""

from __future__ import annotations

from pathlib import Path
from urllib.parse import unquote, urlparse

from ar4sim.description.errors import DescriptionFileError
from ar4sim.packages.index import PackageNotFoundError, get_package_share_directory

MESH_SUFFIXES = (".stl", ".obj", ".msh")


def resolve_mesh(filename: str, base_dir: Path | None = None, source: str = "<string>") -> Path:
    """Return the existing file a URDF `<mesh filename>` names; raise DescriptionFileError."""
    if filename.startswith("package://"):
        package, _, rest = filename[len("package://"):].partition("/")
        try:
            path = get_package_share_directory(package) / rest
        except PackageNotFoundError as exc:
            raise DescriptionFileError(f"mesh '{filename}': {exc}", source) from exc
    elif filename.startswith("file://"):
        path = Path(unquote(urlparse(filename).path))
    else:
        path = Path(filename)
        if not path.is_absolute() and base_dir is not None:
            path = base_dir / path
    if path.suffix.lower() not in MESH_SUFFIXES:
        raise DescriptionFileError(
            f"mesh '{filename}' has a format MuJoCo cannot load; use one of "
            + ", ".join(MESH_SUFFIXES),
            source,
        )
    if not path.is_file():
        raise DescriptionFileError(
            f"mesh file not found: {path} (from <mesh filename='{filename}'>; with mesh_dir, the"
            " folder must hold one file per link, named like the link, e.g. link_1.stl)",
            source,
        )
    return path
