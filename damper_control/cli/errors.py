"""The one top-level error handling of the command-line tools: exit codes, messages, signals.

Every tool's ``main(argv)`` runs its body through :func:`run_tool`:

- a usage error (argparse's, :class:`UsageError`, or a type the tool names: an option's
  value or a combination of options) prints one line and exits :data:`EXIT_USAGE` (2);
- a known error (ValueError, OSError, FloatingPointError, or a type the tool names: a bad
  input file, a failed run) prints one line naming the input and exits :data:`EXIT_ERROR`;
- any other exception prints one line that points to ``--debug`` and exits
  :data:`EXIT_ERROR`; with ``--debug`` the traceback is printed as well;
- a warning (an implausible value run with its override, a cut bag) is one line
  ``<prog>: warning: <text>``, never Python's file:line and source line;
- SIGINT (Ctrl-C) and SIGTERM (what ``timeout``, systemd and job schedulers send) both raise
  :class:`Interrupted` (a KeyboardInterrupt) inside the body, so that one clean-up path
  saves what can be saved; unhandled, it exits 130 (SIGINT) or 143 (SIGTERM).

:func:`launch` is the console scripts' entry point: it imports the tool inside the same
guard, so that a Ctrl-C during the (slow) imports is no traceback either.

This module imports nothing of the project and nothing slow.
"""

import contextlib
import importlib
import signal
import sys
import threading
import traceback
import warnings

EXIT_OK = 0
EXIT_ERROR = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 128 + signal.SIGINT
EXIT_TERMINATED = 128 + signal.SIGTERM

KNOWN_ERRORS = (ValueError, OSError, FloatingPointError)
DEBUG_OPTION = '--debug'


class UsageError(ValueError):
    """A bad option value or combination of options, found before any work (exit code 2)."""


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived; ``signum`` says which, :attr:`exit_code` the exit code."""

    def __init__(self, signum=signal.SIGINT):
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)

    @property
    def exit_code(self):
        """128 + the signal number: 130 for SIGINT, 143 for SIGTERM."""
        return 128 + self.signum


def interrupt_exit_code(exc):
    """Return the exit code of an interruption (a plain KeyboardInterrupt is a SIGINT)."""
    return getattr(exc, 'exit_code', EXIT_INTERRUPTED)


def add_debug_option(parser):
    """Add ``--debug`` (print tracebacks) to an argparse parser; returns the parser."""
    parser.add_argument(DEBUG_OPTION, action='store_true',
                        help='print the traceback of an error (for a bug report)')
    return parser


def _raise_interrupted(signum, frame):
    raise Interrupted(signum)


@contextlib.contextmanager
def signals_interrupt():
    """Within the block SIGINT and SIGTERM raise :class:`Interrupted`; restored after.

    Only in the main thread (elsewhere signal handlers cannot be set), and a SIGINT that the
    parent ignored (a background job) stays ignored.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    saved = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        current = signal.getsignal(sig)
        if current is signal.SIG_IGN:
            continue
        saved[sig] = current
        signal.signal(sig, _raise_interrupted)
    try:
        yield
    finally:
        for sig, handler in saved.items():
            signal.signal(sig, handler)


def _say(prog, text, stream, full=False):
    # One line: of a message that spans lines (a YAML error, a node's log tail) the first and
    # the last line (run_ros ends with where the bag and the node logs are); all of it with
    # --debug.
    lines = [ln.strip() for ln in str(text).strip().splitlines() if ln.strip()] or ['']
    if full or len(lines) == 1:
        stream.write(f'{prog}: ' + '\n'.join(lines) + '\n')
    else:
        stream.write(f'{prog}: {lines[0]} ... {lines[-1]}\n')


def run_tool(prog, body, argv=None, *, usage=(), known=(), stream=None):
    """Run a tool's ``body(argv) -> exit code`` with the shared handling; returns the code.

    ``usage``/``known``: exception types (besides the defaults) that mean a usage error (exit
    2) or a known error (exit 1). ``argv`` None reads ``sys.argv[1:]``.
    """
    stream = sys.stderr if stream is None else stream
    argv = sys.argv[1:] if argv is None else [str(a) for a in argv]
    debug = DEBUG_OPTION in argv

    def one_line(message, category, filename, lineno, file=None, line=None):
        _say(prog, f'warning: {message}', stream)
    with signals_interrupt(), warnings.catch_warnings():
        if not debug:
            warnings.showwarning = one_line
        try:
            return body(argv)
        except SystemExit as exc:  # argparse: --help (0) or a usage error (2, printed)
            code = exc.code
            if code is None:
                return EXIT_OK
            if isinstance(code, int):
                return code
            _say(prog, code, stream)
            return EXIT_ERROR
        except KeyboardInterrupt as exc:
            stream.write(f'{prog}: interrupted\n')
            return interrupt_exit_code(exc)
        except (UsageError,) + tuple(usage) as exc:
            if debug:
                traceback.print_exc(file=stream)
            _say(prog, f'error: {exc}', stream)
            return EXIT_USAGE
        except KNOWN_ERRORS + tuple(known) as exc:
            if debug:
                traceback.print_exc(file=stream)
            _say(prog, f'error: {exc}', stream, full=debug)
            return EXIT_ERROR
        except Exception as exc:
            if debug:
                traceback.print_exc(file=stream)
                _say(prog, f'unexpected error: {type(exc).__name__}: {exc}', stream)
            else:
                _say(prog, f'unexpected error: {type(exc).__name__}: {exc} (run again with '
                     f'{DEBUG_OPTION} for the traceback)', stream)
            return EXIT_ERROR


TOOLS = {'run_scenario': 'damper_control.cli.run_scenario',
         'optimize_curve': 'damper_control.cli.optimize_curve',
         'damper_demo': 'damper_control.cli.demo',
         'analyze_bag': 'damper_control.cli.analyze_bag',
         'identify_damper': 'damper_control.cli.identify_damper',
         'damper_ctl': 'damper_control.cli.damper_ctl',
         'damper_limit': 'damper_control.cli.damper_limit'}


def launch(prog):
    """Import a tool and run its main under the guard; ``-> exit code`` (console scripts)."""
    with signals_interrupt():
        try:
            return importlib.import_module(TOOLS[prog]).main()  # run_tool handles the rest
        except KeyboardInterrupt as exc:
            sys.stderr.write(f'{prog}: interrupted\n')
            return interrupt_exit_code(exc)


def run_scenario_main():
    """Console script ``run_scenario``."""
    return launch('run_scenario')


def optimize_curve_main():
    """Console script ``optimize_curve``."""
    return launch('optimize_curve')


def damper_demo_main():
    """Console script ``damper_demo``."""
    return launch('damper_demo')


def analyze_bag_main():
    """Console script ``analyze_bag``."""
    return launch('analyze_bag')


def identify_damper_main():
    """Console script ``identify_damper``."""
    return launch('identify_damper')


def damper_ctl_main():
    """Console script ``damper_ctl``."""
    return launch('damper_ctl')


def damper_limit_main():
    """Console script ``damper_limit``."""
    return launch('damper_limit')
