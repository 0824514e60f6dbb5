#!/usr/bin/python3
"""Fault injection against real graspga processes (docs/dds-contract.md, "Delivery").

Each scenario starts graspga-server processes on a domain of its own, sends goals from real
clients (graspga-request, the Cyclone DDS C client, a ROS 2-protocol client), injects its fault
(SIGKILL, SIGSTOP longer than the lease then SIGCONT, a restart, CPU-bound processes beside
them) and checks the promises: no goal lost, none ended twice for its client, no client waiting
past its result timeout, and every result equal to graspga-offline's for the same object, points
and seed. It prints, per scenario, the time from the fault to each affected goal's result
(median and max) and the executions per goal (the servers' logs).

    tests/chaos/chaos.py BUILD_DIR [--scenario NAME ...] [--repeat N] [--json FILE]

scripts/chaos.sh runs it; ctest runs each scenario once (label chaos).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

LEASE_S = 3.0
FREEZE_S = 10.0  # longer than the lease: the peers and clients give the frozen server up
LONG = 260000  # generations of population 100 on the 300-point torus: about 8 s on one core
MEDIUM = 40000  # about 1.2 s


class ScenarioFailed(Exception):
    pass


class Run:
    """One scenario's processes, logs and figures, in a temporary directory."""

    def __init__(self, build: Path, domain: int, work: Path, profile: str = ""):
        self.build, self.domain, self.work = build, domain, work
        # A Fast DDS profile for every process (say, UDP only); empty: graspga's default transports.
        self.transport = ["--profile", profile] if profile else []
        self.servers: list[Server] = []
        self.others: list[subprocess.Popen] = []
        self.failures: list[str] = []

    def bin(self, name: str) -> str:
        return str(self.build / "bin" / name)

    def server(self, *extra: str) -> "Server":
        server = Server(self, len(self.servers), list(extra))
        self.servers.append(server)
        return server

    def hog(self) -> None:
        """A CPU-bound process beside the fleet."""
        self.others.append(subprocess.Popen([sys.executable, "-c", "while True: pass"]))

    def check(self, ok: bool, what: str) -> None:
        if not ok:
            self.failures.append(what)

    def close(self) -> None:
        for process in [s.process for s in self.servers] + self.others:
            if process.poll() is None:
                try:
                    process.send_signal(signal.SIGCONT)
                    process.kill()
                except ProcessLookupError:
                    pass
                process.wait()

    def executions(self, goal_id: str) -> int:
        return sum(s.log().count(f"goal {goal_id} executing") for s in self.servers)

    def finishers(self, goal_id: str) -> int:
        """How many servers published a result of the goal (a server's log names it first)."""
        pattern = re.compile(rf"goal {goal_id} (succeeded|canceled|aborted):")
        return sum(1 for s in self.servers if pattern.search(s.log()))

    def server_running(self, goal_id: str, timeout: float = 20.0) -> "Server":
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for server in self.servers:
                if server.alive() and f"goal {goal_id} executing" in server.log():
                    return server
            time.sleep(0.02)
        raise ScenarioFailed(f"no server ran goal {goal_id} within {timeout:g} s")


class Server:
    def __init__(self, run: Run, index: int, extra: list[str]):
        self.run = run
        self.log_path = run.work / f"server{index}.log"
        self.log_file = open(self.log_path, "w")
        self.process = subprocess.Popen(
            [run.bin("graspga-server"), "--domain", str(run.domain), "--workers", "1", *run.transport, *extra],
            stdout=self.log_file,
            stderr=subprocess.STDOUT,
        )
        self.wait_log("serving ")

    def log(self) -> str:
        return self.log_path.read_text(errors="replace")

    def alive(self) -> bool:
        return self.process.poll() is None

    def wait_log(self, text: str, timeout: float = 20.0) -> None:
        deadline = time.monotonic() + timeout
        while text not in self.log():
            if time.monotonic() > deadline:
                raise ScenarioFailed(f"server log lacks '{text}' after {timeout:g} s:\n{self.log()[-2000:]}")
            time.sleep(0.02)

    def signal(self, number: int) -> None:
        self.process.send_signal(number)


