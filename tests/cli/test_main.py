"""The `ar4sim` entry point: a command builds its own verb's parser only, and says the same."""

from __future__ import annotations

import subprocess
import sys

import pytest

from ar4sim.cli.main import VERBS, build_parser


def _help(argv: list[str], verbs: tuple[str, ...], capsys: pytest.CaptureFixture[str]) -> str:
    with pytest.raises(SystemExit):
        build_parser(verbs).parse_args(argv)
    out: str = capsys.readouterr().out
    return out


@pytest.mark.parametrize("verb", VERBS)
def test_a_verb_alone_reads_as_among_all(verb: str, capsys: pytest.CaptureFixture[str]) -> None:
    word = verb.replace("_", "-")
    assert _help([word, "--help"], (verb,), capsys) == _help([word, "--help"], VERBS, capsys)


def test_a_command_imports_only_its_verb_and_no_metadata() -> None:
    script = (
        "import contextlib, io, sys\n"
        "from ar4sim.cli.main import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    main(['interface', 'show', 'std_msgs/msg/String'])\n"
        "print(sorted(m for m in sys.modules if m.startswith('ar4sim.cli.')))\n"
        "print('importlib.metadata' in sys.modules)\n"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=60, check=True)
    modules, metadata = done.stdout.splitlines()
    assert modules == str(["ar4sim.cli._graph", "ar4sim.cli.interface", "ar4sim.cli.main"])
    assert metadata == "False"


def test_a_mistyped_verb_lists_every_verb() -> None:
    done = subprocess.run([sys.executable, "-m", "ar4sim", "record_video"], capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 2
    assert "invalid choice: 'record_video'" in done.stderr and "'record-video'" in done.stderr
