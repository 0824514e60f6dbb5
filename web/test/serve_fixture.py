"""`graspga serve` for the viewer's end-to-end test: a database of real graspga-offline runs,
a free loopback port, and client/python/tests/fake_plan.py as the plan command (no DDS needed).

Prints one JSON line {"url", "db", "runs": {name: id}} once serving, then serves until its
standard input closes (the test's end, or the test process dying) or SIGTERM.

    /usr/bin/python3 web/test/serve_fixture.py --db DB --web-root web/dist [--empty]

graspga must be importable (PYTHONPATH, e.g. build/python); FAKE_PLAN_DELAY paces page-started runs.
"""

from __future__ import annotations

import argparse
import json
import signal
import sys
import threading
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
PYTHON_TESTS = REPO / "client" / "python" / "tests"
sys.path.insert(0, str(PYTHON_TESTS))

from graspga.recorder import Recorder, import_record  # noqa: E402
from graspga.server.http import make_server  # noqa: E402
from offline_runs import offline_run  # noqa: E402

#: The recorded runs: GA and random search on one duck (to compare), a torus with the paper's
#: 4-edge pyramids at a wider cone, and a rubber-duck-sized duck with the Allegro hand fitted.
RUNS = {
    "duck-ga": ("duck", dict(method="ga", points=300, population=20, generations=5)),
    "duck-random": ("duck", dict(method="random", points=300, population=20, generations=5)),
    "torus-ga": (
        "torus",
        dict(method="ga", points=500, population=30, generations=12, seed=3, half_angle=15.0, cone_edges=4),
    ),
    "duck-hand": (
        "duck",
        dict(
            method="climb",
            points=1200,
            population=100,
            generations=30,
            fit_size=0.08,
            hand="allegro4",
            hand_candidates=60,
            top_k=3,
        ),
    ),
}


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--db", required=True)
    parser.add_argument("--web-root", required=True)
    parser.add_argument("--empty", action="store_true", help="record no runs")
    args = parser.parse_args()

    ids = {}
    with Recorder(args.db) as recorder:
        if not args.empty:
            for name, (object_name, options) in RUNS.items():
                record, positions, normals = offline_run(object_name, **options)
                ids[name] = import_record(recorder, record, positions, normals, origin="offline")
    httpd, url = make_server(
        args.db, port=0, web_root=args.web_root, plan_command=[sys.executable, str(PYTHON_TESTS / "fake_plan.py")]
    )
    thread = threading.Thread(target=httpd.serve_forever, args=(0.05,), daemon=True)
    thread.start()
    done = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: done.set())
    threading.Thread(target=lambda: (sys.stdin.read(), done.set()), daemon=True).start()
    print(json.dumps({"url": url, "db": str(Path(args.db).resolve()), "runs": ids}), flush=True)
    done.wait()
    httpd.shutdown()
    httpd.server_close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
