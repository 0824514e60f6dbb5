"""``graspga ping`` and ``graspga monitor``: the servers and goals on a DDS domain."""

from __future__ import annotations

import argparse
import json
import sys

from ..errors import EXIT_NO_SERVER, EXIT_OK


def cmd_ping(args: argparse.Namespace) -> int:
    import graspga

    from ..monitor import server_table

    with graspga.Client(args.domain, args.action_name, args.profile, args.security) as client:
        found = client.wait_for_server(args.server_timeout)
        servers = client.servers if found else []
    if args.json:
        print(json.dumps({"available": found, "servers": servers}))
    elif found:
        print(f"graspga servers on domain {args.domain} ({args.action_name}): {len(servers)}")
        print(server_table({s["id"]: s for s in servers}))
    if found:
        return EXIT_OK
    print(f"graspga server on domain {args.domain} ({args.action_name}): not found", file=sys.stderr)
    return EXIT_NO_SERVER


def cmd_monitor(args: argparse.Namespace) -> int:
    from ..monitor import monitor

    return monitor(args)
