"""`python -m dimrig figures ...`, `grade ...`, `edition teacher OUT/`, `site [OUT]`: the
command line."""

import sys

from .figures.cli import main as figures


def grade(argv):
    from .course.grading import main

    return main(argv)


def edition(argv):
    from .course.edition import main

    return main(argv)


def site(argv):
    from .course.site import main

    return main(argv)


COMMANDS = {"figures": figures, "grade": grade, "edition": edition, "site": site}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] not in COMMANDS:
        print(f"usage: python -m dimrig {{{','.join(COMMANDS)}}} [options]", file=sys.stderr)
        return 2
    return COMMANDS[argv[0]](argv[1:])


if __name__ == "__main__":
    sys.exit(main())
