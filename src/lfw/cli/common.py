"""Shared CLI helpers: errors, messages, option spellings."""
from __future__ import annotations

import sys


class UsageError(Exception):
    """Bad command-line input: printed as ``lfw: error: ...``, exit status 2."""


def warn(message: str) -> None:
    print(f"lfw: warning: {message}", file=sys.stderr)


def info(message: str) -> None:
    print(message, file=sys.stderr)


def add_spec_option(parser, required=False, default=None):
    parser.add_argument("-lf", "--lf_params", "--lf-params", dest="lf_params", required=required, default=default,
                        metavar="SPEC", help="flare spec: a JSON file (the paper's list form or lfw's object "
                                             "form) or a built-in preset name (see `lfw presets`)"
                                             + (f"; default: {default}" if default else ""))
    parser.add_argument("--strict", action="store_true", help="unknown properties in the spec are an error")


def add_size_options(parser):
    parser.add_argument("-ri", "--ref_image", "--ref-image", dest="ref_image", metavar="IMG",
                        help="reference image: gives the output size (and the background for `render`)")
    parser.add_argument("-rx", "--res_x", "--res-x", dest="res_x", type=positive_int, default=1920,
                        help="width in pixels when there is no image (default 1920)")
    parser.add_argument("-ry", "--res_y", "--res-y", dest="res_y", type=positive_int, default=1080,
                        help="height in pixels when there is no image (default 1080)")
    add_pixel_limit_option(parser)


def add_pixel_limit_option(parser):
    """``--max-pixels N``: the image-size limit (see :mod:`lfw.io.limits`)."""
    parser.add_argument("--max-pixels", "--max_pixels", dest="max_pixels", type=positive_int, default=None,
                        metavar="N", help="refuse images (read or rendered) over N pixels, checked from the "
                                          "file header before decoding (default 100000000, or "
                                          "$LFW_MAX_PIXELS)")


def positive_int(text: str) -> int:
    import argparse
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {value}")
    return value


def load_template(name, strict=False):
    from lfw.spec import load_spec
    template = load_spec(name, strict=strict)
    for w in template.warnings:
        warn(w)
    return template


def warn_if_faded_out(template, origin, width: int, height: int, what: str, draws: int = 8) -> None:
    """Warn when a fixed light ``origin`` (px) lies so far outside the frame that the spec's
    ``detect_borders`` fades every flare to nothing (tried over ``draws`` range draws)."""
    from lfw.options import FlareOptions
    from lfw.pipeline import draw_sample
    options = FlareOptions(origin_mode="fixed", origin=origin)
    for seed in range(draws):
        if any(f > 0 for f in draw_sample(template, seed, width, height, options).fades()):
            return
    warn(f"{what} {origin[0]:g},{origin[1]:g} lies outside the {width}x{height} frame beyond the spec's "
         "border_distance: detect_borders fades the flare out, so the images get no flare "
         "(black on black, the source unchanged otherwise); move the light into the frame or set detect_borders to 0")


def check_size(width: int, height: int) -> None:
    """UsageError when an image of ``width`` x ``height`` to make is over the pixel limit
    (before anything is estimated or written)."""
    from lfw.io.limits import OutputTooLarge, check_output_size
    try:
        check_output_size(width, height, "the image size (-rx x -ry)")
    except OutputTooLarge as exc:
        raise UsageError(str(exc)) from None


def check_budget(template, width: int, height: int) -> None:
    """SpecError (exit 2, with the estimate) when one render at ``width`` x ``height`` is over
    the per-spec budget (:mod:`lfw.spec.budget`)."""
    from lfw.spec.budget import check
    check(template, width, height)
