"""How the CLI reports bad user input: one line on stderr and exit code 2."""

import sys

EXIT_BAD_INPUT = 2


class UsageError(Exception):
    """Bad input found by a command itself (not by argparse)."""


def report(message: str) -> int:
    print(f"conro: error: {message}", file=sys.stderr)
    return EXIT_BAD_INPUT
