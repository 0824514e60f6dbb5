"""`graspga serve` under generated requests (Hypothesis): whatever a client sends, the API
answers with a status it documents and a JSON error naming the problem, never a server error,
and keeps serving. Runs that would start go to a fake `graspga plan` that exits at once."""

from __future__ import annotations

import http.client
import json
import socket
import sys
import threading
from pathlib import Path
from urllib.parse import quote

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from graspga import fields
from graspga.recorder import Recorder
from graspga.server.http import HttpLimits, make_server

HERE = Path(__file__).resolve().parent
FAKE_PLAN = [sys.executable, str(HERE / "fake_plan.py")]
SETTINGS = settings(
    max_examples=150,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
    derandomize=True,
    database=None,
)
REFUSALS = {400, 403, 404, 405, 411, 413, 415, 429, 503}


@pytest.fixture()
def api(tmp_path, monkeypatch):
    monkeypatch.setenv("FAKE_PLAN_DELAY", "0")
    Recorder(tmp_path / "runs.sqlite").close()
    root = tmp_path / "dist"
    root.mkdir()
    (root / "index.html").write_text("<!doctype html><title>graspga</title>")
    httpd, url = make_server(
        tmp_path / "runs.sqlite", port=0, web_root=root, plan_command=FAKE_PLAN, limits=HttpLimits(request_timeout_s=2)
    )
    thread = threading.Thread(target=httpd.serve_forever, args=(0.05,), daemon=True)
    thread.start()
    yield httpd.server_address[:2]
    httpd.shutdown()
    httpd.server_close()


def request(address, method, path, body=None, headers=None):
    connection = http.client.HTTPConnection(*address, timeout=20)
    try:
        connection.request(method, path, body=body, headers=headers or {})
        response = connection.getresponse()
        return response.status, response.getheader("Content-Type", ""), response.read()
    finally:
        connection.close()


def assert_documented(status, content_type, data):
    assert status < 500 or status == 503, (status, data)
    if status >= 400 and status != 404 or content_type.startswith("application/json"):
        assert content_type.startswith("application/json"), (status, content_type, data)
        answer = json.loads(data)
        if status >= 400:
            assert isinstance(answer["error"], str) and answer["error"], answer


NAMES = [entry["name"] for entry in fields.schema()] + [a for e in fields.schema() for a in e.get("aliases", [])]
JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=20),
    lambda children: st.lists(children, max_size=3) | st.dictionaries(st.text(max_size=5), children, max_size=3),
    max_leaves=6,
)
BODIES = st.dictionaries(
    st.sampled_from(["object", *NAMES]) | st.text(max_size=12),
    st.sampled_from(["duck", "torus", "DUCK", "ga", "random", "explore", "L1", "linf"]) | JSON_VALUES,
    max_size=6,
)


@SETTINGS
@given(body=BODIES | JSON_VALUES)
def test_any_json_body_gets_a_documented_answer(api, body):
    status, content_type, data = request(
        api, "POST", "/api/runs", json.dumps(body), {"Content-Type": "application/json"}
    )
    assert status in {202} | REFUSALS, (status, body, data)
    assert_documented(status, content_type, data)


@SETTINGS
@given(body=st.binary(max_size=300), content_type=st.sampled_from(["application/json", "text/plain", ""]))
def test_any_bytes_as_a_body_get_a_documented_answer(api, body, content_type):
    status, answer_type, data = request(api, "POST", "/api/runs", body, {"Content-Type": content_type})
    assert status in {202} | REFUSALS, (status, body, data)
    assert_documented(status, answer_type, data)


PATH_PARTS = st.sampled_from(
    [
        "api",
        "runs",
        "1",
        "0",
        "-1",
        "events",
        "points",
        "cancel",
        "goals",
        "schema",
        "server",
        "..",
        "%2e%2e",
        "index.html",
        "",
        "%00",
        "99999999999999999999",
    ]
)


@SETTINGS
@given(
    parts=st.lists(PATH_PARTS | st.text(max_size=8).map(lambda t: t.replace("/", "")), max_size=5),
    method=st.sampled_from(["GET", "POST"]),
)
def test_any_path_gets_a_documented_answer(api, parts, method):
    path = "/" + "/".join(quote(p, safe="%") for p in parts)
    status, content_type, data = request(api, method, path, b"{}", {"Content-Type": "application/json"})
    assert status in {200, 202} | REFUSALS, (status, path, data)
    assert_documented(status, content_type, data)


@SETTINGS
@given(
    raw=st.binary(max_size=400)
    | st.builds(
        lambda line, headers: line + b"\r\n" + headers + b"\r\n\r\n",
        st.sampled_from(
            [b"GET / HTTP/1.1", b"POST /api/runs HTTP/1.1", b"GET /api/runs HTTP/1.0", b"BREW / HTCPCP/1.0"]
        ),
        st.binary(max_size=200),
    )
)
def test_any_bytes_on_the_socket_leave_the_server_serving(api, raw):
    with socket.create_connection(api, timeout=20) as sock:
        try:
            sock.sendall(raw)
            sock.shutdown(socket.SHUT_WR)
            answer = b""
            while chunk := sock.recv(65536):
                answer += chunk
        except (ConnectionResetError, BrokenPipeError):
            answer = b""
    assert answer == b"" or answer.startswith(b"HTTP/1."), answer[:200]
    if answer:
        status = int(answer.split(b" ", 2)[1])
        assert status < 500 or status == 503, answer[:400]
    assert request(api, "GET", "/api/schema")[0] == 200
