"""``graspga serve`` and ``graspga demo``: the web viewer over a run database."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from ..errors import EXIT_OK


def web_root_of(explicit: str | None) -> Path:
    from .. import _paths

    return Path(explicit or os.environ.get("GRASPGA_WEB_ROOT") or _paths.WEB_ROOT)


def cmd_serve(args: argparse.Namespace) -> int:
    from ..server.http import serve

    serve(
        args.db,
        host=args.host,
        port=args.port,
        web_root=web_root_of(args.web_root),
        domain=args.domain,
        action_name=args.action_name,
        security=args.security,
        data_dir=args.data_dir,
    )
    return EXIT_OK


def cmd_demo(args: argparse.Namespace) -> int:
    from ..demo import demo

    return demo(args, web_root_of(args.web_root))
