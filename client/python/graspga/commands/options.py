"""Argument types and the option groups several subcommands share: DDS, the run database and
the planning request."""

from __future__ import annotations

import argparse
import os


def int_in(lo: int, hi: int):
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got '{text}'") from None
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"{value} is outside [{lo}, {hi}]")
        return value

    return parse


def real_in(lo: float, hi: float, open_low: bool = False, open_high: bool = False):
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got '{text}'") from None
        low_ok = value > lo if open_low else value >= lo
        high_ok = value < hi if open_high else value <= hi
        if not (low_ok and high_ok) or value != value:
            brackets = ("(" if open_low else "[") + f"{lo:g}, {hi:g}" + (")" if open_high else "]")
            raise argparse.ArgumentTypeError(f"{text} is outside {brackets}")
        return value

    return parse


def domain_id(text: str) -> int:
    from .. import _native

    try:
        return _native.parse_domain_id(text)
    except ValueError as error:
        raise argparse.ArgumentTypeError(str(error)) from None


def add_dds(parser: argparse.ArgumentParser) -> None:
    from .. import _native

    parser.add_argument("--domain", type=domain_id, default=None, help="DDS domain id (default: ROS_DOMAIN_ID, else 0)")
    parser.add_argument(
        "--action-name",
        default=_native.DEFAULT_ACTION_NAME,
        help=f"action name (default {_native.DEFAULT_ACTION_NAME})",
    )
    parser.add_argument(
        "--profile",
        default=os.environ.get("GRASPGA_PROFILE", ""),
        help="Fast DDS XML transport profile (default: $GRASPGA_PROFILE)",
    )
    parser.add_argument(
        "--security",
        metavar="DIR",
        default=os.environ.get("GRASPGA_SECURITY", ""),
        help="DDS-Security: this identity's certificates, governance and permissions "
        "(docs/security.md; default: $GRASPGA_SECURITY)",
    )


def add_db(parser: argparse.ArgumentParser) -> None:
    from ..recorder import DEFAULT_DB

    parser.add_argument(
        "--db",
        default=os.environ.get("GRASPGA_DB", str(DEFAULT_DB)),
        help=f"run database (default: $GRASPGA_DB or {DEFAULT_DB})",
    )


def add_planning(parser: argparse.ArgumentParser) -> None:
    from .. import fields

    parser.add_argument("object", help="duck, ellipsoid42, torus, or a mesh / point file")
    parser.add_argument("--no-normals", action="store_true", help="send positions only: the server estimates normals")
    fields.add_arguments(parser, fields.service_fields())
