"""``gearpair presets``: the paper's parameter sets."""


def register(sub) -> None:
    parser = sub.add_parser("presets", help="list the paper's parameter sets",
                            description="List the paper's parameter sets, by figure.")
    parser.set_defaults(run=run)


def run(args) -> int:
    from ..presets import PRESETS

    for name, p in PRESETS.items():
        print(f"{name:12s} {p.description}")
    return 0
