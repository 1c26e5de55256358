"""``lfw gen``: the paper's mass production of flared images, without Blender."""
from __future__ import annotations

import argparse
import os
import secrets
import sys
from pathlib import Path

from lfw.cli.common import UsageError, add_size_options, add_spec_option, info, load_template, positive_int, warn
from lfw.color.composite import MODES
from lfw.generate import LAYOUTS
from lfw.presets import DEFAULT_PRESET

HELP = """\
Render flares over every image of a folder (<stem>_lf.jpg at the image's own
size), or N flare-only images on black (lf_0000.jpg ...). The light origin is
uniform over the frame enlarged by --outside_image percent; ranges in the spec
are drawn anew for every image. The same --seed gives byte-identical files,
whatever --workers or --scheduler. Every image gets a line in
OUTPUT/metadata.jsonl (seed, light positions, the full sampled spec); a run
stopped at any point and started again with the same arguments writes only
what is missing.

--pairs writes input/ (flared, PNG), gt/ (the source exactly: a copy of an
8-bit RGB JPEG or PNG source, else PNG), flare/ (flare layer, 16-bit sRGB
PNG: read it with cv2.IMREAD_UNCHANGED) and mask/ (light core, 8-bit PNG)
with matching names. Their PNGs are stored uncompressed by default
(--png-level 0: fastest, and 3 or 6 bytes a pixel for an 8- or 16-bit file);
--png-level 1 compresses them with zlib (fewer bytes for several times the
CPU time; docs/performance.md has figures). --hdr
adds flare_hdr/ (OpenEXR, linear, unclipped), --components adds light/,
scatter/ and reflect/, and --gt-light keeps the light source in gt/. --layout flare7k writes a Flare7K++
flare library (Scattering_Flare/Compound_Flare, Scattering_Flare/Light_Source,
Reflective_Flare; 1440x1440, light near the centre unless -rx/-ry/--origin).

examples:
  lfw gen -lf lf_spark.json -s photos -o out
  lfw gen -s 100 -o flares -rx 1280 -ry 720 --seed 7
  lfw gen -s photos -o pairs --pairs --origin auto --lights 1-3 --workers 8
  lfw gen -s photos -o pairs --pairs --hdr --components --gt-light
  lfw gen -s 1000 -o Flare7K_lfw --layout flare7k --seed 1
  lfw gen -lf smartphone -s night_photos -o out --origin auto --color auto
  lfw gen -s photos -o /shared/out --scheduler tcp://10.0.0.5:8786
"""


