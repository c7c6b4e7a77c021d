"""`foanalysis bode`: not implemented yet."""


def register(sub):
    p = sub.add_parser("bode", help="(not implemented yet)")
    p.set_defaults(func=run)


def run(args):
    import sys

    sys.stderr.write("foanalysis bode: not implemented yet\n")
    return 2
