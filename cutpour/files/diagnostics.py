"""What a user reads when a file is wrong: one line per problem, with file:line:column.

Validation collects every problem it finds (``Diagnostics``) instead of stopping at the
first, then raises them together as :class:`InputErrors`; the command line prints them and
exits with code 2. Nothing here knows YAML or trees: loaders and compilers fill it in.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field

from cutpour.errors import InputError

__all__ = ["Location", "Diagnostic", "Diagnostics", "InputErrors", "did_you_mean"]


@dataclass(frozen=True)
class Location:
    """A place in a file: 1-based line and column (0 when unknown)."""

    file: str
    line: int = 0
    column: int = 0

    def __str__(self) -> str:
        if self.line:
            return f"{self.file}:{self.line}:{self.column}"
        return self.file


def did_you_mean(name: object, choices: Iterable[str]) -> str | None:
    """The closest of ``choices`` to ``name``, if one is close enough to be a typo."""
    if not isinstance(name, str):
        return None
    matches = difflib.get_close_matches(name, sorted(set(choices)), n=1, cutoff=0.6)
    return matches[0] if matches else None


@dataclass(frozen=True)
class Diagnostic:
    """One problem: where, which node, what is wrong, and what would be right."""

    location: Location
    message: str
    path: str = ""  # the node path inside the file, e.g. "root/sequence/children[2]/retry"
    expected: str = ""
    found: str = ""
    suggestion: str | None = None  # a near-miss name ("did you mean ...")
    severity: str = "error"  # or "warning": said, but the file is valid

    @property
    def is_error(self) -> bool:
        return self.severity == "error"

    def __str__(self) -> str:
        text = f"{self.location}: " + ("warning: " if not self.is_error else "")
        if self.path:
            text += f"{self.path}: "
        text += self.message
        details = []
        if self.expected:
            details.append(f"expected {self.expected}")
        if self.found:
            details.append(f"found {self.found}")
        if details:
            text += f" ({', '.join(details)})"
        if self.suggestion:
            text += f"; did you mean {self.suggestion!r}?"
        return text


@dataclass
class Diagnostics:
    """A growing list of problems; :meth:`raise_if_any` turns them into one exception."""

    items: list[Diagnostic] = field(default_factory=list)

    def add(self, location: Location, message: str, **details: object) -> None:
        self.items.append(Diagnostic(location, message, **details))  # type: ignore[arg-type]

    def extend(self, other: Iterable[Diagnostic]) -> None:
        self.items.extend(other)

    def __bool__(self) -> bool:
        return bool(self.items)

    def __iter__(self) -> Iterator[Diagnostic]:
        return iter(self.items)

    def __len__(self) -> int:
        return len(self.items)

    def raise_if_any(self) -> None:
        if self.items:
            raise InputErrors(list(self.items))


class InputErrors(InputError):
    """One or more problems in the user's files, each a :class:`Diagnostic`."""

    def __init__(self, diagnostics: list[Diagnostic]):
        self.diagnostics = diagnostics
        super().__init__("\n".join(str(d) for d in diagnostics))
