"""The child processes of `graspga serve`: the `graspga plan` runs it starts (POST /api/runs),
the `graspga ping` behind GET /api/server and the `graspga monitor --json` behind GET
/api/domain. The server itself holds no DDS entities; every child imports the graspga this
server was imported from."""

from __future__ import annotations

import collections
import json
import os
import signal
import subprocess
import sys
import threading
import time
import uuid
from http import HTTPStatus
from pathlib import Path
from typing import Any, Mapping

from .. import fields
from .common import RequestError
from .limits import (
    CANCEL_GRACE_S,
    DOMAIN_IDLE_S,
    DOMAIN_RETRY_S,
    DOMAIN_STDERR_LINES,
    LAUNCH_STDERR_LINES,
    MAX_RUNNING_LAUNCHES,
    PING_CACHE_S,
    PING_TIMEOUT_S,
)


def package_parent() -> Path:
    """Where `graspga` was imported from (the staged build/python, an install, ...): the
    `graspga plan` processes this server spawns import it from there too."""
    package = sys.modules.get(__name__.split(".")[0])
    file = getattr(package, "__file__", None)
    return Path(file).parent.parent if file else Path(__file__).parents[2]


PACKAGE_PARENT = package_parent()


class Launch:
    """One `graspga plan` child process; keeps the tail of its standard error."""

    def __init__(self, goal_id: str, command: list[str], process: subprocess.Popen):
        self.goal_id, self.command, self.process = goal_id, command, process
        self.stderr: collections.deque[str] = collections.deque(maxlen=LAUNCH_STDERR_LINES)
        self._reader = threading.Thread(target=self._drain, name=f"plan {goal_id[:8]}", daemon=True)
        self._reader.start()

    def _drain(self) -> None:
        assert self.process.stderr is not None
        for line in self.process.stderr:
            self.stderr.append(line.rstrip("\n"))
        self.process.wait()  # reaps the child as soon as it ends

    @property
    def running(self) -> bool:
        return self.process.poll() is None


class Launcher:
    """Starts and cancels runs as `plan_command plan ...` children."""

    def __init__(self, plan_command: list[str], db_path: Path, domain: int, action_name: str, security_args: list[str]):
        self.plan_command, self.db_path = plan_command, db_path
        self.domain, self.action_name = domain, action_name
        self.security_args = security_args  # ["--security", DIR] or none
        self._launches: dict[str, Launch] = {}
        self._lock = threading.Lock()

    def command(self, goal_id: str, params: Mapping[str, Any]) -> list[str]:
        command = [*self.plan_command, "plan", params["object"], "--db", str(self.db_path), "--goal-id", goal_id]
        command += fields.command_line({name: value for name, value in params.items() if name != "object"})
        dds = ["--domain", str(self.domain), "--action-name", self.action_name, *self.security_args]
        return command + dds + ["--quiet"]

    def start(self, params: Mapping[str, Any]) -> str:
        goal_id = str(uuid.uuid4())
        command = self.command(goal_id, params)
        with self._lock:
            running = sum(launch.running for launch in self._launches.values())
            if running >= MAX_RUNNING_LAUNCHES:
                raise RequestError(
                    HTTPStatus.TOO_MANY_REQUESTS,
                    f"{running} runs started here are still running; wait for one " "to finish or cancel it",
                )
            try:
                # A Ctrl-C meant for the server is not theirs: a session of their own.
                process = subprocess.Popen(command, **child_io(stdout=subprocess.DEVNULL, start_new_session=True))
            except OSError as error:
                raise RequestError(HTTPStatus.INTERNAL_SERVER_ERROR, f"cannot start '{command[0]}': {error}") from None
            self._launches[goal_id] = Launch(goal_id, command, process)
        return goal_id

    def get(self, goal_id: str | None) -> Launch | None:
        with self._lock:
            return self._launches.get(goal_id) if goal_id else None

    def running(self) -> list[Launch]:
        with self._lock:
            return [launch for launch in self._launches.values() if launch.running]

    def close(self) -> None:
        """Cancels every run still going (SIGINT, as Ctrl-C would) and waits for them."""
        with self._lock:
            launches = [launch for launch in self._launches.values() if launch.running]
        for launch in launches:
            interrupt(launch.process)
        deadline = time.monotonic() + CANCEL_GRACE_S
        for launch in launches:
            try:
                launch.process.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                launch.process.kill()
                launch.process.wait()


def interrupt(process: subprocess.Popen) -> None:
    try:
        process.send_signal(signal.SIGINT)
    except ProcessLookupError:
        pass


def child_io(**options: Any) -> dict[str, Any]:
    """subprocess options of every child: no standard input, text standard error read by this
    server, the environment that imports this graspga; ``options`` add or override."""
    return dict(
        stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, errors="replace", env=child_env(), **options
    )


