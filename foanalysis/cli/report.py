"""`foanalysis report`: not implemented yet."""


def register(sub):
    p = sub.add_parser("report", help="(not implemented yet)")
    p.set_defaults(func=run)


def run(args):
    import sys

    sys.stderr.write("foanalysis report: not implemented yet\n")
    return 2
