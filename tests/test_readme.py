"""The README's console blocks say what the commands print: each command shown with its output
is run (from a fresh folder) and its output compared line by line, wall times aside. A command
whose output the README cuts short ("...") or shows none of is not run here."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"
#: What differs from one run to the next and is no part of what the README promises.
WALL_TIMES = (re.compile(r"\d+(\.\d+)? s wall"), re.compile(r"\d+\.\d+ ms$"))


def _shown() -> list[tuple[str, list[str]]]:
    """(command, output lines) of every command in a console block shown with its whole output."""
    blocks = re.findall(r"```console\n(.*?)```", README.read_text(), re.S)
    found = []
    for block in blocks:
        command, output = None, []
        for line in block.splitlines() + ["$ "]:
            if line.startswith("$ "):
                if command and output and not any(o.rstrip().endswith("...") for o in output):
                    found.append((command, output))
                command, output = line[2:].split("  #")[0].split(" # ")[0].strip(), []
            else:
                output.append(line)
    return found


def _plain(lines: list[str]) -> list[str]:
    out = []
    for line in lines:
        for pattern in WALL_TIMES:
            line = pattern.sub("(wall time)", line)
        out.append(line.rstrip())
    return out


SHOWN = _shown()


def test_the_readme_shows_commands_with_their_output() -> None:
    assert [c.split()[1] for c, _ in SHOWN] == ["bread_island", "robot"]


@pytest.mark.parametrize("command, output", SHOWN, ids=[c.split()[1] for c, _ in SHOWN])
def test_a_readme_console_block_is_what_the_command_prints(command: str, output: list[str], tmp_path: Path) -> None:
    words = shlex.split(command)
    assert words[0] == ".venv/bin/bt-run"
    ran = subprocess.run([sys.executable, "-m", "cutpour.faces.cli", *words[1:]], capture_output=True, text=True,
                         cwd=tmp_path, timeout=600)
    assert ran.returncode == 0, ran.stderr
    assert _plain(ran.stdout.splitlines()) == _plain(output)
