"""Fixtures: a real graspga-server process per test on its own domain, the graspga CLI as a user
runs it, and a scratch run database."""

from __future__ import annotations

import itertools
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

BUILD = Path(os.environ.get("GRASPGA_BUILD_DIR", Path(__file__).resolve().parents[3] / "build"))
SERVER_BIN = BUILD / "bin" / "graspga-server"
VENV_CLI = Path(__file__).resolve().parents[3] / ".venv" / "bin" / "graspga"

# Domains 20-99, distinct per test and per pytest process (CI may run suites side by side); the
# C++ suites use 100-199, and ctest runs this suite beside them.
_domains = itertools.count((os.getpid() % 8) * 10)


def cli_command() -> list[str]:
    """The installed console script if the venv exists, else the staged package."""
    if os.environ.get("GRASPGA_CLI"):
        return os.environ["GRASPGA_CLI"].split()
    if VENV_CLI.exists():
        return [str(VENV_CLI)]
    return [sys.executable, "-m", "graspga"]


class Server:
    def __init__(self, domain: int, *extra: str):
        self.domain = domain
        self.process = subprocess.Popen(
            [str(SERVER_BIN), "--domain", str(domain), *extra], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()


@pytest.fixture
def domain() -> int:
    return 20 + next(_domains) % 80


@pytest.fixture
def server(domain):
    s = Server(domain)
    yield s
    s.stop()


@pytest.fixture
def db(tmp_path) -> Path:
    return tmp_path / "runs.sqlite"


def run_cli(*args: str, timeout: float = 120, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run([*cli_command(), *args], capture_output=True, text=True, timeout=timeout, **kwargs)


def wait_until(predicate, timeout: float = 30.0, interval: float = 0.05) -> bool:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(interval)
    return False


def database_at_version(path: Path, version: int) -> Path:
    """A run database as graspga wrote it at schema ``version`` (its first migrations only)."""
    import sqlite3

    from graspga import recorder

    with sqlite3.connect(path) as connection:
        for script in recorder.MIGRATIONS[:version]:
            connection.executescript(script)
        connection.execute("CREATE TABLE schema_version (version INTEGER NOT NULL)")
        connection.execute("INSERT INTO schema_version VALUES (?)", (version,))
    return path
