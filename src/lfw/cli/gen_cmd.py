"""``lfw gen``: the paper's mass production of flared images, without Blender."""
from __future__ import annotations

import argparse
import os
import secrets
import sys
from pathlib import Path

from lfw.cli.common import (
    UsageError,
    add_size_options,
    add_spec_option,
    check_budget,
    check_size,
    info,
    load_template,
    positive_int,
    warn,
    warn_if_faded_out,
)
from lfw.color.composite import MODES
from lfw.dataset.layouts import LAYOUTS
from lfw.dataset.plan import GenOptions
from lfw.options import COLOR_MODES, FlareOptions, OptionError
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
Reflective_Flare; its own size and a light near the center: see --layout).

examples:
  lfw gen -lf lf_spark.json -s photos -o out
  lfw gen -s 100 -o flares -rx 1280 -ry 720 --seed 7
  lfw gen -s photos -o pairs --pairs --origin auto --lights 1-3 --workers 8
  lfw gen -s photos -o pairs --pairs --hdr --components --gt-light
  lfw gen -s 1000 -o Flare7K_lfw --layout flare7k --seed 1
  lfw gen -lf smartphone -s night_photos -o out --origin auto --color auto
  lfw gen -s photos -o /shared/out --scheduler tcp://10.0.0.5:8786
