"""Misspelt sub-commands, options and choices -> one line with a suggestion, before argparse sees them.

argparse alone reports ``lfw gen --sourse 8 -o x`` as "-s/--source is required" and
``lfw gen ... --seeed 3`` with the top-level usage; checking the words first names the
typo and its closest spelling: ``unknown option --sourse; did you mean --source?``.
"""
from __future__ import annotations

import argparse
import re

from lfw.suggest import did_you_mean

_VALUE_LIKE = re.compile(r"^-[\d.]|\s")  # '-5', '-0.5,3' and words with spaces are values, not options


def subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """``{name: sub-parser}`` of ``parser``'s sub-commands (empty if it has none)."""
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


def _action(parser: argparse.ArgumentParser, name: str):
    """The action an option word selects (exact or unique ``--`` abbreviation), or None."""
    for action in parser._actions:
        if name in action.option_strings:
            return action
    if name.startswith("--"):
        matches = {id(a): a for a in parser._actions for s in a.option_strings if s.startswith(name)}
        if len(matches) == 1:
            return next(iter(matches.values()))
    return None


def _bad_choice(action, value: str) -> str | None:
    choices = [str(c) for c in action.choices or ()]
    if not choices or value in choices:
        return None
    hint = did_you_mean(value, choices, ignore_case=False)
    return (f"argument {'/'.join(action.option_strings)}: invalid choice {value!r}{hint} "
            f"(choose from {', '.join(choices)})")


def _positional(parser: argparse.ArgumentParser, index: int):
    """The ``index``-th positional argument of ``parser`` (single-valued ones only), or None."""
    actions = [a for a in parser._actions if not a.option_strings and not isinstance(a, argparse._SubParsersAction)]
    if index < len(actions) and actions[index].nargs in (None, "?"):
        return actions[index]
    return None


def find_typo(parser: argparse.ArgumentParser, argv: list[str]) -> tuple[str | None, str] | None:
    """``(command, message)`` for the first unknown sub-command, option or choice in ``argv``, else None."""
    commands = subcommands(parser)
    current, command = parser, None
    positional, skip = 0, False
    for i, word in enumerate(argv):
        if word == "--":
            break
        if skip:  # the value of the option before
            skip = False
            continue
        if word.startswith("-") and len(word) > 1 and not _VALUE_LIKE.search(word):
            name, eq, glued = word.partition("=")
            options = _options(current)
            if not _is_known(name, options):
                where = f"lfw {command} --help" if command else "lfw --help"
                hint = did_you_mean(name, options, ignore_case=False) or f" (see {where})"
                return command, f"unknown option {name}{hint}"
            action = _action(current, name)
            value = glued if eq else (argv[i + 1] if i + 1 < len(argv) else None)
            if action is not None and action.choices and value is not None and not value.startswith("-"):
                message = _bad_choice(action, value)
                if message:
                    return command, message
            skip = not eq and action is not None and action.nargs != 0
        elif command is not None:
            action = _positional(current, positional)
            positional += 1
            if action is not None and action.choices and word not in [str(c) for c in action.choices]:
                choices = [str(c) for c in action.choices]
                hint = did_you_mean(word, choices, ignore_case=False)
                return command, f"unknown {action.dest} {word!r}{hint} (choose from {', '.join(choices)})"
        elif command is None and commands:
            if word not in commands:
                hint = did_you_mean(word, commands, ignore_case=False)
                return None, f"unknown command {word!r}{hint or ''} (commands: {', '.join(commands)})"
            command, current = word, commands[word]
    return None