class Request:
    """A graspga-request process: one goal, its record in JSON."""

    OBJECT_ARGS = ["--object", "torus", "--points", "300", "--population", "100", "--top-k", "10"]

    def __init__(self, run: Run, name: str, seed: int, generations: int, extra: tuple[str, ...] = ()):
        self.run, self.seed, self.generations = run, seed, generations
        self.json = run.work / f"{name}.json"
        self.log_path = run.work / f"{name}.log"
        self.args = [*Request.OBJECT_ARGS, "--seed", str(seed), "--generations", str(generations), *extra]
        self.started = time.monotonic()
        # Feedback of every 1000th generation: long goals stream little (the result has them all).
        service = ["--domain", str(run.domain), "-q", "--json", str(self.json), "--feedback-every", "1000"]
        service += run.transport
        with open(self.log_path, "w") as log:
            self.process = subprocess.Popen(
                [run.bin("graspga-request"), *service, *self.args],
                stdout=log,
                stderr=subprocess.STDOUT,
            )
        self.ended: float | None = None

    def log(self) -> str:
        return self.log_path.read_text(errors="replace")

    def goal_id(self, timeout: float = 30.0) -> str:
        deadline = time.monotonic() + timeout
        while True:
            found = re.search(r"goal ([0-9a-f-]{36}) submitted", self.log())
            if found:
                return found.group(1)
            if time.monotonic() >= deadline:
                raise ScenarioFailed(f"graspga-request printed no goal id:\n{self.log()}")
            time.sleep(0.01)

    def wait(self, timeout: float) -> int:
        try:
            code = self.process.wait(timeout)
        except subprocess.TimeoutExpired:
            # What a client that waits too long is doing, for the failure's report.
            stacks = subprocess.run(
                ["gdb", "-p", str(self.process.pid), "-batch", "-ex", "thread apply all bt"],
                capture_output=True,
                text=True,
            )
            with open(self.log_path, "a") as log:
                log.write("--- still waiting after %g s; its threads:\n%s" % (timeout, stacks.stdout[-60000:]))
            self.process.kill()
            self.process.wait()
            return -1
        self.ended = time.monotonic()
        return code


_offline_lock = threading.Lock()
_offline_cache: dict[tuple, dict] = {}


def offline(run: Run, args: list[str]) -> dict:
    """graspga-offline's record for these request arguments (cached)."""
    key = tuple(args)
    with _offline_lock:
        if key in _offline_cache:
            return _offline_cache[key]
    out = run.work / f"offline-{abs(hash(key))}.json"
    subprocess.run([run.bin("graspga-offline"), *args, "--json", str(out)], check=True, capture_output=True)
    record = json.loads(out.read_text())
    with _offline_lock:
        _offline_cache[key] = record
    return record


def same_grasps(a: dict, b: dict) -> bool:
    def key(record: dict) -> list:
        return [(g["indices"], g["epsilon"]) for g in record.get("grasps", [])]

    return key(a) == key(b) and a.get("unique_force_closure") == b.get("unique_force_closure")


def check_request(run: Run, request: Request, code: int) -> None:
    """Exit 0, one record, its grasps graspga-offline's."""
    if code != 0:
        run.failures.append(f"seed {request.seed}: graspga-request exited {code}:\n{request.log()[-1500:]}")
        return
    record = json.loads(request.json.read_text())
    if not same_grasps(record, offline(run, request.args)):
        run.failures.append(f"seed {request.seed}: the grasps differ from graspga-offline's")


def goal_figures(run: Run, requests: list[Request], fault_at: float | None) -> dict:
    ids = []
    for request in requests:
        try:
            ids.append(request.goal_id(timeout=0.0))
        except ScenarioFailed:
            pass  # it never submitted (its failure is reported already)
    executions = [run.executions(i) for i in ids]
    finishers = [run.finishers(i) for i in ids]
    figures = {
        "goals": len(requests),
        "executions_per_goal": sum(executions) / max(1, len(ids)),
        "goals_finished_by_two_servers": sum(1 for f in finishers if f > 1),
    }
    if fault_at is not None:
        after = [r.ended - fault_at for r in requests if r.ended is not None and r.ended > fault_at]
        if after:
            figures["fault_to_result_s"] = after
    return figures


