"""Welch PSD estimates of profiles, and the estimate-against-target plot (the paper's Fig. 9 style)."""
from __future__ import annotations

import math
from typing import Dict, Mapping, Optional, Sequence, Tuple

import numpy as np

from .._lazy import LazyModule
from .profiles import RailProfiles
from .psd import COMPONENTS, PSD, TWO_PI

signal = LazyModule("scipy.signal")  # imported on first use (tblad._lazy)

__all__ = ["welch_psd", "estimate_psds", "plot_psd_comparison"]

_TITLES = {"vertical": "vertical profile", "alignment": "alignment", "cross_level": "cross-level",
           "gauge": "gauge"}


def welch_psd(values, dx_m: float, *, segment_m: float = 400.0, overlap: float = 0.5,
              window: str = "hann") -> Tuple[np.ndarray, np.ndarray]:
    """One-sided Welch PSD estimate of a uniformly sampled profile, in the package's convention.

    ``scipy.signal.welch`` with the given window (default Hann), segments of ``segment_m`` metres
    (default 400 m, so the longest default wavelength 80 m spans 5 cycles and the resolution is
    Δf = 1/400 1/m; shortened to the record if it is shorter), ``overlap`` (default 50 %), constant
    detrending per segment and density scaling; the result per cycle/m is converted to
    S(Ω) = S_f/(2π) at Ω = 2πf.

    :param values: (n,) profile samples in m.
    :param dx_m: spacing (m).
    :returns: ``(omega, S)``: (m,) frequencies in rad/m (the zero frequency dropped) and the PSD in
        m²/(rad/m).
    """
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim != 1 or arr.size < 8:
        raise ValueError(f"values: expected a 1-D array of at least 8 samples, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("values: contains NaN or infinite values")
    if not (math.isfinite(dx_m) and dx_m > 0):
        raise ValueError(f"dx_m: expected a spacing > 0 m, got {dx_m!r}")
    if not (math.isfinite(segment_m) and segment_m > 0):
        raise ValueError(f"segment_m: expected a segment length > 0 m, got {segment_m!r}")
    if not 0.0 <= overlap < 1.0:
        raise ValueError(f"overlap: expected a fraction in [0, 1), got {overlap!r}")
    nperseg = min(arr.size, max(8, int(round(segment_m / dx_m))))
    f, p = signal.welch(arr, fs=1.0 / dx_m, window=window, nperseg=nperseg,
                        noverlap=int(overlap * nperseg), detrend="constant",
                        return_onesided=True, scaling="density")
    return TWO_PI * f[1:], p[1:] / TWO_PI


def estimate_psds(profiles: RailProfiles, **welch_kw) -> Dict[str, Tuple[np.ndarray, np.ndarray]]:
    """:func:`welch_psd` of each component of ``profiles``: ``{component: (omega, S)}``."""
    return {k: welch_psd(v, profiles.dx, **welch_kw) for k, v in profiles.components().items()}


def plot_psd_comparison(estimates: Mapping[str, Tuple[np.ndarray, np.ndarray]],
                        targets: Optional[Mapping[str, PSD]] = None, *,
                        band_m: Optional[Sequence[float]] = None, axis: str = "frequency",
                        title: Optional[str] = None, out_png=None):
    """Draw Welch estimates against target PSDs, one log-log panel per component (2×2).

    The plot uses the per-cycle convention common in track standards and in the paper's Fig. 9:
    x is the spatial frequency f in 1/m (``axis="frequency"``) or the wavelength λ in m
    (``axis="wavelength"``); y is S_f = 2π S(Ω) in mm²/(1/m). Targets are drawn over ``band_m``
    (λ_min, λ_max) only, which is also marked by dotted lines.

    :param estimates: ``{component: (omega, S)}`` as from :func:`estimate_psds`.
    :param targets: ``{component: PSD}``; a missing component has no target line.
    :param out_png: if given, the figure is saved there (PNG, 150 dpi).
    :returns: the ``matplotlib.figure.Figure`` (created without pyplot, no global state).
    """
    from matplotlib.figure import Figure  # heavy import only when plotting

    if axis not in ("frequency", "wavelength"):
        raise ValueError(f"axis: expected 'frequency' or 'wavelength', got {axis!r}")
    targets = targets or {}
    if targets and band_m is None:
        raise ValueError("band_m: required to draw target PSDs (they are drawn over the band only)")
    fig = Figure(figsize=(10, 7), layout="constrained")
    axes = fig.subplots(2, 2).ravel()
    f_band = None if band_m is None else (1.0 / float(band_m[1]), 1.0 / float(band_m[0]))
    to_x = (lambda f: f) if axis == "frequency" else (lambda f: 1.0 / f)
    for ax, comp in zip(axes, COMPONENTS):
        ax.set_title(_TITLES[comp])
        drawn = False
        in_band = []  # y values inside the band, to set a lower limit above the leakage floor
        if comp in estimates:
            w, s = (np.asarray(a, dtype=np.float64) for a in estimates[comp])
            keep = (w > 0) & (s > 0)
            if f_band is not None:
                # plot one octave beyond the band, where the estimate's leakage is still visible
                f = w / TWO_PI
                keep &= (f >= 0.5 * f_band[0]) & (f <= 2.0 * f_band[1])
            if np.any(keep):
                y = TWO_PI * s[keep] * 1e6
                ax.plot(to_x(w[keep] / TWO_PI), y, lw=0.8, color="C0", label="Welch estimate")
                drawn = True
                if comp not in targets:
                    fk = w[keep] / TWO_PI
                    inside = (fk >= f_band[0]) & (fk <= f_band[1]) if f_band else np.ones(fk.size, bool)
                    if np.any(inside):
                        in_band.append(y[inside])
        if comp in targets:
            f = np.geomspace(f_band[0], f_band[1], 400)
            y = TWO_PI * targets[comp](TWO_PI * f) * 1e6
            ax.plot(to_x(f), y, lw=1.8, ls="--", color="C3", label="target PSD")
            drawn = True
            in_band.append(y[y > 0])
        if not drawn:
            ax.text(0.5, 0.5, "no irregularity", transform=ax.transAxes, ha="center", va="center")
            ax.set_xticks([])
            ax.set_yticks([])
            continue
        ax.set_xscale("log")
        ax.set_yscale("log")
        in_band = [y for y in in_band if y.size]
        if in_band:
            # two decades below the smallest in-band value: the band's content, not the leakage floor
            ax.set_ylim(bottom=1e-2 * float(np.min(np.concatenate(in_band))))
        if f_band is not None:
            for fb in f_band:
                ax.axvline(to_x(fb), color="0.5", lw=0.8, ls=":")
        if axis == "frequency":
            ax.set_xlabel("spatial frequency f (1/m)")
        else:
            ax.set_xlabel("wavelength λ (m)")
            ax.invert_xaxis()
        ax.set_ylabel("PSD S_f (mm²/(1/m))")
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    if out_png is not None:
        fig.savefig(out_png, dpi=150)
    return fig
