"""The errors a user can meet, one family: each carries a one-line message that says
what is wrong and what to do, and the command line prints it without a traceback.

* :class:`DeckError`: a mistake in an input deck,
  with file, line and keyword;
* :class:`SetupError`: a deck that parses but describes a set-up that cannot be built
  (a body that holds no particle, a pressure the EOS cannot reach);
* :class:`RestartError`: a restart file that cannot be written, read or restored;
* :class:`OutputError`: an output folder or file that cannot be made or written (a folder
  that is a file or is read-only, a path too long, a full disk);
* :class:`CoreError`: the compiled core was asked for something it does not know;
* :class:`RunFailure`: a run stopped on a bad state (the message is the diagnostic);
* :class:`RunInterrupted`: a run stopped on request after writing a checkpoint.

:class:`SetupWarning` is a set-up that is built but that the user should know about (a
body density off its material's reference density, a yield stress above the shear
modulus, few neighbours); the command line prints it as one line.
"""

__all__ = ["printable", "SphinxError", "DeckError", "SetupError", "RestartError", "OutputError",
           "CoreError", "RunFailure", "RunInterrupted", "SetupWarning"]


def printable(text):
    """Return ``text`` with each non-printable character written as its escape (``\\x00``)."""
    return "".join(char if char.isprintable()
                   else char.encode("unicode_escape").decode("ascii") for char in text)


class SphinxError(Exception):
    """Base of every error sphinxpy reports to a user."""


class DeckError(SphinxError):
    """A mistake in an input deck.

    Parameters
    ----------
    message : str
        What is wrong, prefixed by the section (``time: ...``).
    file : str
        Deck file (or ``<command line>``) where the mistake is.
    line : int
        Line number in ``file`` (0 for the deck as a whole).
    keyword : str or None
        The offending keyword, section, label or value.
    hint : str or None
        A suggestion such as ``Did you mean 'cfl'?``.
    """

    def __init__(self, message, file="<deck>", line=0, keyword=None,
                 hint=None):
        self.message, self.file, self.line = message, file, line
        self.keyword, self.hint = keyword, hint
        super().__init__(message)

    def __str__(self):
        text = f"{self.file}:{self.line}: {self.message}"
        if self.hint:
            text = f"{text}{'' if text.endswith('.') else '.'} {self.hint}"
        return printable(text)


class SetupError(SphinxError):
    """A set-up that cannot be built from a valid deck."""


class RestartError(SphinxError):
    """A restart file that cannot be written, read or restored; one-line message."""


class OutputError(SphinxError):
    """An output folder or file that cannot be made or written; one-line message."""


class CoreError(SphinxError):
    """A request the compiled core cannot serve (an unknown code, a bad argument)."""


class RunFailure(SphinxError):
    """A run stopped on a bad state or a collapsed time step; the message is the diagnostic."""


class RunInterrupted(SphinxError):
    """A run stopped on request (signal or STOP file) after writing a checkpoint."""


class SetupWarning(UserWarning):
    """A set-up that is built but that the user should know about; one-line message."""
