"""``lfw preview``: a contact sheet of N samples of a spec."""
from __future__ import annotations

import argparse
from pathlib import Path

from lfw.cli.common import UsageError, add_pixel_limit_option, add_spec_option, load_template
from lfw.presets import DEFAULT_PRESET

HELP = """\
Render N samples of a spec (different light positions and range draws) into
one grid image, each tile labelled with its seed; `lfw render -lf SPEC
--seed S` draws the same spec again.

examples:
  lfw preview -lf vintage_lens -n 16 -o sheet.jpg
  lfw preview -lf my_spec.json -n 12 --cols 4 --ref_image street.jpg -o sheet.png
"""


def register(sub) -> None:
    p = sub.add_parser("preview", help="contact sheet: a grid of N samples of a spec",
                       description=HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_spec_option(p, default=DEFAULT_PRESET)
    p.add_argument("-n", "--count", dest="count", type=int, default=16, help="number of samples (default 16)")
    p.add_argument("-o", "--output", required=True, help="output image (.jpg or .png)")
    p.add_argument("-ri", "--ref_image", "--ref-image", dest="ref_image", metavar="IMG",
                   help="background image for every tile (its aspect sets the tile height)")
    p.add_argument("--seed", type=int, default=0, help="seed of the first tile; tile i uses seed + i (default 0)")
    p.add_argument("--cols", type=int, default=None, help="columns (default: about the square root of N)")
    p.add_argument("--tile-width", "--tile_width", dest="tile_width", type=int, default=320,
                   help="tile width in pixels (default 320)")
    p.add_argument("-oi", "--outside_image", "--outside-image", dest="outside_image", type=float, default=20.0,
                   help="how far the light may go outside a tile, percent of its size (default 20)")
    add_pixel_limit_option(p)
    p.set_defaults(func=run)


def run(args) -> int:
    from lfw.io.images import read_rgb8, write_image
    from lfw.preview import contact_sheet

    if args.count <= 0:
        raise UsageError(f"-n must be a positive number of samples, got {args.count}")
    if args.count > 1000:
        raise UsageError(f"-n {args.count} is too many tiles for one sheet (at most 1000)")
    if args.cols is not None and args.cols <= 0:
        raise UsageError(f"--cols must be a positive number, got {args.cols}")
    if not 16 <= args.tile_width <= 4096:
        raise UsageError(f"--tile-width must be between 16 and 4096 pixels, got {args.tile_width}")
    if not 0 <= args.outside_image <= 1000:
        raise UsageError(f"--outside_image must be a percentage between 0 and 1000, got {args.outside_image}")
    out = Path(args.output)
    if out.suffix.lower() not in (".png", ".jpg", ".jpeg", ".bmp"):
        raise UsageError(f"output {out} must end in .png, .jpg, .jpeg or .bmp")
    if not out.resolve().parent.is_dir():
        raise UsageError(f"folder of output {out} does not exist")
    template = load_template(args.lf_params, args.strict)
    background = read_rgb8(args.ref_image) if args.ref_image else None
    sheet = contact_sheet(template, args.count, seed=args.seed, cols=args.cols, tile_width=args.tile_width,
                          background=background, outside_percent=args.outside_image)
    write_image(out, sheet)
    print(f"wrote {out} ({sheet.shape[1]}x{sheet.shape[0]}, {args.count} samples, seeds "
          f"{args.seed}..{args.seed + args.count - 1})")
    return 0
