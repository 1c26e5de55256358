"""``lfw`` entry point: sub-commands and error handling (no tracebacks for bad input)."""
from __future__ import annotations

import argparse
import sys

from lfw.cli import commands, gen_cmd, preview_cmd, setup_cmd
from lfw.cli.common import UsageError
from lfw.cli.typos import find_typo
from lfw.version import __version__

DESCRIPTION = """\
lfw — Lens Flare Wizard: lens-flare training data without Blender.

  lfw gen --source photos/ --output out/             flare every image of a folder
  lfw gen --source 8 --output flares/                8 flare-only images on black
  lfw render -lf lf_spark.json -o one.png            one image, for previews
  lfw presets                                        the built-in flare presets
  lfw preview -lf vintage_lens -n 16 -o sheet.jpg    a contact sheet of a spec's variety
  lfw validate -lf my_flare.json                     check a spec, see every problem at once
  lfw setup -lf my_flare.json                        compose a flare in the browser editor
  lfw demo tour/                                     files to try these with (photos, a flare, a spec)

every command has its own --help.
"""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="lfw", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"lfw {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    gen_cmd.register(sub)
    commands.register(sub)
    preview_cmd.register(sub)
    setup_cmd.register(sub)
    for action in sub._choices_actions:  # `lfw CMD --help` opens with the one line `lfw --help` lists
        command = sub.choices[action.dest]
        if not (command.description or "").startswith(action.help):
            command.description = action.help + (f"\n\n{command.description}" if command.description else "")
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv:
        parser.print_help(sys.stderr)
        return 2
    typo = find_typo(parser, argv)
    if typo:
        command, message = typo
        print(f"lfw{' ' + command if command else ''}: error: {message}", file=sys.stderr)
        return 2
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return 2
    from lfw.io.limits import pixel_limit
    try:
        with pixel_limit(getattr(args, "max_pixels", None)):  # --max-pixels, for this command only
            return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print("lfw: interrupted", file=sys.stderr)
        return 130
    except UsageError as exc:
        print(f"lfw {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except Exception as exc:  # bad input of any kind: one clear line, no traceback
        from lfw.io.images import ImageReadError
        from lfw.spec import SpecError
        from lfw.textures import TextureError
        if isinstance(exc, (SpecError, ImageReadError, TextureError, OSError, ValueError)):
            print(f"lfw {args.command}: error: {exc}", file=sys.stderr)
            return 2
        if isinstance(exc, MemoryError):
            print(f"lfw {args.command}: error: out of memory (an image or texture too large? see --max-pixels)",
                  file=sys.stderr)
            return 2
        raise


if __name__ == "__main__":
    sys.exit(main())
