"""Command-line plumbing shared by every offline command: one-line errors, exit code 2."""

from __future__ import annotations

import os
import signal
import sys
from collections.abc import Callable, Sequence

from lakecover_common.errors import LakecoverError

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as shells report a Ctrl-C


def run(main: Callable[[Sequence[str] | None], int], argv: Sequence[str] | None = None, *, prog: str) -> int:
    """Run ``main``; a LakecoverError or OSError becomes ``prog: error: ...`` and exit 2, Ctrl-C
    ``prog: interrupted`` and exit 130. ``prog`` is the command's name, as its argparse parser
    has it (``sys.argv[0]`` would be ``cli.py`` under ``python -m``).

    With ``argv`` None this process is the command (a console script): an interrupted run
    ends at once after its ``finally`` blocks (nothing half-written is left), skipping the
    interpreter's teardown, which native threads of numerical libraries can crash; and once
    it is done, a late Ctrl-C is ignored, so the exit code says what happened.
    """
    as_program = argv is None
    if as_program:
        signal.signal(signal.SIGINT, _interrupt)
    try:
        code = main(argv)
    except BrokenPipeError:  # stdout closed early (e.g. piped into head): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        code = 0
    except LakecoverError as exc:
        print(f'{prog}: error: {exc}', file=sys.stderr)
        code = EXIT_BAD_INPUT
    except OSError as exc:
        print(f'{prog}: error: {exc.strerror or exc}: {exc.filename or ""}'.rstrip(': '), file=sys.stderr)
        code = EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f'{prog}: interrupted', file=sys.stderr)
        if not as_program:
            return EXIT_INTERRUPTED
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(EXIT_INTERRUPTED)
    if as_program:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    return code


def _interrupt(_signum: int, _frame: object) -> None:
    """SIGINT as KeyboardInterrupt, from a Python-level handler. With the interpreter's built-in
    ``default_int_handler`` a Ctrl-C during the planner's relaxation was lost about one time in ten
    (the plan ran on and exited 0: test_ctrl_c_at_random_moments...); with a Python function as the
    handler none was lost in 50 tries. Why is not understood: this is a measured workaround."""
    raise KeyboardInterrupt
