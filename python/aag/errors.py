"""The exceptions of aag.

Every failure raised by aag is an :class:`AagError`. Bad input — an array of
the wrong dtype or shape, a parameter outside its range, a malformed or
missing file — is an :class:`AagValueError`, which is also a
:class:`ValueError`. Both carry ``field``: the argument, parameter, document
field (``labels[17][2]``, ``config.theta_p``) or file the message names.
"""

from typing import Optional


class AagError(Exception):
    """A failure of aag (an internal error when not an AagValueError)."""

    def __init__(self, message: str, field: Optional[str] = None) -> None:
        super().__init__(message)
        self.field = field


class AagValueError(AagError, ValueError):
    """Bad input: the message names the argument, field or file and why."""