"""


def _per_layout(value) -> str:
    """``value(layout)`` for each layout, as help text: ``jpg (paper), png (pairs), ...``."""
    return ", ".join(f"{value(layout)} ({name})" for name, layout in LAYOUTS.items())


def register(sub) -> None:
    p = sub.add_parser("gen", help="flare a folder of images, or make N flare-only images",
                       description=HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_spec_option(p, default=DEFAULT_PRESET)
    p.add_argument("-s", "--source", required=True,
                   help="folder of source images, or an integer N (N flare-only images on black)")
    p.add_argument("-o", "--output", required=True, help="output folder (created if missing)")
    add_size_options(p)
    p.set_defaults(res_x=None, res_y=None)  # the layout's size
    p.add_argument("-oi", "--outside_image", "--outside-image", dest="outside_image", type=float,
                   default=FlareOptions.outside_image,
                   help="how far the light may go outside the frame, percent of the image size "
                        f"(default {FlareOptions.outside_image:g})")
    p.add_argument("--seed", type=int, default=None,
                   help="root seed; same seed and inputs -> identical outputs (default: random, or the "
                        "seed logged in OUTPUT when resuming)")
    p.add_argument("--composite", choices=MODES, default=FlareOptions.mode,
                   help=f"compositing mode for folder runs (default {FlareOptions.mode}: additive light in "
                        "linear sRGB)")
    p.add_argument("--format", choices=("jpg", "png"), default=None,
                   help=f"format of the flared images (default: {_per_layout(lambda lay: lay.formats[0])})")
    p.add_argument("--quality", type=int, default=GenOptions.quality,
                   help=f"JPEG quality 1-100 (default {GenOptions.quality})")
    p.add_argument("--pairs", action="store_true",
                   help="write input/, gt/, flare/ and mask/ with matching names (training pairs; "
                        "same as --layout pairs)")
    p.add_argument("--layout", choices=tuple(LAYOUTS), default=None,
                   help="paper (default: one flared image per source), pairs (as --pairs), flare7k "
                        "(a Flare7K++ flare library on black: Scattering_Flare/Compound_Flare, "
                        "Scattering_Flare/Light_Source, Reflective_Flare) or webdataset (the pairs in tar "
                        "shards: shard-000000.tar ..., one key per sample). Default size: "
                        + _per_layout(lambda lay: "x".join(map(str, lay.size))))
    p.add_argument("--shard-size", "--shard_size", dest="shard_size", type=positive_int, default=None, metavar="N",
                   help="with --layout webdataset: samples per tar shard (default 100)")
    p.add_argument("--transfer", choices=("srgb", "gamma2.2"), default="srgb",
                   help="with --layout flare7k: the files' 8-bit curve, srgb (default, exact sRGB) or "
                        "gamma2.2 (x^(1/2.2), what the Flare7K++ loader decodes: the exact linear flare there)")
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
                        "smaller). Default "
                        + _per_layout(lambda lay: lay.png_level) + "; mask/ is always compressed. Logged as "
                        "png_level")
    p.add_argument("--sensor", choices=("spec", "on", "off"), default="spec",
                   help="sensor noise (shot + read, linear light) on input/ and gt/: spec (default: the "
                        "spec's 'sensor' setting), on (the spec's sensor_* settings, else a phone at night) "
                        "or off; see docs/sensor.md")
    p.add_argument("--origin", default=None, metavar="random|auto|center|X,Y",
                   help="light position: random (default, the paper), auto (the image's own lamps: small, "
                        "clipped, glowing sources, not lit walls or glints; random where there are none), "
                        "center (or centre: within 10%% of the frame size of the center) or X,Y pixels "
                        "(column,row). Default: " + _per_layout(lambda lay: lay.origin))
    p.add_argument("--color", choices=COLOR_MODES, default=FlareOptions.color_mode,
                   help="flare colour: spec (default, the spec's global colour) or auto (with --origin auto: "
                        "each flare on a lamp takes the colour of the lamp's halo)")
    p.add_argument("--lights", default=None, metavar="K|A-B",
                   help="flares per image: K, or a range A-B drawn per image (default "
                        + "-".join(map(str, sorted(set(FlareOptions.lights)))) + ")")
    p.add_argument("--visible", action="store_true",
                   help="redraw a random light origin until its flare shows (not the paper's behaviour, "
                        "which keeps the flares its border fade puts out: black images on black)")
    p.add_argument("--workers", type=positive_int, default=None,
                   help=f"local worker processes (default: all cores, here {os.cpu_count()})")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a Dask cluster, e.g. tcp://host:8786 (sources and output on a shared "
                        "filesystem)")
    p.set_defaults(func=run)


#: option (Python name) -> its flag, for :class:`lfw.options.OptionError` messages
FLAGS = {"lights": "--lights", "origin": "--origin", "color": "--color", "mode": "--composite",
         "outside_image": "--outside_image", "quality": "--quality", "png_level": "--png-level",
         "layout": "--layout", "pairs": "--pairs", "hdr": "--hdr", "components": "--components",
         "gt_light": "--gt-light", "fmt": "--format", "source": "-s", "transfer": "--transfer",
         "shard_size": "--shard-size", "visible": "--visible"}


def usage_error(exc: OptionError) -> UsageError:
    """The options object's message with the CLI's flag names."""
    return UsageError(exc.named(FLAGS))


def run(args) -> int:
    from lfw.dataset import run_generation

    template = load_template(args.lf_params, args.strict)
    apply_sensor_option(template, args.sensor, args.composite)
    source, output = Path(args.source), Path(args.output).absolute()
    folder = source if source.is_dir() else None
    count = None if folder is not None else parse_count(args.source)
    options = parse_options(args, output, folder, seed=run_seed(args.seed, output))
    for message in light_warnings(template, options, args.lf_params):
        warn(message)
    if folder is not None:
        samples, size = plan_sources(folder, output, options), None
    else:
        samples, size = plan_count(count, options), (options.res_x, options.res_y)
    check_cost(template, options, size or _first_source_size(samples))
    report = _run_reporting_errors(run_generation, template, samples, options, size, args)
    return report_run(report, output, options.seed)


def parse_count(text: str) -> int:
    """``-s N``: a positive number of images on black."""
    try:
        count = int(text)
    except ValueError:
        raise UsageError(f"--source {text!r} is neither a folder nor a number of images") from None
    if count <= 0:
        raise UsageError(f"--source must be a positive number of images, got {count}")
    return count


def parse_options(args, output: Path, folder: Path | None, seed: int):
    """The run's :class:`~lfw.dataset.plan.GenOptions` from the flags, checked once (UsageError)."""
    from lfw.dataset.plan import gen_options
    from lfw.io.limits import max_pixels

    size = run_size(args, folder)
    if folder is None and not args.ref_image and size and None not in size:
        check_size(*size)  # the pixel limit first: it is what stops any format
    try:
        options = gen_options(output, layout=args.layout, pairs=args.pairs, size=size,
                              fmt=args.format, quality=args.quality, png_level=args.png_level, hdr=args.hdr,
                              components=args.components, gt_light=args.gt_light, origin=args.origin,
                              lights=FlareOptions.lights if args.lights is None else args.lights,
                              color=args.color, mode=args.composite,
                              outside_image=args.outside_image, seed=seed, max_pixels=max_pixels(), source=folder,
                              visible=args.visible, transfer=args.transfer, shard_size=args.shard_size)
    except OptionError as exc:
        raise usage_error(exc) from None
    if folder is None and not args.ref_image:
        check_size(options.res_x, options.res_y)
    return options


def light_warnings(template, options, spec_name) -> list[str]:
    """Warnings for a run whose light-source output would be black (the layout's
    ``no_light``, or ``--gt-light``) with a spec that has no LIGHT_SOURCE element."""
    if any(element.type == "LIGHT_SOURCE" for element in template.elements):
        return []
    if options.output_layout.no_light:
        what = options.output_layout.no_light
    elif options.gt_light:
        what = "--gt-light adds nothing: the target will be the source alone"
    else:
        return []
    return [f"spec {spec_name} has no LIGHT_SOURCE element: {what}; use a spec with one (the presets "
            f"default, dslr_zoom_sun, smartphone_night, double_gauss_street and dashcam_windshield_night "
            f"have one)"]


def run_size(args, folder: Path | None) -> tuple[int | None, int | None] | None:
    """(width, height) of images on black: -ri's size, else -rx/-ry (None: the layout's default)."""
    if folder is not None:
        return None
    if args.ref_image:
        from lfw.io.images import read_rgb8
        ref = read_rgb8(args.ref_image)
        return ref.shape[1], ref.shape[0]
    return args.res_x, args.res_y