# --- scenarios ----------------------------------------------------------------------------------


def burst_kill(run: Run) -> dict:
    """A burst of goals over 3 servers; SIGKILL of the one running the most."""
    for _ in range(3):
        run.server()
    time.sleep(1.2)  # the servers settle (unnamed_since)
    requests = [Request(run, f"goal{k}", 100 + k, MEDIUM) for k in range(9)]
    ids = [r.goal_id() for r in requests]
    for goal in ids[:3]:
        run.server_running(goal, 30)
    time.sleep(0.5)
    counts = [sum(f"goal {g} accepted" in s.log() for g in ids) for s in run.servers]
    victim = run.servers[counts.index(max(counts))]
    victim.signal(signal.SIGKILL)
    fault = time.monotonic()
    for request in requests:
        check_request(run, request, request.wait(180))
    return goal_figures(run, requests, fault)


def freeze(run: Run) -> dict:
    """The server running a goal stops for 10 s (past the 3 s lease), then resumes."""
    run.server()
    run.server()
    time.sleep(1.2)
    request = Request(run, "goal", 7, LONG)
    victim = run.server_running(request.goal_id())
    time.sleep(0.5)
    victim.signal(signal.SIGSTOP)
    fault = time.monotonic()
    time.sleep(FREEZE_S)
    victim.signal(signal.SIGCONT)
    check_request(run, request, request.wait(180))
    time.sleep(2.0)  # what the resumed server does next shows in its log
    goal = request.goal_id()
    run.check(run.finishers(goal) == 1, f"goal {goal} finished by {run.finishers(goal)} servers")
    run.check("its client is gone" not in victim.log(), "the resumed server took its live client for gone")
    return goal_figures(run, [request], fault)


