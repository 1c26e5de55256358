"""Smaller sub-commands: render, composite, compare, presets, convert, validate, demo."""
from __future__ import annotations

from pathlib import Path

from lfw.cli.common import (
    UsageError,
    add_pixel_limit_option,
    add_size_options,
    add_spec_option,
    check_budget,
    check_size,
    load_template,
    positive_int,
    warn_if_faded_out,
)
from lfw.color.composite import MODES


def register(sub) -> None:
    p = sub.add_parser("render", help="render one image (light at --origin X,Y pixels), or re-render "
                                      "a logged sample (--from-metadata LOG --index K)")
    add_spec_option(p)
    p.add_argument("-o", "--output", required=True, help="output image (.png or .jpg)")
    add_size_options(p)
    p.add_argument("--origin", help="light position X,Y in pixels (column,row); "
                                    "default: the paper's setup position (2, 2) units")
    p.add_argument("--seed", type=int, default=0, help="seed for the spec's ranges (default 0)")
    p.add_argument("--composite", choices=MODES, default="linear", help="mode when --ref_image is given")
    p.add_argument("--from-metadata", "--from_metadata", dest="from_metadata", metavar="LOG",
                   help="re-render a sample of an `lfw gen` run from its metadata.jsonl (same pixels)")
    p.add_argument("--index", type=int, help="with --from-metadata: the sample's index field")
    p.add_argument("--quality", type=int, default=None,
                   help="JPEG quality (default 95; with --from-metadata the run's quality)")
    p.set_defaults(func=run_render)

    p = sub.add_parser("composite", help="composite a flare-only image onto a target image")
    p.add_argument("flare", help="flare-only image (sRGB, e.g. rendered on black)")
    p.add_argument("target", help="target image")
    p.add_argument("-o", "--output", required=True)
    p.add_argument("--mode", choices=MODES, default="linear", help="compositing mode (default linear)")
    add_pixel_limit_option(p)
    p.set_defaults(func=run_composite)

    p = sub.add_parser("compare", help="gray SSIM, colour SSIM and PSNR of two images")
    p.add_argument("a")
    p.add_argument("b")
    add_pixel_limit_option(p)
    p.set_defaults(func=run_compare)

    p = sub.add_parser("presets", help="list the built-in presets, or `presets show NAME`")
    p.add_argument("action", nargs="?", choices=("list", "show"), default="list")
    p.add_argument("name", nargs="?")
    p.set_defaults(func=run_presets)

    p = sub.add_parser("convert", help="rewrite a spec in the object form (or --legacy list form)")
    add_spec_option(p, required=True)
    p.add_argument("-o", "--output", required=True, help="output JSON file")
    p.add_argument("--legacy", action="store_true", help="write the paper's list form")
    p.add_argument("--short", action="store_true",
                   help="write the add-on's float32 numbers in their shortest spelling (0.4, not "
                        "0.4000000059604645); the reloaded values then differ below float32 precision")
    p.set_defaults(func=run_convert)

    p = sub.add_parser("validate", help="check a spec, report its problems and its estimated cost")
    add_spec_option(p, required=True)
    p.add_argument("-rx", "--res_x", "--res-x", dest="res_x", type=positive_int, default=1920,
                   help="width in pixels the cost is estimated at (default 1920)")
    p.add_argument("-ry", "--res_y", "--res-y", dest="res_y", type=positive_int, default=1080,
                   help="height in pixels the cost is estimated at (default 1080)")
    p.set_defaults(func=run_validate)

    p = sub.add_parser("demo", help="write the README tour's files (photos/, photo.jpg, flare_on_black.jpg, "
                                    "my_flare.json) into a folder",
                       description="write the README tour's files into FOLDER: photos/ (small synthetic night "
                                   "streets with lamps), photo.jpg, flare_on_black.jpg (lf_spark on black) and "
                                   "my_flare.json (the smartphone_night preset); files already there are kept. "
                                   "All are made by lfw (no download, no other licence).")
    p.add_argument("folder", nargs="?", default=".", help="where to write them (default: here)")
    p.set_defaults(func=run_demo)


def run_render(args) -> int:
    from lfw.io.images import read_rgb8, write_image
    from lfw.options import FlareOptions
    from lfw.origins import parse_origin
    from lfw.pipeline import RenderRequest, draw_sample, render_sample, resolve_template
    from lfw.render.frame import Frame

    if args.quality is not None and not 1 <= args.quality <= 100:
        raise UsageError(f"--quality must be between 1 and 100, got {args.quality}")
    if args.from_metadata:
        return _render_from_metadata(args)
    if not args.lf_params:
        raise UsageError("give a spec with -lf/--lf_params, or --from-metadata LOG --index K")
    template = resolve_template(load_template(args.lf_params, args.strict))
    background = read_rgb8(args.ref_image) if args.ref_image else None
    w, h = (background.shape[1], background.shape[0]) if background is not None else (args.res_x, args.res_y)
    _check_output_suffix(args.output)
    check_size(w, h)
    check_budget(template, w, h)
    origin = parse_origin(args.origin) if args.origin else Frame(w, h).to_px(2.0, 2.0)
    warn_if_faded_out(template, origin, w, h, "--origin")
    sample = draw_sample(template, args.seed, w, h, FlareOptions(origin_mode="fixed", origin=origin))
    image = render_sample(sample, background, RenderRequest(mode=args.composite, keep_flare=False)).image
    write_image(args.output, image, args.quality or 95)
    print(f"wrote {args.output} ({w}x{h}, light at {origin[0]:.1f},{origin[1]:.1f})")
    return 0


