"""``thermovib case show NAME_OR_FILE`` and ``thermovib case list``."""

from __future__ import annotations

import sys

from thermovib.cases import case_to_toml, load_case, preset_names


def register(subparsers) -> None:
    """Add the ``case`` command to ``subparsers``."""
    parser = subparsers.add_parser("case", help="show the presets and case files")
    actions = parser.add_subparsers(dest="action", metavar="ACTION")
    actions.required = True
    show = actions.add_parser("show", help="print a preset or case file as an editable TOML case file")
    show.add_argument("name", nargs="?", default="ssf", metavar="NAME_OR_FILE")
    show.set_defaults(handler=_show)
    listing = actions.add_parser("list", help="list the embedded presets")
    listing.set_defaults(handler=_list)


def _show(arguments) -> int:
    sys.stdout.write(case_to_toml(load_case(arguments.name)))
    return 0


def _list(arguments) -> int:
    for name in preset_names():
        print(f"{name}: {load_case(name).description}")
    return 0
