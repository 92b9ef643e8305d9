"""Command-line plumbing shared by every offline command: one-line errors, exit code 2."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Sequence

from lakecover_common.errors import LakecoverError

EXIT_BAD_INPUT = 2


def run(main: Callable[[Sequence[str] | None], int], argv: Sequence[str] | None = None, prog: str = '') -> int:
    """Run ``main``; a LakecoverError or OSError becomes ``prog: error: ...`` and exit 2, Ctrl-C
    ``prog: interrupted`` and exit 130. ``prog`` defaults to the name the command was run by."""
    prog = prog or (sys.argv[0].rsplit('/', 1)[-1] if sys.argv and sys.argv[0] else 'lakecover')
    try:
        return main(argv)
    except BrokenPipeError:  # stdout closed early (e.g. piped into head): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except LakecoverError as exc:
        print(f'{prog}: error: {exc}', file=sys.stderr)
    except OSError as exc:
        print(f'{prog}: error: {exc.strerror or exc}: {exc.filename or ""}'.rstrip(': '), file=sys.stderr)
    except KeyboardInterrupt:
        print(f'{prog}: interrupted', file=sys.stderr)
        return 130
    return EXIT_BAD_INPUT
