"""Helpers for launch tests: run a description in-process and capture what it prints."""

from __future__ import annotations

import io
from collections.abc import Callable
from pathlib import Path

import pytest

from ar4sim.launch.execution.runtime import RunOptions
from ar4sim.launch.launch_description import LaunchDescription
from ar4sim.launch.launch_description_entity import LaunchDescriptionEntity
from ar4sim.launch.launch_service import LaunchService
from ar4sim.nodes.registry import ExecutableRegistry

Runner = Callable[..., tuple[int, str]]


@pytest.fixture
def run_launch(tmp_path: Path) -> Runner:
    """Return a function that runs entities in a LaunchService: (exit code, screen text)."""

    def run(
        *entities: LaunchDescriptionEntity,
        processes: bool = False,
        timeouts_s: float = 2.0,
        arguments: list[tuple[str, str]] | None = None,
        registry: ExecutableRegistry | None = None,
    ) -> tuple[int, str]:
        screen = io.StringIO()
        service = LaunchService(
            screen=screen,
            log_dir=tmp_path / "log",
            registry=registry,
            options=RunOptions(
                processes=processes, sigterm_timeout_s=timeouts_s, sigkill_timeout_s=timeouts_s
            ),
        )
        for name, value in arguments or []:
            service.context.launch_configurations[name] = value
        service.include_launch_description(LaunchDescription(list(entities)))
        code = service.run()
        return code, screen.getvalue()

    return run


@pytest.fixture
def repo_root() -> Path:
    """Return the repository root."""
    return Path(__file__).resolve().parents[2]
