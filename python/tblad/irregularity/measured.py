"""Measured irregularity profiles from CSV files: reading, resampling, zero-phase band-pass.

CSV layout (comma-separated, one header row, ``#`` starts a comment line, blank lines skipped):

* header: ``x`` and either the four components ``vertical,alignment,cross_level,gauge`` or the four
  rails ``z_left,z_right,y_left,y_right`` (any column order; names are case-insensitive; no other
  columns); the header decides which;
* optionally a unit row right after the header, one unit per column, ``m`` or ``mm``
  (e.g. ``m,mm,mm,mm,mm``);
* data rows: numbers, x strictly increasing (m after the unit conversion).

Without a unit row every column is in m unless ``units="mm"`` is passed, which applies to the four
irregularity columns (x stays in m). Components map to rails by z_L = v + c/2, z_R = v − c/2,
y_L = a + g/2, y_R = a − g/2 (cross-level and gauge are differences, in length units).
"""
from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from typing import Dict, Optional, Sequence

import numpy as np

from .._lazy import LazyModule
from .profiles import CHANNELS, RailProfiles, rails_from_components
from .psd import COMPONENTS, band_omega
from .sampling import grid_points

signal = LazyModule("scipy.signal")  # imported on first use (tblad._lazy)

__all__ = ["MeasuredProfile", "read_profile_csv", "bandpass_wavelength", "load_measured_profiles"]

_UNITS = {"m": 1.0, "mm": 1.0e-3}


@dataclass(frozen=True, eq=False)
class MeasuredProfile:
    """A measured profile as read, converted to m.

    :param x: (n,) positions (m), strictly increasing, not necessarily uniform.
    :param columns: the four irregularity columns (m), each (n,); keys are ``COMPONENTS`` or
        ``CHANNELS`` according to ``layout``.
    :param layout: ``"components"`` or ``"rails"``.
    :param source: the file it came from.
    """

    x: np.ndarray
    columns: Dict[str, np.ndarray]
    layout: str
    source: str = ""

    def as_components(self) -> Dict[str, np.ndarray]:
        """The four components (m), converting from rails if needed."""
        if self.layout == "components":
            return dict(self.columns)
        c = self.columns
        return {"vertical": 0.5 * (c["z_left"] + c["z_right"]),
                "alignment": 0.5 * (c["y_left"] + c["y_right"]),
                "cross_level": c["z_left"] - c["z_right"], "gauge": c["y_left"] - c["y_right"]}


def read_profile_csv(path, *, units: Optional[str] = None) -> MeasuredProfile:
    """Read a measured-profile CSV (layout in the module docstring).

    :param path: the CSV file.
    :param units: ``None`` (unit row or m), ``"m"`` or ``"mm"`` for the irregularity columns; if the
        file has a unit row too, they must agree.
    :raises ValueError: on a missing/unknown/duplicate column, a bad unit, a non-numeric, NaN or
        infinite value, fewer than 2 rows, or x not strictly increasing; the message names the
        file, column and line.
    """
    name = os.fspath(path)
    if units is not None and units not in _UNITS:
        raise ValueError(f"units: expected 'm' or 'mm', got {units!r}")
    with open(name, newline="", encoding="utf-8") as fh:
        rows = [(i + 1, [c.strip() for c in r]) for i, r in enumerate(csv.reader(fh))]
    rows = [(ln, r) for ln, r in rows if r and any(r) and not r[0].startswith("#")]
    if not rows:
        raise ValueError(f"{name}: empty file; expected a header row x,vertical,... or x,z_left,...")
    hline, header = rows[0]
    header = [h.lower() for h in header]
    comp_set, rail_set = set(COMPONENTS), set(CHANNELS)
    cols = set(header)
    if len(cols) != len(header):
        raise ValueError(f"{name}, line {hline}: duplicate column names in {header}")
    if "x" not in cols:
        raise ValueError(f"{name}, line {hline}: missing column 'x' (position along the track, m)")
    if cols - {"x"} == comp_set:
        layout, names = "components", COMPONENTS
    elif cols - {"x"} == rail_set:
        layout, names = "rails", CHANNELS
    else:
        have = cols - {"x"}
        target = comp_set if len(have & comp_set) >= len(have & rail_set) else rail_set
        missing, extra = sorted(target - have), sorted(have - target)
        raise ValueError(
            f"{name}, line {hline}: columns must be x plus either {list(COMPONENTS)} or "
            f"{list(CHANNELS)}; missing {missing}, unexpected {extra}")
    data_rows = rows[1:]
    scale = {h: 1.0 for h in header}
    if data_rows and not _is_number(data_rows[0][1][0]):
        uline, urow = data_rows[0]
        if len(urow) != len(header):
            raise ValueError(f"{name}, line {uline}: unit row has {len(urow)} entries, header has {len(header)}")
        for h, u in zip(header, urow):
            if u.lower() not in _UNITS:
                raise ValueError(f"{name}, line {uline}: unit of column '{h}' must be 'm' or 'mm', got {u!r}")
            scale[h] = _UNITS[u.lower()]
            if units is not None and h != "x" and scale[h] != _UNITS[units]:
                raise ValueError(f"{name}, line {uline}: column '{h}' is in {u!r} but units={units!r} was "
                                 "given; drop one of them")
        data_rows = data_rows[1:]
    elif units is not None:
        for h in names:
            scale[h] = _UNITS[units]
    if len(data_rows) < 2:
        raise ValueError(f"{name}: expected at least 2 data rows, got {len(data_rows)}")
    values = np.empty((len(data_rows), len(header)))
    for i, (ln, r) in enumerate(data_rows):
        if len(r) != len(header):
            raise ValueError(f"{name}, line {ln}: {len(r)} values, expected {len(header)} ({','.join(header)})")
        for j, cell in enumerate(r):
            try:
                v = float(cell)
            except ValueError:
                raise ValueError(f"{name}, line {ln}, column '{header[j]}': not a number: {cell!r}") from None
            if not math.isfinite(v):
                raise ValueError(f"{name}, line {ln}, column '{header[j]}': NaN or infinite value {cell!r}")
            values[i, j] = v
    table = {h: values[:, j] * scale[h] for j, h in enumerate(header)}
    x = table["x"]
    bad = np.flatnonzero(np.diff(x) <= 0)
    if bad.size:
        ln = data_rows[bad[0] + 1][0]
        raise ValueError(f"{name}, line {ln}, column 'x': must be strictly increasing; "
                         f"{x[bad[0] + 1]!r} follows {x[bad[0]]!r}")
    return MeasuredProfile(x, {h: table[h] for h in names}, layout, name)


