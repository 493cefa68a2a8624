"""``thermovib modes``: flexural, torsional and blanket modes (Eqs. 14-20, Figs. 7-9)."""

from __future__ import annotations

from thermovib.cli._common import Option, add_case_option, add_json_option, add_number_option, emit, load, table
from thermovib.structure.modes import free_vibration

OPTIONS = {"count": Option("--count"), "below_hz": Option("--below", "Hz")}


def register(subparsers) -> None:
    """Add the ``modes`` command to ``subparsers``."""
    parser = subparsers.add_parser("modes", help="natural frequencies of the three mode families and buckling loads")
    add_case_option(parser)
    add_json_option(parser)
    selection = parser.add_mutually_exclusive_group()
    selection.add_argument("--count", type=int, help="the first N modes of each family (default 3)")
    add_number_option(selection, "--below", "every mode of every family below HZ", metavar="HZ")
    parser.set_defaults(handler=_run, options=OPTIONS)


def _run(arguments) -> int:
    count = arguments.count if arguments.count is not None or arguments.below is not None else 3
    result = free_vibration(load(arguments), count=count, below_hz=arguments.below)

    def render(data):
        rows = []
        for mode in data["modes"]:
            label = f"m={mode['m']}, n={mode['n']} (x{mode['multiplicity']})" if mode["family"] == "blanket" else ""
            rows.append(
                (mode["family"], mode["index"], f"{mode['frequency_hz']:.5f}", f"{mode['period_s']:.5g}", label)
            )
        return (
            table(["family", "index", "frequency [Hz]", "period [s]", "blanket (m, n)"], rows)
            + f"\nEuler buckling load P_cr = {data['euler_buckling_load_n']:.6g} N (Eq. 14); "
            f"P = {data['axial_load_n']:.6g} N is {100 * data['load_ratio']:.3f} % of it\n" + _governing(data)
        )

    emit(result.to_dict(), arguments.json, render)
    return 0


def _governing(data) -> str:
    """Where the array buckles under its preload rule, beside the Euler load of Eq. (14)."""
    ratio = f"P is {100 * data['buckling_load_ratio']:.3f} % of it"
    if data["case"]["preload"] == "equilibrium":
        return f"the array buckles at the Euler load (P = 2 b F_x grows with it); {ratio}"
    return (
        f"the array buckles at P = {data['buckling_load_n']:.6g} N (stated preload at the blankets' pull: the "
        f"static tip stiffness vanishes there); {ratio}"
    )
