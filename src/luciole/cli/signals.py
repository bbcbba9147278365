"""SIGTERM and SIGHUP end a command as Ctrl-C does: the work so far is kept and named.

A batch scheduler, ``kill``, Kubernetes or ``timeout`` stop a process with SIGTERM, a closed
terminal with SIGHUP; by default either ends Python at once, with no ``finally`` run, so an
export could not say where its frames are. Inside :func:`signals_as_interrupts` both raise
:class:`Terminated`, a :class:`KeyboardInterrupt`, where the command is, and the command exits
with the shell's status for that signal, ``128 + N`` (143 for SIGTERM, 129 for SIGHUP; 130
for SIGINT). The handlers are one-shot: a second signal ends the process the default way.
"""

from __future__ import annotations

import contextlib
import signal
import threading

#: The signals handled as SIGINT (SIGHUP does not exist on Windows).
HANDLED = tuple(getattr(signal, name) for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name))


class Terminated(KeyboardInterrupt):
    """Raised by a SIGTERM or SIGHUP inside :func:`signals_as_interrupts`.

    Attributes
    ----------
    signum : int
        The signal's number.
    """

    def __init__(self, signum: int):
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)


def exit_status(interrupt: KeyboardInterrupt) -> int:
    """The exit status after ``interrupt``: 128 + the signal's number (SIGINT: 130)."""
    return 128 + getattr(interrupt, "signum", signal.SIGINT)


def describe(interrupt: KeyboardInterrupt) -> str:
    """``"interrupted"`` (Ctrl-C), or ``"stopped by SIGTERM"`` for a :class:`Terminated`."""
    if isinstance(interrupt, Terminated):
        return f"stopped by {signal.Signals(interrupt.signum).name}"
    return "interrupted"


@contextlib.contextmanager
def signals_as_interrupts():
    """Within the block, SIGTERM and SIGHUP raise :class:`Terminated` (main thread only;
    elsewhere, where Python cannot set handlers, the block runs unchanged)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, _frame):
        for handled in HANDLED:  # one-shot: a second signal is not caught
            signal.signal(handled, signal.SIG_DFL)
        raise Terminated(signum)

    previous = {handled: signal.signal(handled, handler) for handled in HANDLED}
    try:
        yield
    finally:
        for handled, old in previous.items():
            signal.signal(handled, old)
