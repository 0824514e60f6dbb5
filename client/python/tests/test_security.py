"""DDS-Security from Python and the CLI (docs/security.md), against real secured graspga-server
processes, with a PKI made at test time by scripts/security/make-test-pki.sh. The capture test
reads every UDP datagram on the host through a raw packet socket (root only; skipped otherwise)."""

from __future__ import annotations

import os
import socket
import struct
import subprocess
import time
import threading
from pathlib import Path

import pytest
from conftest import BUILD, Server, cli_command, run_cli

import graspga

ROOT = Path(__file__).resolve().parents[3]
UDP_ONLY = str(BUILD / "share" / "graspga" / "profiles" / "udp_only.xml")
SECRET_NAME = "confidential-part-4711"


@pytest.fixture(scope="module")
def pki(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("pki")
    subprocess.run([str(ROOT / "scripts" / "security" / "make-test-pki.sh"), str(out)], check=True, capture_output=True)
    return out


class UdpCapture:
    """Every UDP payload sent to the ports of one DDS domain (7400 + 250 * domain and the 250
    above: discovery and user traffic, unicast and multicast) while it runs."""

    def __init__(self, domain: int):
        self.ports = range(7400 + 250 * domain, 7400 + 250 * (domain + 1))
        self.payloads: list[bytes] = []
        self._socket = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))  # ETH_P_ALL
        self._socket.settimeout(0.1)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._read, daemon=True)

    def __enter__(self) -> "UdpCapture":
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()
        self._socket.close()

    def _read(self) -> None:
        while not self._stop.is_set():
            try:
                frame = self._socket.recv(1 << 16)
            except socket.timeout:
                continue
            if len(frame) < 14 + 20 + 8 or frame[12:14] != b"\x08\x00":  # IPv4 only
                continue
            ip = frame[14:]
            if ip[9] != 17:  # UDP
                continue
            udp = ip[(ip[0] & 0x0F) * 4 :]
            if struct.unpack("!H", udp[2:4])[0] in self.ports:
                self.payloads.append(bytes(udp[8:]))

    def contains(self, needle: bytes) -> bool:
        return any(needle in payload for payload in self.payloads)


def _plan_while_capturing(domain: int, security: dict[str, str]) -> tuple[UdpCapture, bytes]:
    duck = graspga.load_object("duck", points=300, seed=5)
    server_args = ["--profile", UDP_ONLY] + (["--security", security["server"]] if security else [])
    server = Server(domain, *server_args)
    try:
        with UdpCapture(domain) as capture:
            with graspga.Client(domain, profile=UDP_ONLY, security=security.get("client", "")) as client:
                run = client.plan(duck.positions, duck.normals, name=SECRET_NAME, seed=5, population=20, generations=3)
        assert run.status == "succeeded"
    finally:
        server.stop()
    first_point = struct.pack("<3d", *duck.positions[0])  # as CDR carries it
    return capture, first_point


@pytest.mark.skipif(os.geteuid() != 0, reason="a raw packet socket needs root")
def test_a_secured_run_sends_neither_the_object_name_nor_its_points_in_clear(pki):
    secured, point = _plan_while_capturing(159, {"server": str(pki / "server"), "client": str(pki / "client")})
    assert len(secured.payloads) > 50  # the run's traffic was seen
    assert not secured.contains(SECRET_NAME.encode())
    assert not secured.contains(point)
    assert not secured.contains(b"graspga/plan_grasps")  # topic names travel encrypted too

    plain, point = _plan_while_capturing(159, {})  # the same capture sees them without security
    assert plain.contains(SECRET_NAME.encode())
    assert plain.contains(point)


def test_a_monitor_identity_cannot_plan_but_monitors_status_and_feedback(pki, db):
    domain = 159
    server = Server(domain, "--security", str(pki / "server"))
    try:
        denied = run_cli(
            "plan",
            "torus",
            "--points",
            "200",
            "--domain",
            str(domain),
            "--db",
            str(db),
            "--security",
            str(pki / "monitor"),
            "-q",
        )
        assert denied.returncode == 1
        assert (
            "graspga: cannot create a DDS writer on rt/graspga/plan_grasps/goal (default partition): the "
            f"permissions in '{pki / 'monitor' / 'permissions.p7s'}' do not allow this identity to publish it"
        ) in denied.stderr

        monitor = subprocess.Popen(
            [
                *cli_command(),
                "monitor",
                "--domain",
                str(domain),
                "--duration",
                "20",
                "--security",
                str(pki / "monitor"),
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        # Feedback is volatile: the monitor sees it only once its secured participant has done
        # its handshakes and matched the server's writers, which takes a while under load.
        started = []
        for line in monitor.stderr:
            started.append(line)
            if "secured: reading" in line:
                break
        time.sleep(3.0)
        planned = run_cli(
            "plan",
            "torus",
            "--points",
            "300",
            "--population",
            "20",
            "--generations",
            "20",
            "--seed",
            "3",
            "--domain",
            str(domain),
            "--db",
            str(db),
            "--security",
            str(pki / "client"),
            "-q",
            "--json",
            "-",
        )
        assert planned.returncode == 0, planned.stderr
        with graspga.Recorder(db) as recorder:
            goal_id = recorder.get_run(1)["goal_id"]
        out, err = monitor.communicate(timeout=60)
        err = "".join(started) + err
    finally:
        server.stop()
    assert (
        "secured: reading rt/graspga/plan_grasps/servers, rt/graspga/plan_grasps/_action/status, "
        "rt/graspga/plan_grasps/_action/feedback"
    ) in err
    row = next(line for line in out.splitlines() if line.startswith(goal_id))
    assert "succeeded" in row  # from the status topic
    assert row.split()[1] == "?"  # the object's name travels in the goal, which it may not read
    assert float(row.split()[5]) > 0  # the best epsilon, from feedback


def test_bad_security_directories_are_named(pki, tmp_path):
    result = run_cli("ping", "--domain", "159", "--security", str(tmp_path / "absent"))
    assert result.returncode == 1
    assert f"graspga: security directory '{tmp_path / 'absent'}' does not exist" in result.stderr
    with pytest.raises(graspga.SecurityError, match=r"has no key\.pem \(a PEM private key\)"):
        partial = tmp_path / "partial"
        partial.mkdir()
        for name in ("ca.pem", "cert.pem", "governance.p7s", "permissions.p7s"):
            (partial / name).write_bytes((pki / "client" / name).read_bytes())
        graspga.Client(159, security=str(partial))
