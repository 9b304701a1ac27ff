"""The README's two set-up commands and CI: CI runs the README's test command as written."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _readme_commands():
    text = (ROOT / "README.md").read_text()
    block = text.split("```bash\n", 1)[1].split("```", 1)[0]
    return [line for line in block.splitlines() if line.strip()]


def test_ci_runs_the_readme_test_command_as_written():
    install, tests = _readme_commands()
    ci = [line.strip() for line in (ROOT / ".ci" / "run").read_text().splitlines()]
    assert tests in ci, (tests, ci)


def test_both_commands_work_in_one_virtual_environment():
    # PEP 668: a system Python (Debian, Ubuntu) refuses pip outside a venv, so each command
    # creates (or, run again, reuses) .venv and runs pip, gearpair and pytest from it.
    for command in _readme_commands():
        assert command.startswith("python3 -m venv .venv && .venv/bin/python -m pip install -e "), command
        assert " python -m" not in command.replace(".venv/bin/python -m", ""), command
