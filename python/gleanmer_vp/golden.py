"""The golden GMMap model in this process (the pybind11 module _golden): gleanmer-ref's map as
numpy arrays, its host construction speed, and occupancy queries."""

import math
import os

import numpy as np

from . import _golden
from .errors import InputError, MapFullError

# gleanmer-ref's options that change the map, with their CLI spelling's value checks.
_CHOICES = {
    "free_bases": ("pixel-rays", "occupied-gaussians"),
    "slope": ("exact", "approximate"),
    "number_format": ("float32", "float19"),
}
_RANGES = {
    "free_bases_rays": (1, 7),
    "slope_lag": (1, 16),
    "query_batch": (1, 1024),
    "capacity_kb": (1, 4 * 1024 * 1024 - 1),
}
_FLAGS = ("back_and_forth", "frame_cache", "skip_bad_frames", "chip")
_PATHS = ("tum", "tartanair")
# The chip's algorithm options (Gleanmer's free bases, approximate slope, float19 records).
_CHIP = {"free_bases": "occupied-gaussians", "free_bases_rays": 7, "slope": "approximate",
         "number_format": "float19"}


def builtin_scenarios():
    """The built-in scenario names: ['room', 'city', 'forest']."""
    return list(_golden.builtin_scenarios())


def check_scenario(scenario):
    """InputError unless `scenario` is a built-in name or an existing scenario JSON file."""
    if not isinstance(scenario, (str, os.PathLike)):
        raise InputError(f"scenario must be a name or a path, not {type(scenario).__name__}")
    s = os.fspath(scenario)
    names = builtin_scenarios()
    if s not in names and not os.path.isfile(s):
        raise InputError(f"scenario '{s}': neither a built-in ({', '.join(names)}) nor an "
                         "existing JSON file")
    return s


_MAX_FRAMES = 100000000  # the CLI's --frames range


def check_frames(frames):
    """InputError unless `frames` is None (all of the source's frames) or an int in [1, 1e8]."""
    if frames is None:
        return None
    if isinstance(frames, bool) or not isinstance(frames, (int, np.integer)):
        raise InputError(f"frames must be a whole number >= 1 or None, not {frames!r}")
    if not 1 <= frames <= _MAX_FRAMES:
        raise InputError(f"frames must be in [1, {_MAX_FRAMES}], not {frames}")
    return int(frames)


class GoldenMap:
    """A golden-model map. One row per Gaussian, in R-tree leaf order:

    means (N, 3) float32, covariances (N, 3, 3) float64 (L L^T of the stored Cholesky factor),
    boxes (N, 2, 3) float32 (the stored 2-sigma box: lo, hi), weights (N,) float32 (W, ray
    length), counts (N,) uint32 (pixels; 0 for free Gaussians), free / occupied (N,) bool,
    near_obstacle (N,) bool. ``fps`` is this host's construction speed (gleanmer-ref's
    construction_fps: frames / seconds spent integrating them).
    """

    def __init__(self, native):
        self._native = native
        arrays = native.gaussians()
        self.means = arrays["means"]
        self.covariances = arrays["covariances"]
        self.boxes = arrays["boxes"]
        self.weights = arrays["weights"]
        self.counts = arrays["counts"]
        self.free = arrays["free"]
        self.occupied = ~self.free
        self.near_obstacle = arrays["near_obstacle"]
        self.source = native.source
        self.frames = native.frames
        self.frames_skipped = native.frames_skipped
        self.construction_seconds = native.construction_seconds
        self.size = native.size
        self.params = native.params
        self.camera = native.camera

    @property
    def fps(self):
        s = self.construction_seconds
        return self.frames / s if s > 0 else math.nan

    @property
    def occupied_count(self):
        return int(self.size["occupied_gaussians"])

    @property
    def free_count(self):
        return int(self.size["free_gaussians"])

    def __len__(self):
        return len(self.weights)

    def query(self, points, variance=False):
        """Occupancy probability at each point: (M, 3) in, (M,) float32 out ((3,) in: a float).

        Batches of params['query_batch'] coordinates, as gleanmer-ref queries. With
        variance=True, returns (occupancy, variance).
        """
        pts = np.asarray(points, dtype=np.float32)
        try:
            occ, var = self._native.query(pts)
        except _golden.InputError as e:
            raise InputError(str(e)) from None
        except ValueError as e:
            raise InputError(str(e)) from None
        return (occ, var) if variance else occ

    def cross_section(self, z, resolution=0.05, bounds=None, max_cells=4_000_000):
        """Occupancy probability on the horizontal plane at height ``z`` (metres).

        Returns (grid, extent): grid (ny, nx) float32, row 0 at y0, column 0 at x0, one cell per
        ``resolution`` metres, sampled at the cells' centres; extent (x0, x1, y0, y1). ``bounds``
        (x0, x1, y0, y1) defaults to the Gaussians' boxes. More than ``max_cells`` cells is an
        InputError (a resolution too fine for the area), not an allocation that never ends.
        """
        if not isinstance(resolution, (int, float)) or not math.isfinite(resolution) or resolution <= 0:
            raise InputError(f"cross_section: resolution must be a positive number of metres, got {resolution!r}")
        if not isinstance(z, (int, float)) or not math.isfinite(z):
            raise InputError(f"cross_section: z must be a finite height in metres, got {z!r}")
        if bounds is None:
            if len(self) == 0:
                raise InputError("cross_section: the map has no Gaussians; give bounds=(x0, x1, y0, y1)")
            lo = self.boxes[:, 0, :2].min(axis=0)
            hi = self.boxes[:, 1, :2].max(axis=0)
            bounds = (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]))
        try:
            x0, x1, y0, y1 = (float(b) for b in bounds)
        except (TypeError, ValueError):
            raise InputError(f"cross_section: bounds must be (x0, x1, y0, y1), got {bounds!r}") from None
        if not all(math.isfinite(b) for b in (x0, x1, y0, y1)) or x1 <= x0 or y1 <= y0:
            raise InputError(f"cross_section: bounds must be finite with x0 < x1 and y0 < y1, got {bounds!r}")
        nx = max(1, math.ceil((x1 - x0) / resolution))
        ny = max(1, math.ceil((y1 - y0) / resolution))
        if nx * ny > max_cells:
            raise InputError(f"cross_section: {nx} x {ny} cells at {resolution} m is more than "
                             f"max_cells={max_cells}; use a coarser resolution or smaller bounds")
        xs = x0 + (np.arange(nx, dtype=np.float64) + 0.5) * resolution
        ys = y0 + (np.arange(ny, dtype=np.float64) + 0.5) * resolution
        gx, gy = np.meshgrid(xs, ys)
        pts = np.stack([gx.ravel(), gy.ravel(), np.full(gx.size, float(z))], axis=1)
        grid = self.query(pts).reshape(ny, nx)
        return grid, (x0, x0 + nx * resolution, y0, y0 + ny * resolution)

    def __repr__(self):
        return (f"GoldenMap({self.source}, {self.frames} frames: {self.occupied_count} occupied, "
                f"{self.free_count} free Gaussians, {self.fps:.1f} fps)")


