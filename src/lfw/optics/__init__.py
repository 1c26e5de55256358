"""Physically based lens-flare optics: pure NumPy functions.

- cie: colour matching, XYZ -> linear sRGB, blackbody and lamp spectra
- aperture: pupil masks (circle / bladed polygon, dust, scratches, defocus)
- psf: diffraction PSFs, monochrome and spectral (cached)
- lens: lens prescriptions, dispersion, paraxial ABCD matrices
- ghosts: paraxial layout of the two-reflection ghosts of a lens

Units: mm (lens, sensor), nm (wavelength), radians (angles).

Names load with their submodule on first use (``lfw.optics.psf`` and OpenCV only
when a PSF is asked for).
"""

_APERTURE = (
    "ApertureSpec", "add_dust", "add_scratches", "aperture_mask", "aperture_sdf", "defocus_phase", "make_pupil",
    "pupil_radius_px"
)
_CIE = (
    "LAMP_NAMES", "XYZ_TO_LINEAR_SRGB", "band_colors", "blackbody", "cie_xyz_cmf", "lamp_spectrum", "rgb_cmf",
    "spectrum_to_linear_srgb", "xyz_to_linear_srgb"
)
_GHOSTS = (
    "RGB_WAVELENGTHS", "GhostLayout", "checked_lens", "ghost_intensities", "ghost_matrices", "ghost_pairs", "layout_ghosts",
    "pixel_to_field_angle", "reflecting_surfaces", "sensor_mm_to_pixel", "stop_radius_mm", "thin_film_reflectance"
)
_LENS = (
    "Lens", "Surface", "back_focal_distance", "builtin_lenses", "effective_focal_length", "load_lens",
    "load_lens_file", "parse_lens", "reflection_matrix", "refraction_matrix", "refractive_index", "system_matrix",
    "translation_matrix"
)
_PSF = (
    "DEFAULT_WAVELENGTHS", "airy_first_zero_px", "psf_mono", "psf_pixel_pitch_um", "psf_spectral", "psf_stack",
    "pupil_diameter_px"
)


def __getattr__(name: str):
    if name in _APERTURE:
        from lfw.optics import aperture as module
    elif name in _CIE:
        from lfw.optics import cie as module
    elif name in _GHOSTS:
        from lfw.optics import ghosts as module
    elif name in _LENS:
        from lfw.optics import lens as module
    elif name in _PSF:
        from lfw.optics import psf as module
    else:
        raise AttributeError(f"module 'lfw.optics' has no attribute {name!r}")
    return getattr(module, name)


__all__ = [*_APERTURE, *_CIE, *_GHOSTS, *_LENS, *_PSF]