def run_seed(seed: int | None, output: Path) -> int:
    """--seed, else the seed logged in OUTPUT (resuming), else a random one."""
    if seed is not None:
        return seed
    from lfw.dataset.resume import previous_root_seed
    logged = previous_root_seed(output) if output.is_dir() else None
    if logged is None:
        return secrets.randbits(32)
    info(f"lfw gen: resuming {output} with its logged seed {logged}")
    return logged


def apply_sensor_option(template, choice: str, composite: str) -> None:
    """``--sensor on|off`` sets the template's ``sensor`` global (``spec`` leaves it);
    UsageError where the sensor is on with a composite other than linear."""
    if choice != "spec":
        template.globals["sensor"] = 1 if choice == "on" else 0
        if "sensor" not in template.global_order:
            template.global_order.append("sensor")
    if composite != "linear" and template.globals.get("sensor", 0) != 0:
        raise UsageError(f"the sensor model (--sensor, or the spec's 'sensor') adds noise in linear light: "
                         f"use --composite linear, not {composite}")


def plan_sources(folder: Path, output: Path, options) -> list:
    """One sample per image of the --source folder (refusing an --output that is that folder)."""
    from lfw.dataset.plan import list_source_images, plan_folder, same_folder

    if same_folder(folder, output):
        raise UsageError(f"--output {output} is the --source folder; choose another folder "
                         "(source images are never overwritten)")
    images = [p.absolute() for p in list_source_images(folder, regular_only=False)]
    if not images:
        raise UsageError(f"--source {folder} holds no .png/.jpg/.jpeg/.bmp images")
    samples = plan_folder(images, options)
    _warn_renamed(images, samples)
    return samples


def check_cost(template, options, size: tuple[int, int] | None) -> None:
    """Refuse a spec over the render budget at the run's (first) image size, with its
    estimate, and warn when a fixed --origin puts the flare out of sight."""
    if size is None:
        return
    check_budget(template, *size)  # refused before anything is written
    if options.flare.origin_mode == "fixed":
        warn_if_faded_out(template, options.flare.origin, size[0], size[1], "--origin")


def _first_source_size(samples) -> tuple[int, int] | None:
    """(width, height) of the first readable source, from its header; None if there is none."""
    from lfw.io.limits import image_size
    for sample in samples:
        if sample.source is not None and sample.source.is_file():
            try:
                with open(sample.source, "rb") as f:
                    return image_size(f.read(1 << 16))
            except OSError:
                continue
    return None


def _warn_renamed(images, samples) -> None:
    """One warning listing the sources whose outputs do not carry their own stem."""
    renamed = [f"{p.name} -> {s.out_name}" for p, s in zip(images, samples)
               if Path(s.out_name).stem not in (p.stem, f"{p.stem}_lf")]
    if renamed:
        shown = ", ".join(renamed[:20]) + (f", ... ({len(renamed)} in all)" if len(renamed) > 20 else "")
        warn(f"{len(renamed)} source{'s' * (len(renamed) != 1)} renamed so that every source gets its own "
             f"files (names shared by another source, or hidden): {shown}")


def plan_count(count: int, options) -> list:
    from lfw.dataset.plan import plan_black
    return plan_black(count, options)


def progress_bar(total: int, initial: int):
    from tqdm import tqdm
    tqdm.monitor_interval = 0  # no monitor thread: workers can then be forked safely
    return tqdm(total=total, initial=initial, unit="img", desc="lfw gen", file=sys.stderr,
                disable=None, dynamic_ncols=True, smoothing=0.1)


def _run_reporting_errors(run_generation, template, samples, options, size, args):
    """Run; a stopped run, an unreachable scheduler or an unwritable output as one UsageError line."""
    from lfw.dataset import RunStopped
    from lfw.dataset.lock import OutputLocked
    from lfw.dataset.runner import SchedulerError
    from lfw.dataset.shards import OtherRun

    try:
        return run_generation(template, samples, options, size, args.workers, args.scheduler, progress_bar)
    except (SchedulerError, OutputLocked, OtherRun) as exc:
        raise UsageError(str(exc)) from None
    except RunStopped as exc:
        r = exc.report
        raise UsageError(f"{exc}; stopped after writing {r.written} image{'s' * (r.written != 1)} "
                         f"({r.written + r.kept} of {r.total} present, all kept; run again to resume)") from None
    except OSError as exc:
        if getattr(exc, "filename", None) is not None or exc.strerror:
            raise UsageError(f"cannot write to --output {options.output}: {exc.strerror or exc}") from None
        raise


def report_run(report, output: Path, seed: int) -> int:
    """Print the skipped sources and the run's one-line summary; 1 when sources were skipped."""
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
    if report.faded:
        info(f"lfw gen: {report.faded} of {report.written} flares fall outside the frame: the border fade "
             "puts every light of those images out, so they show no flare (black on black; the paper's "
             "behaviour; --visible redraws such origins)")
    return 1 if report.skipped else 0
