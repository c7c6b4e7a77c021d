"""`foanalysis simulate`: not implemented yet."""


def register(sub):
    p = sub.add_parser("simulate", help="(not implemented yet)")
    p.set_defaults(func=run)


def run(args):
    import sys

    sys.stderr.write("foanalysis simulate: not implemented yet\n")
    return 2
