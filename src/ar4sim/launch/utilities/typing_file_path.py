"""The type of a file-system path argument, as launch's API names it."""

from __future__ import annotations

import os
from typing import TypeVar

FilePath = TypeVar("FilePath", str, bytes, os.PathLike)  # type: ignore[type-arg]
"""A path given as text, bytes or a path-like object."""