def freeze_then_kill(run: Run) -> dict:
    """Server A stops past the lease and resumes; 1 s later the server that took over is killed."""
    run.server()
    run.server()
    time.sleep(1.2)
    # B takes it over 3 s into A's 10 s stop and is killed 1 s after A resumes: still running.
    request = Request(run, "goal", 8, 3 * LONG // 2)
    a = run.server_running(request.goal_id())
    b = run.servers[1] if a is run.servers[0] else run.servers[0]  # takes the goal over
    time.sleep(0.5)
    a.signal(signal.SIGSTOP)
    time.sleep(FREEZE_S)
    a.signal(signal.SIGCONT)
    time.sleep(1.0)
    b.signal(signal.SIGKILL)
    fault = time.monotonic()
    check_request(run, request, request.wait(180))
    return goal_figures(run, [request], fault)


def freeze_only_server(run: Run) -> dict:
    """The only server stops for 10 s and resumes: the goal ends there, once."""
    server = run.server()
    time.sleep(1.2)
    request = Request(run, "goal", 9, LONG)
    run.server_running(request.goal_id())
    time.sleep(0.5)
    server.signal(signal.SIGSTOP)
    fault = time.monotonic()
    time.sleep(FREEZE_S)
    server.signal(signal.SIGCONT)
    check_request(run, request, request.wait(180))
    goal = request.goal_id()
    run.check(run.executions(goal) == 1, f"goal {goal} ran {run.executions(goal)} times on the only server")
    return goal_figures(run, [request], fault)


def restart_only_server(run: Run) -> dict:
    """The only server is killed while it runs a goal and started again at once."""
    server = run.server()
    time.sleep(1.2)
    request = Request(run, "goal", 10, LONG)
    run.server_running(request.goal_id())
    time.sleep(0.5)
    server.signal(signal.SIGKILL)
    fault = time.monotonic()
    run.server()
    check_request(run, request, request.wait(180))
    return goal_figures(run, [request], fault)


def load(run: Run, goals: int = 200, processes: int = 8) -> dict:
    """200 small goals from 8 concurrent graspga-request loops against 2 servers, beside two
    CPU-bound processes."""
    run.server()
    run.server()
    run.hog()
    run.hog()
    time.sleep(1.2)
    requests: list[Request] = []
    lock = threading.Lock()

    def loop(worker: int) -> None:
        for k in range(worker, goals, processes):
            request = Request(run, f"goal{k}", 1000 + k, 5, ("--points", "100", "--population", "10"))
            with lock:
                requests.append(request)
            code = request.wait(120)
            check_request(run, request, code)

    start = time.monotonic()
    threads = [threading.Thread(target=loop, args=(w,)) for w in range(processes)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    elapsed = time.monotonic() - start
    figures = goal_figures(run, requests, None)
    figures["succeeded"] = len(requests) - sum(1 for f in run.failures if "exited" in f)
    figures["seconds"] = elapsed
    return figures


def cyclone(run: Run) -> dict:
    """The Cyclone DDS client against 2 servers, sending right after its first match."""
    client = run.build / "bin" / "graspga-cyclone-client"
    if not client.exists():
        return {"skipped": "no graspga-cyclone-client (Debian's cyclonedds-dev is not installed)"}
    profile = run.build / "share" / "graspga" / "profiles" / "udp_only.xml"
    run.server("--profile", str(profile))
    run.server("--profile", str(profile))
    time.sleep(1.2)
    points = run.work / "sphere.xyz"
    env = dict(os.environ)
    env.setdefault(
        "CYCLONEDDS_URI",
        "<CycloneDDS><Domain><General><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>",
    )
    output = subprocess.run(
        [
            str(client),
            "goals",
            "--domain",
            str(run.domain),
            "--runs",
            "6",
            "--first-match",
            "1",
            "--points",
            "300",
            "--generations",
            "200",
            "--points-out",
            str(points),
            "--timeout",
            "60",
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    run.check(
        output.returncode == 0, f"graspga-cyclone-client exited {output.returncode}:\n{output.stdout}{output.stderr}"
    )
    return foreign_figures(
        run,
        output.stdout,
        ["--object", str(points), "--population", "40", "--generations", "200", "--seed", "1", "--top-k", "20"],
    )


def ros2(run: Run) -> dict:
    """The ROS 2-protocol client against 2 servers, sending right after wait_for_action_server
    (one server's endpoints matched)."""
    run.server()
    run.server()
    time.sleep(1.2)
    output = subprocess.run(
        [
            run.bin("graspga-ros2-goal-client"),
            "--domain",
            str(run.domain),
            "--goals",
            "6",
            "--servers",
            "1",
            "--seed",
            "5",
            "--generations",
            "200",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    run.check(
        output.returncode == 0, f"graspga-ros2-goal-client exited {output.returncode}:\n{output.stdout}{output.stderr}"
    )
    figures = foreign_figures(
        run,
        output.stdout,
        [
            "--object",
            "torus",
            "--points",
            "300",
            "--population",
            "40",
            "--generations",
            "200",
            "--seed",
            "5",
            "--top-k",
            "10",
        ],
    )
    replies = re.search(r"send_goal_replies (\d+)", output.stdout)
    if replies:
        figures["send_goal_replies"] = int(replies.group(1))
        run.check(int(replies.group(1)) >= figures["goals"], "a goal got no send_goal reply")
    return figures


def foreign_figures(run: Run, stdout: str, offline_args: list[str]) -> dict:
    """The results a foreign client printed, against graspga-offline's best epsilon."""
    expected = offline(run, offline_args)["grasps"][0]["epsilon"]
    results = re.findall(r"result ([0-9a-f-]{36}) status (\d+) best_epsilon (\S+)", stdout)
    for goal, status, best in results:
        run.check(status == "4", f"goal {goal} ended with status {status}")
        run.check(float(best) == expected, f"goal {goal}: best epsilon {best}, graspga-offline {expected!r}")
    extra = re.search(r"extra_results (\d+)", stdout)
    figures = {
        "goals": len(results),
        "executions_per_goal": sum(run.executions(g) for g, _, _ in results) / max(1, len(results)),
        "goals_finished_by_two_servers": sum(1 for g, _, _ in results if run.finishers(g) > 1),
    }
    if extra:
        figures["extra_results"] = int(extra.group(1))
    run.check(len(results) > 0, "the client printed no result")
    return figures


SCENARIOS = {
    "burst_kill": burst_kill,
    "freeze": freeze,
    "freeze_then_kill": freeze_then_kill,
    "freeze_only_server": freeze_only_server,
    "restart_only_server": restart_only_server,
    "load": load,
    "cyclone": cyclone,
    "ros2": ros2,
}


def summarize(name: str, runs: list[dict]) -> str:
    times = [t for r in runs for t in r.get("fault_to_result_s", [])]
    executions = [r["executions_per_goal"] for r in runs if "executions_per_goal" in r]
    parts = [f"{name}: {len(runs)} runs"]
    parts.append(f"{sum(r.get('goals', 0) for r in runs)} goals")
    parts.append(f"{sum(r.get('failures', 0) for r in runs)} failures")
    if times:
        parts.append(f"fault to result median {statistics.median(times):.2f} s, max {max(times):.2f} s")
    if executions:
        parts.append(f"executions per goal {statistics.mean(executions):.2f} (max {max(executions):.2f})")
    twice = sum(r.get("goals_finished_by_two_servers", 0) for r in runs)
    parts.append(f"goals finished by two servers {twice}")
    if any("seconds" in r for r in runs):
        parts.append("seconds " + ", ".join(f"{r['seconds']:.1f}" for r in runs if "seconds" in r))
    if any("extra_results" in r for r in runs):
        parts.append(f"extra results {sum(r.get('extra_results', 0) for r in runs)}")
    return "; ".join(parts)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("build", type=Path, help="the build directory (bin/graspga-server, ...)")
    parser.add_argument("--scenario", action="append", choices=sorted(SCENARIOS), help="default: every one")
    parser.add_argument("--repeat", type=int, default=1, help="runs of each scenario (default 1)")
    parser.add_argument("--domain", type=int, default=200, help="the first domain id (each run its own)")
    parser.add_argument("--json", type=Path, help="write every run's figures here")
    parser.add_argument("--keep", action="store_true", help="keep the logs of failed runs")
    parser.add_argument("--keep-all", action="store_true", help="keep the logs of every run")
    parser.add_argument("--profile", default="", help="a Fast DDS profile for every server and request")
    args = parser.parse_args()
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    names = args.scenario or list(SCENARIOS)
    everything: dict[str, list[dict]] = {}
    failed = 0
    domain = args.domain
    for name in names:
        everything[name] = []
        for repetition in range(args.repeat):
            work = Path(tempfile.mkdtemp(prefix=f"graspga-chaos-{name}-"))
            run = Run(args.build, domain, work, args.profile)
            domain = args.domain + (domain - args.domain + 1) % 30
            started = time.monotonic()
            try:
                figures = SCENARIOS[name](run)
            except ScenarioFailed as error:
                figures = {}
                run.failures.append(str(error))
            finally:
                run.close()
            figures["failures"] = len(run.failures)
            figures["wall_s"] = time.monotonic() - started
            everything[name].append(figures)
            status = "ok" if not run.failures else "FAILED"
            print(
                f"{name} #{repetition + 1}: {status} in {figures['wall_s']:.1f} s "
                f"{json.dumps({k: v for k, v in figures.items() if k != 'fault_to_result_s'})}",
                flush=True,
            )
            for failure in run.failures:
                print(f"  {failure}", flush=True)
            if run.failures:
                failed += 1
                if args.keep:
                    print(f"  logs kept in {work}", flush=True)
                    continue
            if args.keep_all:
                print(f"  logs kept in {work}", flush=True)
                continue
            subprocess.run(["rm", "-rf", str(work)])
    print()
    for name in names:
        print(summarize(name, everything[name]))
    if args.json:
        args.json.write_text(json.dumps(everything, indent=2))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
