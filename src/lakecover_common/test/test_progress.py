"""Progress: tqdm bars on a terminal, plain lines when piped, warnings never hidden."""

import io

from lakecover_common.progress import Reporter, task, warn


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_piped_progress_is_plain_lines_and_warnings_survive_quiet():
    out = io.StringIO()
    say = Reporter.for_terminal('prog', stream=out)
    say.every_s = 0.0  # a line at every step
    say('start')
    with task(say, 'settling', 4) as advance:
        for _ in range(4):
            advance(1)
    warn(say, 'careful')
    assert out.getvalue().splitlines() == [
        'prog: start',
        'prog: settling: 1/4 (25 %)',
        'prog: settling: 2/4 (50 %)',
        'prog: settling: 3/4 (75 %)',
        'prog: settling: 4/4 (100 %)',
        'prog: warning: careful',
    ]
    quiet = io.StringIO()
    say = Reporter.for_terminal('prog', quiet=True, stream=quiet)
    say('hidden')
    with task(say, 'settling', 4) as advance:
        advance(4)
    warn(say, 'shown')
    assert quiet.getvalue() == 'prog: warning: shown\n'


def test_terminal_gets_a_tqdm_bar():
    out = Terminal()
    say = Reporter.for_terminal('prog', stream=out)
    assert say.bars
    with task(say, 'polishing', 10) as advance:
        advance(10)
    text = out.getvalue()
    assert text.startswith('\rpolishing:   0%|') and '0/10' in text  # a bar, drawn in place and cleared


def test_plain_callables_get_warning_lines_and_no_task_output():
    lines = []
    with task(lines.append, 'x', 3) as advance:
        advance(3)
    warn(lines.append, 'w')
    assert lines == ['warning: w']
