"""pmo for Python: the same compiler, session and simulator as the `pmo` command.

    >>> import pmo
    >>> program = pmo.compile("examples/fig3.pmo")
    >>> program.cycles, program.pulses.shape
    >>> report = program.simulate()
    >>> report.following_error.max()
"""

from ._pmo import Program, Report, ScriptError, Session, __version__, compile

__all__ = ["Program", "Report", "ScriptError", "Session", "__version__", "compile"]
