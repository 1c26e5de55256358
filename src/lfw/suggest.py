"""'Did you mean ...?' hints for misspelt names (options, presets, element types, properties)."""
from __future__ import annotations

import difflib
from collections.abc import Iterable


def closest(word: str, choices: Iterable[str], *, ignore_case: bool = True) -> str | None:
    """The choice most like ``word`` (difflib ratio >= 0.6), or None when nothing is close."""
    choices = list(choices)
    if ignore_case:
        folded = {c.lower(): c for c in choices}
        match = difflib.get_close_matches(word.lower(), list(folded), n=1)
        return folded[match[0]] if match else None
    match = difflib.get_close_matches(word, choices, n=1)
    return match[0] if match else None


def did_you_mean(word: str, choices: Iterable[str], *, ignore_case: bool = True) -> str:
    """``"; did you mean X?"`` for the closest choice, or ``""`` when none is close."""
    match = closest(word, choices, ignore_case=ignore_case)
    return f"; did you mean {match}?" if match else ""
