"""User-facing errors: one clear message, exit code 2, never a traceback."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class UserError(Exception):
    """An error in what the user supplied (catalog, arguments, files).

    Parameters
    ----------
    message
        What is wrong.
    file
        The file concerned, if any.
    location
        Dotted table/key path inside the file (``"models[0].loading"``).
    expected, found
        What was expected and what was found.
    hint
        A suggestion (for instance a close match of a misspelt name).
    """

    exit_code = 2

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        location: str | None = None,
        expected: str | None = None,
        found: object = None,
        hint: str | None = None,
    ) -> None:
        self.message = message
        self.file = file
        self.location = location
        self.expected = expected
        self.found = found
        self.hint = hint
        super().__init__(self.format())

    def format(self) -> str:
        """The message as printed by the command line."""
        where = ": ".join(p for p in (self.file, self.location) if p)
        text = f"{where}: {self.message}" if where else self.message
        if self.expected is not None:
            text += f"\n  expected: {self.expected}"
        if self.found is not None:
            text += f"\n  found:    {self.found!r}"
        if self.hint:
            text += f"\n  hint:     {self.hint}"
        return text

    def at(self, file: str) -> UserError:
        """This error with ``file`` filled in where it is missing."""
        if self.file is None:
            self.file = file
            self.args = (self.format(),)
        return self


def did_you_mean(name: str, candidates: Iterable[str]) -> str | None:
    """A 'did you mean' hint for a misspelt ``name``, or None."""
    matches = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f"did you mean {matches[0]!r}?" if matches else None


def unknown(kind: str, name: str, candidates: Iterable[str], **where: str) -> UserError:
    """A :class:`UserError` for an unknown ``kind`` called ``name``."""
    candidates = sorted(candidates)
    return UserError(
        f"unknown {kind} {name!r}",
        expected="one of " + ", ".join(candidates) if candidates else f"a registered {kind}",
        found=name,
        hint=did_you_mean(name, candidates),
        **where,
    )