def register(sub) -> None:
    p = sub.add_parser("gen", help="flare a folder of images, or make N flare-only images",
                       description=HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_spec_option(p, default=DEFAULT_PRESET)
    p.add_argument("-s", "--source", required=True,
                   help="folder of source images, or an integer N (N flare-only images on black)")
    p.add_argument("-o", "--output", required=True, help="output folder (created if missing)")
    add_size_options(p)
    p.set_defaults(res_x=None, res_y=None)  # 1920 x 1080, or 1440 x 1440 for --layout flare7k
    p.add_argument("-oi", "--outside_image", "--outside-image", dest="outside_image", type=float, default=20.0,
                   help="how far the light may go outside the frame, percent of the image size (default 20)")
    p.add_argument("--seed", type=int, default=None,
                   help="root seed; same seed and inputs -> identical outputs (default: random, or the "
                        "seed logged in OUTPUT when resuming)")
    p.add_argument("--composite", choices=MODES, default="linear",
                   help="compositing mode for folder runs (default linear: additive light in linear sRGB)")
    p.add_argument("--format", choices=("jpg", "png"), default=None,
                   help="format of the flared images (default jpg; png with --pairs and --layout flare7k)")
    p.add_argument("--quality", type=int, default=95, help="JPEG quality 1-100 (default 95)")
    p.add_argument("--pairs", action="store_true",
                   help="write input/, gt/, flare/ and mask/ with matching names (training pairs; "
                        "same as --layout pairs)")
    p.add_argument("--layout", choices=LAYOUTS, default=None,
                   help="paper (default: one flared image per source), pairs (as --pairs) or flare7k "
                        "(a Flare7K++ flare library on black: Scattering_Flare/Compound_Flare, "
                        "Scattering_Flare/Light_Source, Reflective_Flare; 1440x1440 unless -rx/-ry)")
    p.add_argument("--hdr", action="store_true",
                   help="with --pairs: also flare_hdr/<stem>.exr, the flare in linear light, unclipped "
                        "(float32 RGB OpenEXR)")
    p.add_argument("--components", action="store_true",
                   help="with --pairs: also light/, scatter/ and reflect/, the flare's light-source, "
                        "scattering and reflective layers (encoded as flare/)")
    p.add_argument("--gt-light", "--gt_light", dest="gt_light", action="store_true",
                   help="with --pairs: gt/ keeps the light source (source + light layer), the "
                        "Flare7K++ convention")
    p.add_argument("--png-level", "--png_level", dest="png_level", default=None, metavar="N",
                   help="PNG compression 0-9: 0 stores the pixels uncompressed (fastest, largest), "
                        "1-9 zlib levels (smaller files for more CPU time; higher: slower, a little "
                        "smaller). Default 0 with --pairs, 1 otherwise; "
                        "mask/ is always compressed. Logged as png_level")
    p.add_argument("--sensor", choices=("spec", "on", "off"), default="spec",
                   help="sensor noise (shot + read, linear light) on input/ and gt/: spec (default: the "
                        "spec's 'sensor' setting), on (the spec's sensor_* settings, else a phone at night) "
                        "or off; see docs/sensor.md")
    p.add_argument("--origin", default=None, metavar="random|auto|centre|X,Y",
                   help="light position: random (default, the paper), auto (the image's own lamps: small, "
                        "clipped, glowing sources, not lit walls or glints; random where there are none), "
                        "centre (within 10%% of the frame size of the centre; the default for --layout "
                        "flare7k) or X,Y pixels (column,row)")
    p.add_argument("--color", choices=("spec", "auto"), default="spec",
                   help="flare colour: spec (default, the spec's global colour) or auto (with --origin auto: "
                        "each flare on a lamp takes the colour of the lamp's halo)")
    p.add_argument("--lights", default="1", metavar="K|A-B",
                   help="flares per image: K, or a range A-B drawn per image (default 1)")
    p.add_argument("--workers", type=positive_int, default=None,
                   help=f"local worker processes (default: all cores, here {os.cpu_count()})")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a Dask cluster, e.g. tcp://host:8786 (sources and output on a shared "
                        "filesystem)")
    p.set_defaults(func=run)


def parse_lights(text: str) -> tuple[int, int]:
    """``"K"`` or ``"A-B"`` -> (min, max) flares per image."""
    parts = text.replace(" ", "").split("-")
    try:
        if len(parts) not in (1, 2):
            raise ValueError
        lo, hi = int(parts[0]), int(parts[-1])
    except ValueError:
        raise UsageError(f"--lights must be K or A-B (e.g. 2 or 1-3), got {text!r}") from None
    if not 1 <= lo <= hi <= 64:
        raise UsageError(f"--lights must be between 1 and 64 with A <= B, got {text!r}")
    return lo, hi


def parse_png_level(text: str | None) -> int | None:
    """``--png-level``: an integer 0-9 (None when not given: the layout's default)."""
    if text is None:
        return None
    try:
        level = int(text.strip())
    except ValueError:
        level = None
    if level is None or not 0 <= level <= 9:
        raise UsageError(f"--png-level must be an integer from 0 (stored, fastest) to 9 (smallest), got {text!r}")
    return level


