"""The one exception the case layer raises for bad user input."""
from __future__ import annotations

from collections.abc import Iterable


class CaseError(Exception):
    """Every problem found in a case file (and its ``--set`` overrides), collected.

    ``problems`` holds one self-contained line per problem, each naming its source
    (file or ``--set KEY=VALUE``), the dotted key, the value and what is allowed.
    ``str(err)`` is the whole user-facing message: the single line when there is one
    problem, otherwise a header and one indented line per problem. The CLI prints it
    and exits non-zero; library code should let it propagate.
    """

    def __init__(self, problems: Iterable[str], *, source: str | None = None) -> None:
        self.problems: list[str] = [str(p) for p in problems] or ["invalid case (no details)"]
        self.source = source
        super().__init__(self._format())

    def _format(self) -> str:
        if len(self.problems) == 1:
            return self.problems[0]
        where = f" in {self.source}" if self.source else ""
        lines = [f"invalid case{where}: {len(self.problems)} problems"]
        lines += [f"  - {p}" for p in self.problems]
        return "\n".join(lines)

    def __str__(self) -> str:
        return self._format()
