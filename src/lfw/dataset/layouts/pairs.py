"""``pairs`` (``--pairs``): training pairs, one file per folder with the same stem.

* ``input/<stem>.<fmt>`` the flared image (8-bit sRGB; flare-only on black);
  PNG unless ``--format jpg``;
* ``gt/<stem>.jpg|.png`` the clean source exactly as decoded, at its own
  size: the source file itself (a byte copy) where every decoder reads it
  as those pixels (an 8-bit RGB JPEG or PNG without EXIF rotation:
  :func:`lfw.io.images.exact_copy_suffix`), else a lossless PNG of the decoded
  pixels; black on black (one compressed PNG, made once per size); with
  ``--gt-light`` the source plus the light-source layer, composited as
  ``input`` (PNG);
* ``flare/<stem>.png`` the flare layer alone, **16-bit sRGB-encoded** PNG:
  :func:`lfw.color.encode.encode_srgb16` of the layer (``rint(65535 *
  linear_to_srgb(clip(flare, 0, 1)))`` in float32, exactly). For
  ``--composite linear``,
  ``input == encode_srgb8(decode_srgb8(gt) + srgb_to_linear(flare / 65535))``
  up to rounding (clipping the layer at 1 loses nothing: the sum clips too);
* ``mask/<stem>.png`` 8-bit single-channel light-core mask, 255 where the
  flare alone saturates (linear luminance >= 1), else 0; always compressed
  (its runs deflated, :mod:`lfw.io.pngruns`; zlib at :data:`MASK_PNG_LEVEL`
  where it has too many);
* ``flare_hdr/<stem>.exr`` (``--hdr``) the flare in linear light, unclipped,
  float32 RGB OpenEXR;
* ``light/``, ``scatter/``, ``reflect/`` ``<stem>.png`` (``--components``)
  the ``source``, ``scattering`` and ``reflective`` components, encoded as
  ``flare/``; where none is clipped their linear sum is the flare.

PNG files (but ``mask/``) are written at ``--png-level``, by default 0:
stored uncompressed (:mod:`lfw.io.pngstore`), the flare pass writing the
16-bit codes straight into the file; 1-9 compress them with zlib
(:func:`lfw.io.images.png_params`: slower, a half to a third of the size).
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import PurePath

import numpy as np

from lfw.color.encode import encode_srgb16
from lfw.dataset.layouts._base import EXTRAS, Layout, image_payload, suffix_of
from lfw.io.images import encode_bgr, exact_copy_suffix
from lfw.pipeline import RenderRequest

PAIR_FOLDERS = ("input", "gt", "flare", "mask")
HDR_FOLDER = "flare_hdr"
#: ``--components`` folder -> renderer component
COMPONENT_FOLDERS = {"light": "source", "scatter": "scattering", "reflect": "reflective"}
#: Mask files are compressed whatever ``--png-level`` (mostly zeros): this zlib level where they are not run-shaped.
MASK_PNG_LEVEL = 1


class Pairs(Layout):
    name = "pairs"
    formats = ("png", "jpg")
    png_level = 0
    extras = EXTRAS
    folders = PAIR_FOLDERS + (HDR_FOLDER,) + tuple(COMPONENT_FOLDERS)

    def layered(self, options):
        return options.components or options.gt_light

    def request(self, options):
        return RenderRequest(mode=options.flare.mode, layers=self.layered(options), gt_light=options.gt_light,
                             keep_flare=options.hdr, flare16="stored" if options.png_level == 0 else "array")

    def out_name(self, stem, fmt):
        return f"{stem}.{fmt}"

    def files(self, out_name, options, gt_suffix=".png"):
        stem = PurePath(out_name).stem
        files = {"input": f"input/{out_name}", "gt": f"gt/{stem}{gt_suffix}",
                 "flare": f"flare/{stem}.png", "mask": f"mask/{stem}.png"}
        if options.hdr:
            files["flare_hdr"] = f"{HDR_FOLDER}/{stem}.exr"
        if options.components:
            files.update({folder: f"{folder}/{stem}.png" for folder in COMPONENT_FOLDERS})
        return files

    def gt_file(self, options, source_file):
        if options.gt_light or source_file is None:
            return None
        suffix = exact_copy_suffix(source_file)
        return (suffix, source_file) if suffix else None

    def payloads(self, rendered, options, files):
        from lfw.io.exr import encode_exr

        out, level = rendered.out, options.png_level
        flare_files: list = []  # flare/ and mask/ files, made in one pass when the first is written

        def flare_file(index):
            def encode():
                if not flare_files:
                    flare_files.extend(_flare_and_mask_files(out, level))
                return flare_files[index]
            return encode

        payloads = {"input": image_payload(lambda: out.image, suffix_of(files["input"]), options.quality, level),
                    "gt": _gt_payload(rendered, suffix_of(files["gt"]), level),
                    "flare": flare_file(0), "mask": flare_file(1)}
        if "flare_hdr" in files:
            payloads["flare_hdr"] = lambda: encode_exr(out.flare)
        for folder, component in COMPONENT_FOLDERS.items():
            if folder in files:
                payloads[folder] = image_payload(lambda c=component: encode_srgb16(out.layers[c]), ".png",
                                                 png_level=level)
        return payloads

    def writes_png(self, options):
        return True

    def log_fields(self, options):
        return {"flare_encoding": "srgb16"}

    def fingerprint(self, options):
        # gt/ was JPEG, then PNG; now the source file itself where it can be
        return {"pairs": True, "gt_format": "source"}


def _flare_and_mask_files(out, level: int) -> tuple:
    """(flare/ file, mask/ file): the 16-bit sRGB PNG at ``level`` (0: the
    stored file the render wrote the codes into) and the 8-bit mask PNG, from
    ``out.flare16`` (made with the composite), else from the float layer."""
    if out.flare16 is not None:
        codes_or_file, mask = out.flare16
    else:
        from lfw.pipeline import flare16_of
        codes_or_file, mask = flare16_of(out.flare, "stored" if level == 0 else "array")
    flare_file = (encode_bgr(codes_or_file, ".png", png_level=level) if isinstance(codes_or_file, np.ndarray)
                  else codes_or_file)
    return flare_file, _mask_file(mask)


def _mask_file(mask: np.ndarray):
    """mask/: its runs deflated (:mod:`lfw.io.pngruns`), zlib where it is not run-shaped."""
    from lfw.io.pngruns import encode_runs_png
    data = encode_runs_png(mask)
    return data if data is not None else encode_bgr(mask, ".png", png_level=MASK_PNG_LEVEL)


def _gt_payload(rendered, suffix: str, level: int):
    """gt/: the source file's own bytes where they stand for its pixels; the
    target encoded as PNG at ``level`` otherwise; black (no source) compressed
    once per size and reused: the same few kB for every sample."""
    if rendered.gt_file is not None:
        return rendered.gt_file[1]
    gt = rendered.out.gt
    if gt is not None:
        return image_payload(lambda: gt, suffix, png_level=level)
    h, w = rendered.out.image.shape[:2]
    return lambda: _black_png(w, h)


@lru_cache(maxsize=4)
def _black_png(width: int, height: int) -> bytes:
    return encode_bgr(np.zeros((height, width, 3), np.uint8), ".png", png_level=MASK_PNG_LEVEL).tobytes()


LAYOUT = Pairs()
