"""Terrains: GeoTIFFs read through rioxarray, and synthetic terrains for examples and tests
(patches of catalogue soils with spatially correlated noise, and a fractal elevation)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from bekker._errors import FileError, InputError

Floats = npt.NDArray[np.float64]
PathLike = Union[str, "os.PathLike[str]"]

#: The catalogue soils of a synthetic terrain's patches (``bekker.soils()`` names): two sands,
#: a loam and a clay, so that a tracked and a wheeled vehicle differ across the map.
SYNTHETIC_SOILS = ("dry-sand-lll", "sandy-loam-lll", "sandy-loam-michigan",
                   "clayey-soil-thailand")


def _open_one(path: PathLike, chunks: Optional[Any]) -> Any:
    """One GeoTIFF as a Dataset: a variable a band, named by the band's description (its
    name), or by the file's stem for a file of one band without one; no-data as NaN."""
    import rioxarray

    if not Path(path).is_file():
        raise FileError(f"cannot read {path}: no such file")
    opened: Any = rioxarray.open_rasterio(path, chunks=chunks, masked=True, band_as_variable=True)
    names: Dict[str, str] = {}
    for name, variable in opened.data_vars.items():
        described = variable.attrs.get("long_name") or variable.attrs.get("description")
        names[str(name)] = str(described) if described else str(name)
    if len(names) == 1:
        # One band: the file's stem names it (kphi.tif is kphi), whatever its description.
        names = {k: Path(path).stem for k in names}
    elif len(set(names.values())) < len(names):
        # Bands without distinct names keep rioxarray's band_1, band_2, …
        names = {k: k for k in names}
    return opened.rename({k: v for k, v in names.items() if k != v})


def open_terrain(paths_or_dataset: Union[PathLike, Sequence[PathLike], Mapping[str, PathLike], Any],
                 chunks: Optional[Any] = None) -> Any:
    """A terrain for ``mobility``: an ``xarray.Dataset`` as it is, or GeoTIFFs read through
    rioxarray, keeping their CRS and transform (the ``spatial_ref`` coordinate): one
    multi-band file whose bands are named (their descriptions: ``kc``, ``kphi``,
    ``elevation``, …), a list of files (each band named, or a one-band file by its stem:
    ``kphi.tif`` is ``kphi``) or a dict of variable name to file. The rasters must share
    their grid. No-data values read as NaN. ``chunks`` (e.g. ``{"x": 512, "y": 512}``) opens
    them with Dask, for a lazy map: a worker then holds the chunks it computes, and GDAL's
    block cache (``GDAL_CACHEMAX``, by default 5 % of the machine's memory in each process)
    the tiles it has read, so that a map larger than a cluster's memory wants
    ``GDAL_CACHEMAX`` (in MB) set in its workers' environment.
    """
    import xarray as xr

    if isinstance(paths_or_dataset, xr.Dataset):
        return paths_or_dataset
    if isinstance(paths_or_dataset, (str, os.PathLike)):
        return _open_one(paths_or_dataset, chunks)
    if isinstance(paths_or_dataset, Mapping):
        parts = []
        for name, path in paths_or_dataset.items():
            one = _open_one(path, chunks)
            if len(one.data_vars) != 1:
                raise InputError(f"{path}: {len(one.data_vars)} bands for one variable {name}",
                                 str(name))
            parts.append(one.rename({list(one.data_vars)[0]: str(name)}))
    else:
        parts = [_open_one(path, chunks) for path in paths_or_dataset]
    try:
        return xr.merge(parts, join="exact", compat="no_conflicts",
                        combine_attrs="drop_conflicts")
    except ValueError as error:
        raise InputError(f"the rasters do not share one grid: {error}", "terrain") from None


def _field(rng: np.random.Generator, shape: Tuple[int, int], beta: float) -> Floats:
    """Gaussian noise of mean 0 and variance 1 over ``shape`` whose power spectrum falls as
    k^-beta (spectral synthesis: white noise filtered in Fourier space): beta = 2H + 2 gives
    a surface of Hurst exponent H, a larger beta a smoother field."""
    white = rng.standard_normal(shape)
    ky = np.fft.fftfreq(shape[0])[:, None]
    kx = np.fft.fftfreq(shape[1])[None, :]
    k = np.hypot(ky, kx)
    k[0, 0] = np.inf
    field = np.real(np.fft.ifft2(np.fft.fft2(white) * k ** (-beta / 2.0)))
    field -= field.mean()
    sd = field.std()
    result: Floats = field / sd if sd > 0 else field
    return result


