"""The ten statistics per feature that policies normalise with (`meta/stats.json`).

ACT uses mean/std, Diffusion min/max, pi05 the quantiles, so every feature gets all ten.
Vectors get one value per entry; a camera gets one per channel, shaped (3, 1, 1), on the
[0, 1] scale, from a sample of its frames. Episodes are summarised one by one and merged:
min, max, count, mean and std merge exactly; quantiles merge as the count-weighted mean of
the episodes' quantiles, as lerobot does (an approximation of the pooled quantile).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np

STAT_NAMES = ("min", "max", "mean", "std", "count", "q01", "q10", "q50", "q90", "q99")
QUANTILES = {"q01": 0.01, "q10": 0.10, "q50": 0.50, "q90": 0.90, "q99": 0.99}

IMAGE_SAMPLE_FRAMES = 100
"""Frames of an episode a camera's statistics look at, at most (evenly spread)."""
IMAGE_SAMPLE_SIDE = 128
"""Pixels per side a sampled frame is thinned to, at most, before its statistics."""

Stats = dict[str, np.ndarray]


def vector_stats(values: np.ndarray) -> Stats:
    """Return the ten statistics of `values` (frames x entries), one value per entry."""
    data = np.asarray(values, dtype=np.float64)
    if data.ndim == 1:
        data = data[:, None]
    if data.shape[0] == 0:
        raise ValueError("statistics of no frames")
    stats: Stats = {
        "min": data.min(axis=0),
        "max": data.max(axis=0),
        "mean": data.mean(axis=0),
        "std": data.std(axis=0),
        "count": np.array([data.shape[0]], dtype=np.int64),
    }
    for name, q in QUANTILES.items():
        stats[name] = np.quantile(data, q, axis=0)
    return stats


def sample_indices(length: int, most: int = IMAGE_SAMPLE_FRAMES) -> list[int]:
    """Return up to `most` frame indices spread evenly over `length` frames."""
    if length <= most:
        return list(range(length))
    return sorted({round(i) for i in np.linspace(0, length - 1, most)})


def image_stats(frames: Iterable[np.ndarray], frame_count: int) -> Stats:
    """Return per-channel statistics of RGB frames (H x W x 3, uint8) on the [0, 1] scale.

    `count` is `frame_count`, the episode's frames, though only the given sample is read.
    """
    pixels = []
    for frame in frames:
        step = max(1, max(frame.shape[0], frame.shape[1]) // IMAGE_SAMPLE_SIDE)
        pixels.append(frame[::step, ::step].reshape(-1, 3))
    if not pixels:
        raise ValueError("statistics of no frames")
    stats = vector_stats(np.concatenate(pixels).astype(np.float64) / 255.0)
    shaped = {name: value.reshape(3, 1, 1) for name, value in stats.items() if name != "count"}
    shaped["count"] = np.array([frame_count], dtype=np.int64)
    return shaped


def merge(parts: Sequence[Mapping[str, np.ndarray]]) -> Stats:
    """Return the statistics of several episodes together (see the module note on quantiles)."""
    if not parts:
        raise ValueError("merging no statistics")
    counts = np.array([float(p["count"][0]) for p in parts])
    total = counts.sum()
    # Weights broadcast over each statistic's own shape: (entries,) or (3, 1, 1).
    shape = (-1,) + (1,) * np.asarray(parts[0]["mean"]).ndim
    weights = (counts / total).reshape(shape)
    means = np.stack([p["mean"] for p in parts])
    mean = (weights * means).sum(axis=0)
    stds = np.stack([p["std"] for p in parts])
    variance = (weights * (stds**2 + (means - mean) ** 2)).sum(axis=0)
    merged: Stats = {
        "min": np.min(np.stack([p["min"] for p in parts]), axis=0),
        "max": np.max(np.stack([p["max"] for p in parts]), axis=0),
        "mean": mean,
        "std": np.sqrt(variance),
        "count": np.array([int(total)], dtype=np.int64),
    }
    for name in QUANTILES:
        merged[name] = (weights * np.stack([p[name] for p in parts])).sum(axis=0)
    return merged


def to_json(stats: Mapping[str, Mapping[str, np.ndarray]]) -> dict[str, dict[str, Any]]:
    """Return feature → stat → nested lists, as `stats.json` holds them."""
    return {
        feature: {name: np.asarray(values[name]).tolist() for name in STAT_NAMES}
        for feature, values in stats.items()
    }


def from_json(value: Mapping[str, Mapping[str, Any]]) -> dict[str, Stats]:
    """Return `stats.json`'s content as arrays (the inverse of `to_json`)."""
    return {
        feature: {
            name: np.asarray(v, dtype=np.int64 if name == "count" else np.float64)
            for name, v in values.items()
        }
        for feature, values in value.items()
    }
