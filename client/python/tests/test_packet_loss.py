"""Runs recorded over a lossy network: GRASPGA_TEST_PACKET_LOSS=30 makes the server and this
process send over Fast DDS's test UDPv4 transport, dropping 30 % of the datagrams each sends.
Every recorded run has all its generations: feedback that did not arrive (lost, or not sent with
feedback_every > 1) is filled from the result, which carries every generation."""

from __future__ import annotations

from conftest import Server

import graspga


def test_every_recorded_run_has_all_its_generations_at_30_percent_loss(monkeypatch, db, capsys, domain):
    monkeypatch.setenv("GRASPGA_TEST_PACKET_LOSS", "30")
    server = Server(domain, "--workers", "2")
    torus = graspga.load_object("torus", points=300, seed=2)
    received = filled = 0
    try:
        with graspga.Client(domain) as client, graspga.Recorder(db) as recorder:
            client.require_server(20.0)
            for seed, every in [(s, 1) for s in range(1, 11)] + [(11, 3)]:
                run = client.plan(
                    torus.positions,
                    torus.normals,
                    name="torus",
                    recorder=recorder,
                    seed=seed,
                    population=20,
                    generations=30,
                    feedback_every=every,
                    # A lost datagram of the goal or of its acceptance waits for a heartbeat
                    # round: 10 s (the default) was seen to pass without an answer.
                    server_timeout=60.0,
                )
                assert run.status == "succeeded"
                run_id = recorder.find_run(run.goal_id)
                recorded = [g["generation"] for g in recorder.generations(run_id)]
                assert recorded == list(range(31))  # every generation, once
                assert [g["best_epsilon"] for g in recorder.generations(run_id)] == [
                    g["best_epsilon"] for g in run.generations
                ]
                got = {f["generation"] for f in run.feedback}
                received += len(got)
                filled += 31 - len(got)
                if every == 3:
                    assert 31 - len(got) >= 20  # generations 1, 2, 4, 5, ... came from the result
    finally:
        server.stop()
    with capsys.disabled():
        print(
            f"\n30 % loss: 11 runs recorded whole; {received} generations from feedback, {filled} filled from results"
        )
