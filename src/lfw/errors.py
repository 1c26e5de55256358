"""The error a spec (or a lens file) raises, below everything that reads one."""
from __future__ import annotations

MAX_PROBLEMS_SHOWN = 20


class SpecError(ValueError):
    """A spec is invalid. ``problems`` lists every ``path: message`` found.

    ``problems`` may also be one message (a string). The text lists at most
    :data:`MAX_PROBLEMS_SHOWN` problems (a hostile file can hold millions).
    """

    def __init__(self, problems: list[str] | str, source: str | None = None, *, warnings=()):
        self.problems = [problems] if isinstance(problems, str) else list(problems)
        self.source = source
        self.warnings = list(warnings)  # what would only have been a warning, shown with the errors
        where = f"{source}: " if source else ""
        if len(self.problems) == 1:
            text = where + self.problems[0]
        else:
            shown = self.problems[:MAX_PROBLEMS_SHOWN]
            more = len(self.problems) - len(shown)
            text = where + f"{len(self.problems)} problems:\n  " + "\n  ".join(shown)
            if more:
                text += f"\n  ... and {more} more"
        text += "".join(f"\n  warning: {w}" for w in self.warnings[:MAX_PROBLEMS_SHOWN])
        super().__init__(text)