def resolve_layout(args) -> tuple[str, str]:
    """-> (layout, format of the flared images) from --layout/--pairs/--format/--hdr/..."""
    layout = args.layout or ("pairs" if args.pairs else "paper")
    if args.pairs and layout != "pairs":
        raise UsageError(f"--pairs is --layout pairs; it cannot be combined with --layout {layout}")
    extras = [flag for flag, on in (("--hdr", args.hdr), ("--components", args.components),
                                    ("--gt-light", args.gt_light)) if on]
    if extras and layout != "pairs":
        raise UsageError(f"{', '.join(extras)} add{'s' * (len(extras) == 1)} files to training pairs: "
                         f"use {'it' if len(extras) == 1 else 'them'} with --pairs")
    if layout == "flare7k":
        if args.format == "jpg":
            raise UsageError("--layout flare7k writes PNG files (as Flare7K++); drop --format jpg")
        return layout, "png"
    return layout, args.format or ("png" if layout == "pairs" else "jpg")


def apply_sensor_option(template, choice: str) -> None:
    """``--sensor on|off`` sets the template's ``sensor`` global (``spec`` leaves it)."""
    if choice == "spec":
        return
    template.globals["sensor"] = 1 if choice == "on" else 0
    if "sensor" not in template.global_order:
        template.global_order.append("sensor")


def parse_origin_option(text: str):
    """``random`` | ``auto`` | ``centre`` | ``X,Y`` -> (mode, (x, y) or None)."""
    from lfw.origins import parse_origin
    if text in ("random", "auto", "centre", "center"):
        return text.replace("center", "centre"), None
    try:
        return "fixed", parse_origin(text)
    except ValueError as exc:
        raise UsageError(f"--origin must be random, auto, centre or X,Y: {exc}") from None


def _check_size(width: int, height: int) -> None:
    """UsageError when -rx x -ry is over the pixel limit (before anything is written)."""
    from lfw.io.limits import OutputTooLarge, check_output_size
    try:
        check_output_size(width, height, "the image size (-rx x -ry)")
    except OutputTooLarge as exc:
        raise UsageError(str(exc)) from None


def _warn_renamed(images, samples) -> None:
    """One warning listing the sources whose outputs do not carry their own stem."""
    renamed = [f"{p.name} -> {s.out_name}" for p, s in zip(images, samples)
               if Path(s.out_name).stem not in (p.stem, f"{p.stem}_lf")]
    if renamed:
        shown = ", ".join(renamed[:20]) + (f", ... ({len(renamed)} in all)" if len(renamed) > 20 else "")
        warn(f"{len(renamed)} source{'s' * (len(renamed) != 1)} renamed so that every source gets its own "
             f"files (names shared by another source, or hidden): {shown}")


