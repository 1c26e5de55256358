"""Output layout: which files a sample writes, encoding them, writing them, checking they exist.

Paper layout (default): one image per sample, ``<stem>_lf.<fmt>`` or
``lf_0000.<fmt>``, in the output folder.

Paired layout (``--pairs``), one file per folder with the same stem:

* ``input/<stem>.<fmt>`` the flared image (8-bit sRGB; flare-only on black);
  PNG unless ``--format jpg``;
* ``gt/<stem>.jpg|.png`` the clean source exactly as decoded, at its own
  size: the source file itself (a byte copy) where every decoder reads it
  as those pixels (an 8-bit RGB JPEG or PNG without EXIF rotation:
  :func:`lfw.io.images.exact_copy_suffix`), else a lossless PNG of the decoded
  pixels; black on black (one compressed PNG, made once per size); with
  ``--gt-light`` the source plus the light-source layer, composited as
  ``input`` (PNG);
* ``flare/<stem>.png``   the flare layer alone, **16-bit sRGB-encoded** PNG:
  :func:`lfw.color.encode.encode_srgb16` of the layer (``rint(65535 *
  linear_to_srgb(clip(flare, 0, 1)))`` in float32, exactly). For
  ``--composite linear``,
  ``input == encode_srgb8(decode_srgb8(gt) + srgb_to_linear(flare / 65535))``
  up to rounding (clipping the layer at 1 loses nothing: the sum clips too);
* ``mask/<stem>.png``    8-bit single-channel light-core mask, 255 where the
  flare alone saturates (linear luminance >= 1), else 0; always compressed
  (stored as a 2-bit grey PNG by zlib, :mod:`lfw.io.maskpng`: every decoder
  reads 0 and 255 as uint8);
* ``flare_hdr/<stem>.exr`` (``--hdr``) the flare in linear light, unclipped,
  float32 RGB OpenEXR;
* ``light/``, ``scatter/``, ``reflect/`` ``<stem>.png`` (``--components``)
  the ``source``, ``scattering`` and ``reflective`` components, encoded as
  ``flare/``; where none is clipped their linear sum is the flare.

Flare7K++ layout (``--layout flare7k``), 8-bit sRGB PNGs on black:
``Scattering_Flare/Compound_Flare/<name>`` (source + scattering),
``Scattering_Flare/Light_Source/<name>`` (source alone) and
``Reflective_Flare/<name>`` (reflective); compound + reflective, in linear
light, is the whole flare.

PNG files (but ``mask/``) are written at ``--png-level`` (``options.png_level``):
0, the pairs default, stores them uncompressed (:mod:`lfw.io.pngstore`: at
1920x1080 about 4 ms and 6.2 MB an 8-bit file, 12.4 MB the 16-bit flare,
whose codes the compiled flare pass writes straight into the file); 1-9
compress them with zlib (:func:`lfw.io.images.png_params`: ~55 ms and ~125 ms,
about half and a third of the size).

A sample's files are one set: (path, payload) pairs from
:func:`sample_payloads`, written by :func:`write_sample`.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from lfw.io.atomic import write_file_set
from lfw.color.encode import encode_srgb8, encode_srgb16
from lfw.io.images import encode_bgr, encode_rgb

PAIR_FOLDERS = ("input", "gt", "flare", "mask")
HDR_FOLDER = "flare_hdr"
#: ``--components`` folder -> renderer component
COMPONENT_FOLDERS = {"light": "source", "scatter": "scattering", "reflect": "reflective"}
#: Flare7K++ flare-library role -> folder
FLARE7K_FOLDERS = {"input": "Scattering_Flare/Compound_Flare", "light": "Scattering_Flare/Light_Source",
                   "reflect": "Reflective_Flare"}
#: every folder any layout writes (where killed writes may have left temp files)
ALL_FOLDERS = PAIR_FOLDERS + (HDR_FOLDER,) + tuple(COMPONENT_FOLDERS) + tuple(FLARE7K_FOLDERS.values())


def sample_files(sample, options, gt_suffix: str = ".png") -> dict[str, str]:
    """Role -> path relative to the output folder (always has ``input``, the flared image).

    ``gt_suffix``: ``.jpg`` where gt/ is a copy of a JPEG source
    (:attr:`lfw.generate.Rendered.gt_file`), else ``.png``.
    """
    if options.layout == "flare7k":
        return {role: f"{folder}/{sample.out_name}" for role, folder in FLARE7K_FOLDERS.items()}
    if options.layout != "pairs":
        return {"input": sample.out_name}
    stem = Path(sample.out_name).stem
    files = {"input": f"input/{sample.out_name}", "gt": f"gt/{stem}{gt_suffix}",
             "flare": f"flare/{stem}.png", "mask": f"mask/{stem}.png"}
    if options.hdr:
        files["flare_hdr"] = f"{HDR_FOLDER}/{stem}.exr"
    if options.components:
        files.update({folder: f"{folder}/{stem}.png" for folder in COMPONENT_FOLDERS})
    return files


def make_folders(output: Path, files: dict[str, str]) -> None:
    """Create the output folder and the folders of ``files``; OSError if impossible."""
    output.mkdir(parents=True, exist_ok=True)
    for rel in files.values():
        (output / rel).parent.mkdir(parents=True, exist_ok=True)


def sample_payloads(output: Path, files: dict[str, str], rendered, options, workspace=None) -> list[tuple[Path, object]]:
    """(path, payload) for every file of a sample (every role of ``files``), ``input`` last.

    A payload is the file's bytes (gt/ copied from the source) or a function
    returning them: each layer is encoded once, when its file is written. A
    new layer joins the set by adding its role to :func:`sample_files` and
    its encoder to :func:`_encoders`. ``workspace``: where stored PNGs are laid
    out (:mod:`lfw.workspace`; the payloads are valid until its next use).
    """
    encoders = _encoders(rendered, options, workspace)
    roles = [r for r in files if r != "input"] + ["input"]
    return [(output / files[role], encoders[role](Path(files[role]).suffix)) for role in roles]


#: Mask files are compressed whatever ``--png-level`` (mostly zeros): this zlib level where they are not run-shaped.
MASK_PNG_LEVEL = 1


def _encoders(rendered, options, workspace=None) -> dict:
    """Role -> (suffix -> payload: the file's bytes, or a function returning them)."""
    from lfw.io.exr import encode_exr

    level = options.png_level

    def image(get_rgb, quality=95, png_level=level, name="png"):
        return lambda suffix: (lambda: encode_rgb(get_rgb(), suffix, quality, png_level, workspace=workspace, name=name))

    layers = rendered.layers
    if options.layout == "flare7k":  # 8-bit sRGB on black; compound + reflective = the flare
        return {"input": image(lambda: encode_srgb8(layers["source"] + layers["scattering"]), name="png.input"),
                "light": image(lambda: encode_srgb8(layers["source"]), name="png.light"),
                "reflect": image(lambda: encode_srgb8(layers["reflective"]), name="png.reflect")}

    flare_files = []  # flare/ and mask/ files, made in one pass when the first is written

    def flare_file(index):
        def encode():
            if not flare_files:
                flare_files.extend(_flare_and_mask_files(rendered, level, workspace))
            return flare_files[index]
        return lambda suffix: encode

    encoders = {"input": image(lambda: rendered.image, options.quality, name="png.input"),
                "gt": _gt_encoder(rendered, level, workspace),
                "flare": flare_file(0),
                "mask": flare_file(1),
                HDR_FOLDER: lambda suffix: (lambda: encode_exr(rendered.flare))}
    for folder, component in COMPONENT_FOLDERS.items():
        encoders[folder] = image(lambda c=component: encode_srgb16(layers[c]), name=f"png.{folder}")
    return encoders


def _flare_and_mask_files(rendered, level: int, workspace=None) -> tuple:
    """(flare/ file, mask/ file): the 16-bit sRGB PNG at ``level`` (0: the
    stored file the render wrote the codes into) and the 8-bit mask PNG, from
    ``rendered.flare16`` (made with the composite), else from the float layer."""
    if rendered.flare16 is not None:
        codes_or_file, mask = rendered.flare16
    else:
        from lfw.pipeline import flare16_of
        codes_or_file, mask = flare16_of(rendered.flare, "stored" if level == 0 else "array", workspace)
    flare_file = (encode_bgr(codes_or_file, ".png", png_level=level) if isinstance(codes_or_file, np.ndarray)
                  else codes_or_file)
    return flare_file, _mask_file(mask)


def _mask_file(mask: np.ndarray):
    """mask/: a standard 2-bit grey PNG (:func:`lfw.io.maskpng.encode_mask_png`)."""
    from lfw.io.maskpng import encode_mask_png
    return encode_mask_png(mask)


def _gt_encoder(rendered, level: int, workspace=None):
    """gt/: the source file's own bytes where they stand for its pixels; the
    target encoded as PNG at ``level`` otherwise; black (no source) compressed
    once per size and reused: the same few kB for every sample."""
    if rendered.gt_file is not None:
        data = rendered.gt_file[1]
        return lambda suffix: data
    if rendered.gt is not None:
        return lambda suffix: (lambda: encode_rgb(rendered.gt, suffix, png_level=level, workspace=workspace,
                                                  name="png.gt"))
    h, w = rendered.image.shape[:2]
    return lambda suffix: (lambda: _black_png(w, h))


@lru_cache(maxsize=4)
def _black_png(width: int, height: int) -> bytes:
    return encode_bgr(np.zeros((height, width, 3), np.uint8), ".png", png_level=MASK_PNG_LEVEL).tobytes()


def write_sample(output: Path, files: dict[str, str], rendered, options, workspace=None) -> None:
    """Write a sample's files as one atomic set: all present, or none (stored PNGs
    laid out in ``workspace``, :mod:`lfw.workspace`, when given).

    Raises :class:`~lfw.io.atomic.FileWriteError` (an OSError) naming the
    file whose write failed; nothing of the sample is left behind.
    """
    write_file_set(sample_payloads(Path(output), files, rendered, options, workspace))


def record_files(record: dict) -> list:
    """Every file a log record names: ``file_name`` and each ``*_file_name``."""
    return [record.get("file_name")] + [v for k, v in record.items()
                                        if k.endswith("_file_name") and k != "file_name"]


def files_present(output: Path, record: dict) -> bool:
    """True when every file a log record names exists (the whole set with pairs)."""
    return all(isinstance(n, str) and (output / n).is_file() for n in record_files(record))