def _is_number(s: str) -> bool:
    try:
        float(s)
    except ValueError:
        return False
    return True


def bandpass_wavelength(values, dx_m: float, band_m: Sequence[float], *, order: int = 4) -> np.ndarray:
    """Zero-phase band-pass of a uniformly sampled profile, keeping wavelengths in ``band_m``.

    Butterworth band-pass of ``order`` in spatial frequency, cut-offs 1/λ_max and 1/λ_min (1/m),
    applied forward and backward (``scipy.signal.sosfiltfilt``, odd extension over λ_max at each
    end): no phase shift, magnitude |H|² (−6 dB at the cut-offs, roll-off 2×order×6 dB/octave
    outside). Ends: transients of a few λ_max remain; use a record that extends beyond the region
    of interest by 2–3 λ_max at each end.

    :param values: (n,) samples (any unit; returned in the same unit).
    :param dx_m: spacing (m).
    :param band_m: (λ_min, λ_max) in m with λ_min > 2·dx.
    """
    band_omega(band_m)
    lam_min, lam_max = (float(v) for v in band_m)
    if lam_min <= 2 * dx_m:
        raise ValueError(f"band_m: lambda_min = {lam_min} m must exceed 2*dx_m = {2*dx_m} m (Nyquist)")
    arr = np.asarray(values, dtype=np.float64)
    sos = signal.butter(order, [1.0 / lam_max, 1.0 / lam_min], btype="bandpass", fs=1.0 / dx_m,
                        output="sos")
    if arr.size < 16:
        raise ValueError(f"values: {arr.size} samples are too few to filter (need >= 16)")
    # odd extension over one λ_max at each end (scipy's default, 27 samples, is far shorter than
    # the filter's memory at this grid); it damps the end transients of slowly varying profiles
    padlen = min(arr.size - 1, int(round(lam_max / dx_m)))
    return signal.sosfiltfilt(sos, arr, padtype="odd", padlen=padlen)


def load_measured_profiles(path, *, x_range: Optional[Sequence[float]] = None, dx_m: float = 0.05,
                           band_m: Optional[Sequence[float]] = None, units: Optional[str] = None,
                           filter_order: int = 4) -> RailProfiles:
    """Measured CSV → :class:`RailProfiles` on the uniform grid x_range[0] + j·dx.

    Resampling is linear interpolation; with ``band_m`` the profile is band-pass filtered
    (:func:`bandpass_wavelength`) on a uniform grid over the whole measured span, aligned with the
    output grid, before it is cut to ``x_range``. Filtering is done per component (v, a, c, g).

    :param x_range: [x_start, x_end] (m) within the measured span; default the measured span.
    :param dx_m: output spacing (m); coarser than the measurement, it aliases unless ``band_m``
        removes wavelengths below 2·dx.
    :raises ValueError: if ``x_range`` is not covered by the measurement, or as :func:`read_profile_csv`.
    """
    prof = read_profile_csv(path, units=units)
    x = prof.x
    if x_range is None:
        x_range = (float(x[0]), float(x[-1]))
    x0, n = grid_points(x_range, dx_m)
    x_out = x0 + dx_m * np.arange(n)
    tol = 1e-9 * max(1.0, abs(x0), abs(x_out[-1]))
    if x_out[0] < x[0] - tol or x_out[-1] > x[-1] + tol:
        raise ValueError(f"x_range: [{x_out[0]:.6g}, {x_out[-1]:.6g}] m (grid end) is not inside the "
                         f"measured span [{x[0]:.6g}, {x[-1]:.6g}] m of {prof.source}")
    comps = prof.as_components()
    if band_m is None:
        out = {k: np.interp(x_out, x, v) for k, v in comps.items()}
    else:
        j0 = int(math.ceil((x[0] - x0) / dx_m - 1e-9))
        j1 = int(math.floor((x[-1] - x0) / dx_m + 1e-9))
        x_full = x0 + dx_m * np.arange(j0, j1 + 1)
        out = {}
        for k, v in comps.items():
            filt = bandpass_wavelength(np.interp(x_full, x, v), dx_m, band_m, order=filter_order)
            out[k] = filt[-j0: -j0 + n]
    info = {"kind": "measured", "source": prof.source, "layout": prof.layout, "dx_m": float(dx_m),
            "band_m": None if band_m is None else tuple(float(b) for b in band_m)}
    return rails_from_components(x_out, **out, info=info)
