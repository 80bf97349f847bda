"""Exceptions of robocheck's own.

Library code raises these with a message that says what is wrong and what to
do; the command line turns them into one line on stderr and exit status 2.
"""


class RobocheckError(Exception):
    """Base of every error robocheck reports to its user."""


class InputError(RobocheckError):
    """Bad input: a parameter, a file, a value out of range."""


class ParamError(InputError):
    """A parameter value that cannot be accepted.

    >>> str(ParamError("m2", "must be > 0, got -1"))
    'parameter m2: must be > 0, got -1'
    """

    def __init__(self, name: str, message: str, where: str = ""):
        self.name = name
        self.where = where
        prefix = f"{where}: " if where else ""
        super().__init__(f"{prefix}parameter {name}: {message}")


class UnknownNameError(InputError):
    """An unknown name (analysis, parameter, format), with close matches."""

    def __init__(self, kind: str, name: str, valid, where: str = ""):
        import difflib

        valid = sorted(valid)
        close = difflib.get_close_matches(name, valid, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        prefix = f"{where}: " if where else ""
        super().__init__(
            f"{prefix}unknown {kind} {name!r}{hint} (valid: {', '.join(valid)})"
        )


class SimulationDiverged(RobocheckError):
    """A simulation whose state stopped being finite (or met a singular matrix).

    The message names the episode and the time; an analysis that must go on
    records the episode as failed instead of stopping.
    """