def _render_from_metadata(args) -> int:
    """Re-render sample ``--index`` of a metadata.jsonl: the same pixels as the logged file."""
    from lfw.dataset.metadata import find_record
    from lfw.io.images import read_rgb8, write_image
    from lfw.pipeline import FlareSample, RenderRequest, render_sample

    if args.index is None:
        raise UsageError("--from-metadata needs --index K (the sample's index in the log)")
    if not Path(args.from_metadata).is_file():
        raise UsageError(f"--from-metadata {args.from_metadata}: no such file")
    _check_output_suffix(args.output)
    try:
        rec = find_record(Path(args.from_metadata), args.index)
    except KeyError as exc:
        raise UsageError(str(exc.args[0])) from None
    try:
        sample = FlareSample.from_record(rec)
    except KeyError as exc:
        raise UsageError(f"{args.from_metadata}: the line of sample {args.index} has no {exc.args[0]!r} field "
                         "(not a whole lfw gen record)") from None
    except (TypeError, ValueError, IndexError, AttributeError):
        raise UsageError(f"{args.from_metadata}: the line of sample {args.index} is not an lfw gen record") from None
    w, h = sample.width, sample.height
    clean = None
    if rec.get("source"):
        clean = read_rgb8(rec["source"])
        if clean.shape[:2] != (h, w):
            raise UsageError(f"source {rec['source']} is now {clean.shape[1]}x{clean.shape[0]}, "
                             f"the log says {w}x{h}; it has changed since the run")
    request = RenderRequest(mode=rec.get("composite") or "linear", keep_flare=False)
    image = render_sample(sample, clean, request).image
    write_image(args.output, image, args.quality or int(rec.get("quality", 95)))
    n = len(sample.specs)
    print(f"wrote {args.output} (sample {args.index}: {rec['file_name']}, {w}x{h}, {n} light"
          f"{'s' * (n != 1)})")
    return 0


def _check_output_suffix(path):
    if Path(path).suffix.lower() not in (".png", ".jpg", ".jpeg", ".bmp"):
        raise UsageError(f"output {path} must end in .png, .jpg, .jpeg or .bmp")
    if not Path(path).resolve().parent.is_dir():
        raise UsageError(f"folder of output {path} does not exist")


def run_composite(args) -> int:
    from lfw.color.composite import composite_srgb
    from lfw.io.images import read_rgb8, write_image
    flare, target = read_rgb8(args.flare), read_rgb8(args.target)
    if flare.shape != target.shape:
        raise UsageError(f"{args.flare} is {flare.shape[1]}x{flare.shape[0]} but {args.target} is "
                         f"{target.shape[1]}x{target.shape[0]}; sizes must match")
    _check_output_suffix(args.output)
    write_image(args.output, composite_srgb(target, flare, args.mode))
    print(f"wrote {args.output} (mode {args.mode})")
    return 0


def run_compare(args) -> int:
    try:
        from lfw.compare import color_ssim, gray_ssim, psnr
    except ImportError as exc:
        raise UsageError(f"`lfw compare` needs the 'compare' extras ({exc.name} is missing): "
                         "pip install 'lfw[compare]'") from None
    from lfw.io.images import read_rgb8
    a, b = read_rgb8(args.a), read_rgb8(args.b)
    if a.shape != b.shape:
        raise UsageError(f"{args.a} is {a.shape[1]}x{a.shape[0]} but {args.b} is {b.shape[1]}x{b.shape[0]}")
    print(f"gray SSIM {gray_ssim(a, b):.4f}  colour SSIM {color_ssim(a, b):.4f}  PSNR {psnr(a, b):.2f} dB")
    return 0


def run_presets(args) -> int:
    from lfw.presets import preset_description, preset_names, preset_path
    if args.action == "show":
        if not args.name:
            raise UsageError("`lfw presets show NAME` needs a preset name")
        path = preset_path(args.name)
        if path is None:
            from lfw.suggest import did_you_mean
            raise UsageError(f"no preset named {args.name!r}{did_you_mean(args.name, preset_names())} "
                             f"(presets: {', '.join(preset_names())})")
        print(path.read_text(encoding="utf-8"), end="")
        return 0
    names = preset_names()
    width = max(len(n) for n in names)
    for name in names:
        print(f"{name:<{width}}  {preset_description(name)}")
    return 0


def run_convert(args) -> int:
    from lfw.spec import save_spec
    template = load_template(args.lf_params, args.strict)
    save_spec(template, args.output, legacy=args.legacy, short=args.short)
    print(f"wrote {args.output} ({'legacy list' if args.legacy else 'object'} form)")
    return 0


def run_demo(args) -> int:
    from lfw.demo import write_demo
    try:
        written = write_demo(Path(args.folder))
    except OSError as exc:
        raise UsageError(f"cannot write the tour's files into {args.folder}: "
                         f"{exc.strerror or exc}{f' ({exc.filename})' if exc.filename else ''}") from None
    print(f"wrote {len(written)} file{'s' * (len(written) != 1)} to {args.folder}"
          + (": " + ", ".join(str(p.relative_to(args.folder)) for p in written) if written else " (all there already)"))
    return 0


def run_validate(args) -> int:
    from lfw.spec.budget import check
    template = load_template(args.lf_params, args.strict)  # its warnings on stderr
    cost = check(template, args.res_x, args.res_y)  # SpecError over the budget: exit 2 with the estimate
    kinds = ", ".join(e.type for e in template.elements) or "no elements"
    n, w = len(template.elements), len(template.warnings)
    verdict = f"OK, {w} warning{'s' * (w != 1)}" if w else "OK"
    print(f"{args.lf_params}: {verdict} ({n} element{'s' * (n != 1)}: {kinds}; "
          f"{'has ranges' if template.is_random else 'no ranges'}); {cost.describe()}")
    return 0
