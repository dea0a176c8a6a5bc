"""What an analysis says when it does not fit a system: an error where it cannot run (a wrong choice, not a
bug), a warning where it runs but its answer is not the one asked for."""


class NotApplicable(ValueError):
    """The analysis cannot be used on this system (MBC on one blade, Floquet at rest or on too many states ...)."""


class AnalysisWarning(UserWarning):
    """The analysis ran, but its result is not the whole answer: the frozen damping of a rotor on a moving hub
    that MBC cannot make time-invariant, Floquet's list without the modes its monodromy matrix cannot resolve.
    One line, the same at every speed. The command line prints it as ``h9: warning: ...`` and adds it to JSON
    output under ``"warnings"``."""