def _soil_layers(rng: np.random.Generator, shape: Tuple[int, int]) -> Tuple[Dict[str, Floats], Any]:
    """The soil keys of patches of the catalogue soils ``SYNTHETIC_SOILS`` (imperial, the
    catalogue's units), each modulus and the cohesion scaled by exp(0.15 · noise) and the
    friction angle moved by 1.5° · noise, the noise spatially correlated; and the patches."""
    import bekker

    catalogue = {entry["name"]: entry for entry in bekker.soils()}
    soils = [catalogue[name] for name in SYNTHETIC_SOILS]
    # The patches: the soil whose smooth field is the highest at a cell.
    patches = np.argmax(np.stack([_field(rng, shape, 4.0) for _ in soils]), axis=0)
    noise = _field(rng, shape, 3.0)
    layers: Dict[str, Floats] = {}
    for key in ("cohesion", "friction_angle_deg", "kc", "kphi", "n"):
        values = np.array([float(soil[key]) for soil in soils])[patches]
        if key in ("cohesion", "kc", "kphi"):
            values = values * np.exp(0.15 * noise)
        elif key == "friction_angle_deg":
            values = values + 1.5 * noise
        layers[key] = values
    return layers, patches


def synthetic_terrain(shape: Tuple[int, int], resolution: float, seed: int) -> Any:
    """A synthetic terrain for examples and tests, the same for the same arguments: an
    ``xarray.Dataset`` of ``shape`` (ny, nx) cells of ``resolution`` metres (x east from
    resolution/2, y north, the first row the northernmost), with patches of four catalogue
    soils (``SYNTHETIC_SOILS``: ``cohesion`` psi, ``friction_angle_deg``, ``kc``
    lb/in^(n+1), ``kphi`` lb/in^(n+2), ``n``; the catalogue's imperial units, so for an
    imperial scenario, ``attrs["units"]``), spatially correlated noise on them, a spread
    ``kphi_cv`` of 0.25 and ``friction_angle_deg_sd`` of 2°, and a fractal ``elevation`` (m;
    Hurst exponent 0.8, scaled to an RMS slope of 6°). ``soil_patch`` (an attribute, not a
    variable) names the patches' soils in order and the ``soil_patch`` coordinate holds each
    cell's patch.
    """
    import xarray as xr

    try:
        ny, nx = (int(shape[0]), int(shape[1]))
    except (TypeError, ValueError, IndexError):
        raise InputError(f"shape = {shape!r}: expected (ny, nx)", "shape") from None
    if ny < 2 or nx < 2 or ny * nx > 10**8:
        raise InputError(f"shape = {shape!r}: allowed 2 to 10^8 cells, at least 2 a side",
                         "shape")
    if not (isinstance(resolution, (int, float)) and np.isfinite(resolution) and resolution > 0):
        raise InputError(f"resolution = {resolution!r}: expected metres > 0", "resolution")
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**64:
        raise InputError(f"seed = {seed!r} is out of range: allowed [0, 2^64 - 1]", "seed")
    rng = np.random.default_rng(seed)
    layers, patches = _soil_layers(rng, (ny, nx))
    elevation = _field(rng, (ny, nx), 2 * 0.8 + 2.0)
    gy, gx = np.gradient(elevation, resolution)
    rms = float(np.sqrt(np.mean(gx**2 + gy**2)))
    elevation *= np.tan(np.radians(6.0)) / rms if rms > 0 else 1.0
    data: Dict[str, Any] = {key: (("y", "x"), values) for key, values in layers.items()}
    data["kphi_cv"] = (("y", "x"), np.full((ny, nx), 0.25))
    data["friction_angle_deg_sd"] = (("y", "x"), np.full((ny, nx), 2.0))
    data["elevation"] = (("y", "x"), elevation)
    x = (np.arange(nx) + 0.5) * resolution
    y = (ny - np.arange(ny) - 0.5) * resolution
    coords: Dict[str, Any] = {"y": y, "x": x, "soil_patch": (("y", "x"), patches)}
    attrs: Dict[str, Any] = {"units": "imperial", "soil_patch": list(SYNTHETIC_SOILS)}
    return xr.Dataset(data, coords=coords, attrs=attrs)