def child_env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(PACKAGE_PARENT), env.get("PYTHONPATH")]))
    return env


class Availability:
    """Whether a planning service answers, from `graspga ping`, cached for PING_CACHE_S."""

    def __init__(self, command: list[str], domain: int, action_name: str):
        self.command, self.domain, self.action_name = command, domain, action_name
        self._lock = threading.Lock()
        self._answer: dict[str, Any] | None = None
        self._at = 0.0

    def get(self) -> dict[str, Any]:
        with self._lock:  # concurrent requests share one ping
            if self._answer is None or time.monotonic() - self._at >= PING_CACHE_S:
                self._answer = self._ping()
                self._at = time.monotonic()
            return self._answer

    def _ping(self) -> dict[str, Any]:
        answer = {"available": False, "domain": self.domain, "action_name": self.action_name, "servers": []}
        try:
            done = subprocess.run(self.command, **child_io(stdout=subprocess.PIPE, timeout=PING_TIMEOUT_S))
        except (OSError, subprocess.TimeoutExpired) as error:
            return dict(answer, message=f"cannot ask for a planning service: {error}")
        if done.returncode == 0:
            try:
                servers = json.loads(done.stdout)["servers"]
            except (ValueError, KeyError, TypeError):
                servers = []
            return dict(answer, available=True, servers=servers, message="")
        if done.returncode == 3:
            return dict(
                answer,
                message=f"no grasp-planning server answers on DDS domain "
                f"{self.domain} ({self.action_name}); start one with "
                f"`graspga-server --domain {self.domain}`",
            )
        last = (done.stderr.strip().splitlines() or [""])[-1]
        return dict(
            answer, message=f"`{' '.join(self.command)}` failed with status " f"{done.returncode}: {last}".rstrip(": ")
        )


class DomainWatch:
    """The live domain from a `graspga monitor --json` child: started by the first GET
    /api/domain, stopped when no one has asked for DOMAIN_IDLE_S, restarted if it failed (no
    sooner than DOMAIN_RETRY_S). The child prints a snapshot line {"servers", "goals"} whenever
    something changed."""

    def __init__(self, command: list[str], domain: int, action_name: str):
        self.command, self.domain, self.action_name = command, domain, action_name
        self._lock = threading.Lock()
        self._process: subprocess.Popen | None = None
        self._snapshot: dict[str, Any] = {"servers": [], "goals": []}
        self._stderr: collections.deque[str] = collections.deque(maxlen=DOMAIN_STDERR_LINES)
        self._asked = self._failed_at = 0.0
        self._closed = False

    def get(self) -> dict[str, Any]:
        with self._lock:
            self._asked = time.monotonic()
            if self._process is None and not self._closed and self._asked - self._failed_at >= DOMAIN_RETRY_S:
                self._start_locked()
            watching = self._process is not None and self._process.poll() is None
            message = "" if watching else ("; ".join(self._stderr) or "the domain watcher is not running")
            return {"watching": watching, "message": message, **self._snapshot}

    def _start_locked(self) -> None:
        self._snapshot = {"servers": [], "goals": []}
        try:
            process = subprocess.Popen(self.command, **child_io(stdout=subprocess.PIPE, start_new_session=True))
        except OSError as error:
            self._stderr.append(f"cannot start '{self.command[0]}': {error}")
            self._failed_at = time.monotonic()
            return
        self._process = process
        threading.Thread(target=self._read, args=(process,), name="domain watch", daemon=True).start()
        threading.Thread(target=self._drain_stderr, args=(process,), daemon=True).start()

    def _read(self, process: subprocess.Popen) -> None:
        assert process.stdout is not None
        for line in process.stdout:
            try:
                snapshot = json.loads(line)
            except ValueError:
                continue
            with self._lock:
                if self._process is process:
                    self._snapshot = {"servers": snapshot.get("servers", []), "goals": snapshot.get("goals", [])}
                idle = time.monotonic() - self._asked > DOMAIN_IDLE_S
            if idle:
                interrupt(process)
        process.wait()
        with self._lock:
            if self._process is process:
                self._process = None
                if process.returncode not in (0, -signal.SIGINT):
                    self._failed_at = time.monotonic()
                    self._stderr.append(f"`graspga monitor` exited with status {process.returncode}")

    def _drain_stderr(self, process: subprocess.Popen) -> None:
        assert process.stderr is not None
        for line in process.stderr:
            if line.strip() and not line.startswith("monitoring "):
                with self._lock:
                    self._stderr.append(line.strip())

    def close(self) -> None:
        with self._lock:
            self._closed = True
            process = self._process
        if process is not None and process.poll() is None:
            interrupt(process)
            try:
                process.wait(CANCEL_GRACE_S)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
