"""Misspelt sub-commands and options -> one line with a suggestion, before argparse sees them.

argparse alone reports ``lfw gen --sourse 8 -o x`` as "-s/--source is required" and
``lfw gen ... --seeed 3`` with the top-level usage; checking the words first names the
typo and its closest spelling: ``unknown option --sourse; did you mean --source?``.
"""
from __future__ import annotations

import argparse
import re

from lfw.suggest import did_you_mean

_VALUE_LIKE = re.compile(r"^-[\d.]|\s")  # '-5', '-0.5,3' and words with spaces are values, not options


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    # argparse has no public accessor for its actions; _actions is stable since Python 3.2
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _options(parser: argparse.ArgumentParser) -> list[str]:
    return [s for action in parser._actions for s in action.option_strings]


def _is_known(word: str, options: list[str]) -> bool:
    """Would argparse take ``word`` as one of ``options`` (exact, an abbreviation, or ``-s8``)?"""
    if word in options:
        return True
    if word.startswith("--"):
        return any(o.startswith(word) for o in options if o.startswith("--"))
    return any(o.startswith(word) or word.startswith(o) for o in options if not o.startswith("--"))


def find_typo(parser: argparse.ArgumentParser, argv: list[str]) -> tuple[str | None, str] | None:
    """``(command, message)`` for the first unknown sub-command or option in ``argv``, else None."""
    commands = _subcommands(parser)
    current, command = parser, None
    for word in argv:
        if word == "--":
            break
        if word.startswith("-") and len(word) > 1 and not _VALUE_LIKE.search(word):
            name = word.split("=", 1)[0]
            options = _options(current)
            if not _is_known(name, options):
                where = f"lfw {command} --help" if command else "lfw --help"
                hint = did_you_mean(name, options, ignore_case=False) or f" (see {where})"
                return command, f"unknown option {name}{hint}"
        elif command is None and commands:
            if word not in commands:
                hint = did_you_mean(word, commands, ignore_case=False)
                return None, f"unknown command {word!r}{hint or ''} (commands: {', '.join(commands)})"
            command, current = word, commands[word]
    return None