def run(args) -> int:
    from lfw.dataset import RunStopped, run_generation
    from lfw.dataset.lock import OutputLocked
    from lfw.dataset.resume import previous_root_seed
    from lfw.dataset.runner import SchedulerError
    from lfw.generate import GenOptions, list_source_images, plan_black, plan_folder, same_folder
    from lfw.io.images import read_rgb8
    from lfw.io.limits import max_pixels

    if not 0 <= args.outside_image <= 1000:
        raise UsageError(f"--outside_image must be a percentage between 0 and 1000, got {args.outside_image}")
    if not 1 <= args.quality <= 100:
        raise UsageError(f"--quality must be between 1 and 100, got {args.quality}")
    lights = parse_lights(args.lights)
    png_level = parse_png_level(args.png_level)
    layout, fmt = resolve_layout(args)
    template = load_template(args.lf_params, args.strict)
    apply_sensor_option(template, args.sensor)
    if args.composite != "linear" and template.globals.get("sensor", 0) != 0:
        raise UsageError(f"the sensor model (--sensor, or the spec's 'sensor') adds noise in linear light: "
                         f"use --composite linear, not {args.composite}")
    source, output = Path(args.source), Path(args.output).absolute()
    if layout == "flare7k" and source.is_dir():
        raise UsageError("--layout flare7k makes a flare library on black: give -s N (a number of "
                         f"flares), not the folder {source}")
    default_size = (1440, 1440) if layout == "flare7k" else (1920, 1080)
    args.res_x = args.res_x or default_size[0]
    args.res_y = args.res_y or default_size[1]
    size = None
    if source.is_dir():
        if same_folder(source, output):
            raise UsageError(f"--output {output} is the --source folder; choose another folder "
                             "(source images are never overwritten)")
        images = [p.absolute() for p in list_source_images(source, regular_only=False)]
        if not images:
            raise UsageError(f"--source {source} holds no .png/.jpg/.jpeg/.bmp images")
        samples = plan_folder(images, fmt, layout == "pairs")
        _warn_renamed(images, samples)
    else:
        try:
            count = int(args.source)
        except ValueError:
            raise UsageError(f"--source {args.source!r} is neither a folder nor a number of images") from None
        if count <= 0:
            raise UsageError(f"--source must be a positive number of images, got {count}")
        samples = plan_black(count, fmt, layout == "pairs")
        size = (args.res_x, args.res_y)
        if args.ref_image:
            ref = read_rgb8(args.ref_image)
            size = (ref.shape[1], ref.shape[0])
        else:
            _check_size(args.res_x, args.res_y)
    origin_mode, origin = parse_origin_option(args.origin or ("centre" if layout == "flare7k" else "random"))
    if args.color == "auto" and origin_mode != "auto":
        raise UsageError("--color auto takes each flare's colour from the lamp it sits on; "
                         f"use it with --origin auto (got --origin {args.origin or origin_mode})")
    seed = args.seed
    if seed is None:
        seed = previous_root_seed(output) if output.is_dir() else None
        if seed is not None:
            info(f"lfw gen: resuming {output} with its logged seed {seed}")
        else:
            seed = secrets.randbits(32)
    res_x, res_y = size or (args.res_x, args.res_y)
    options = GenOptions(output=output, res_x=res_x, res_y=res_y,
                         outside_image=args.outside_image, seed=seed, mode=args.composite, fmt=fmt,
                         quality=args.quality, origin=origin, origin_mode=origin_mode, lights=lights,
                         layout=layout, hdr=args.hdr, components=args.components, gt_light=args.gt_light,
                         color_mode=args.color, max_pixels=max_pixels(), png_level=png_level)

    def progress(total, initial):
        from tqdm import tqdm
        tqdm.monitor_interval = 0  # no monitor thread: workers can then be forked safely
        return tqdm(total=total, initial=initial, unit="img", desc="lfw gen", file=sys.stderr,
                    disable=None, dynamic_ncols=True, smoothing=0.1)

    try:
        report = run_generation(template, samples, options, size, args.workers, args.scheduler, progress)
    except (SchedulerError, OutputLocked) as exc:
        raise UsageError(str(exc)) from None
    except RunStopped as exc:
        r = exc.report
        raise UsageError(f"{exc}; stopped after writing {r.written} image{'s' * (r.written != 1)} "
                         f"({r.written + r.kept} of {r.total} present, all kept; run again to resume)") from None
    except OSError as exc:
        if getattr(exc, "filename", None) is not None or exc.strerror:
            raise UsageError(f"cannot write to --output {output}: {exc.strerror or exc}") from None
        raise
    if report.stale_lock:
        info(f"lfw gen: took over {output} from a run that was stopped "
             f"(PID {report.stale_lock.get('pid', '?')}, started {report.stale_lock.get('started', '?')})")
    for message in report.skipped:
        warn(f"skipping {message}")
    kept = f", {report.kept} already present" if report.kept else ""
    line = (f"lfw gen: wrote {report.written} image{'s' * (report.written != 1)} to {output}{kept} in "
            f"{report.elapsed:.1f} s ({report.rate:.1f} img/s), seed {seed}")
    if report.skipped:
        names = [m.split(":", 1)[0] for m in report.skipped]
        shown = ", ".join(Path(n).name for n in names[:10]) + (", ..." if len(names) > 10 else "")
        line += f"; skipped {len(names)} unreadable: {shown}"
    info(line)
    return 1 if report.skipped else 0