def golden(scenario="room", frames=60, **options):
    """Builds the golden model's map of `frames` frames of `scenario` in this process.

    Options (gleanmer-ref's, with underscores): free_bases ('pixel-rays' |
    'occupied-gaussians'), free_bases_rays (1, 6, 7), slope ('exact' | 'approximate'),
    slope_lag, number_format ('float32' | 'float19'), query_batch, capacity_kb (default 65536),
    chip=True (the chip's options: occupied-gaussians, 7 rays, approximate, float19),
    tum=DIR / tartanair=DIR (a recorded sequence instead of the scenario), back_and_forth,
    frame_cache (default True), skip_bad_frames. frames=None: every frame of the source.
    """
    for k in options:
        if k not in _CHOICES and k not in _RANGES and k not in _FLAGS and k not in _PATHS:
            known = ", ".join(sorted([*_CHOICES, *_RANGES, *_FLAGS, *_PATHS]))
            raise InputError(f"golden: unknown option '{k}' (known: {known})")
    if options.pop("chip", False):
        options = {**_CHIP, **options}
    tum = options.get("tum") or ""
    tartanair = options.get("tartanair") or ""
    if not tum and not tartanair:
        scenario = check_scenario(scenario)
    else:
        scenario = ""
    frames = check_frames(frames)
    for k, allowed in _CHOICES.items():
        v = options.get(k)
        if v is not None and v not in allowed:
            raise InputError(f"golden: {k} = {v!r}: expected one of {', '.join(allowed)}")
    for k, (lo, hi) in _RANGES.items():
        v = options.get(k)
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, np.integer))
                              or not lo <= v <= hi):
            raise InputError(f"golden: {k} = {v!r}: expected a whole number in [{lo}, {hi}]")
    if options.get("free_bases_rays") not in (None, 1, 6, 7):
        raise InputError(f"golden: free_bases_rays = {options['free_bases_rays']}: expected 1, 6 or 7")
    try:
        native = _golden.GoldenMap(
            scenario=scenario, tum=os.fspath(tum), tartanair=os.fspath(tartanair),
            frames=-1 if frames is None else frames,
            back_and_forth=bool(options.get("back_and_forth", False)),
            frame_cache=bool(options.get("frame_cache", True)),
            free_bases=options.get("free_bases") or "",
            free_bases_rays=int(options.get("free_bases_rays") or 0),
            slope=options.get("slope") or "", slope_lag=int(options.get("slope_lag") or 0),
            number_format=options.get("number_format") or "",
            query_batch=int(options.get("query_batch") or 0),
            capacity_kb=int(options.get("capacity_kb") or 65536),
            skip_bad_frames=bool(options.get("skip_bad_frames", False)))
    except _golden.InputError as e:
        raise InputError(str(e)) from None
    except _golden.MapFullError as e:
        raise MapFullError(str(e)) from None
    return GoldenMap(native)
