"""What a picture shows: where its yellow (AR4-coloured) pixels are."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Blob:
    """A run of picture columns holding yellow pixels: first and last column, pixel count."""

    first: int
    last: int
    pixels: int

    @property
    def centre(self) -> float:
        """Return the middle column."""
        return (self.first + self.last) / 2


def yellow_mask(image: np.ndarray) -> np.ndarray:
    """Return where a picture is yellow: red and green high, blue well below both (any shade)."""
    rgb = image[..., :3].astype(int)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return (r > 60) & (g > 50) & (b < 0.75 * np.minimum(r, g)) & (np.abs(r - g) < 0.35 * r)


def yellow_blobs(image: np.ndarray, min_gap: int = 20, min_pixels: int = 200) -> list[Blob]:
    """Return the yellow column runs split by gaps of at least `min_gap` columns, left to right."""
    counts = yellow_mask(image).sum(axis=0)
    columns = np.nonzero(counts)[0]
    blobs: list[Blob] = []
    if columns.size == 0:
        return blobs
    start = prev = int(columns[0])
    for column in (*columns[1:].tolist(), None):
        if column is not None and column - prev < min_gap:
            prev = column
            continue
        pixels = int(counts[start:prev + 1].sum())
        if pixels >= min_pixels:
            blobs.append(Blob(start, prev, pixels))
        if column is not None:
            start = prev = column
    return blobs


def blob_rows(image: np.ndarray, blob: Blob) -> tuple[int, int]:
    """Return the first and last picture row holding yellow pixels in a blob's columns."""
    rows = np.nonzero(yellow_mask(image)[:, blob.first:blob.last + 1].any(axis=1))[0]
    return int(rows[0]), int(rows[-1])
