"""Vibration levels of an acceleration history: 1/3-octave band levels, band-limited, peak, running
RMS and the Wk-weighted Z vibration level.

Every function takes an acceleration history ``a`` in m/s² (a 1-D array, uniformly sampled) and its
sampling rate ``fs_hz`` in Hz, and returns levels in dB re ``A_REF`` = 1e-6 m/s²:
L = 20·log10(a_rms / 1e-6 m/s²) (or 20·log10(a_peak / 1e-6 m/s²) for the peak level). A level of no
energy is −inf dB (``None`` in :func:`levels_summary`).

Definitions (docs/levels.md gives the formulas, the filter checks and the measured numbers):

* 1/3-octave bands, base 10, IEC 61260-1:2014: exact mid-band frequency fm = 1000·10^(x/10) Hz,
  edges fm·10^(±1/20); nominal labels from the R10 series (…, 50, 63, 80, 100, 125, 160, 200 Hz …).
  Each band is a Butterworth band-pass of order 3 (6 poles) between the exact edges, designed by
  ``scipy.signal.butter`` in second-order sections and applied once, causally, with
  ``scipy.signal.sosfilt`` (class 1 of IEC 61260-1:2014 at every band 1–200 Hz for fs = 1 and
  2 kHz; tested).
* The event level of a filtered signal counts the output's energy including its ring-out after the
  last sample (the filter is run on the record followed by zeros until its slowest pole has decayed
  to 1e-8 in energy) and divides it by the record's duration: by Parseval this is the band energy
  of the record as given, with no loss to the filter's start-up. Segment levels use the output
  within the record only.
* Segments: consecutive, non-overlapping windows of ``segment_s`` seconds from the first sample;
  when the record is not a whole number of segments, one more segment of the same length ends at
  the last sample (it overlaps its neighbour); a record shorter than one segment is one segment.
  The "max" of a level is the largest segment level.
* Running RMS: rectangular window of ``window_s`` seconds (linear average of a² over the last
  window), or the exponential "slow" time weighting of ISO 8041 (τ = 1 s).
* Wk: the ISO 2631-1:1997 vertical (z-axis) frequency weighting from its analogue transfer
  functions (band-limiting high- and low-pass, acceleration–velocity transition, upward step),
  discretised section by section with the bilinear transform, each section prewarped at its own
  characteristic frequency. :func:`vlz` upsamples the record to at least 16 kHz before weighting,
  so the digital weighting follows the analogue one within 0.06 dB to 400 Hz.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Dict, List, Optional, Tuple

import numpy as np

from ._lazy import LazyModule

signal = LazyModule("scipy.signal")  # imported on first use (tblad._lazy)

__all__ = ["A_REF", "NYQUIST_FRACTION", "WK_PARAMETERS", "WD_PARAMETERS", "ISO2631_WEIGHTINGS",
           "WK_MIN_RATE_HZ", "iso2631_response", "iso2631_weighting_filter", "BandLevels", "LevelReading",
           "third_octave_centres", "third_octave_filter", "third_octave_band_levels", "max_band_level",
           "overall_level", "peak_level", "running_rms", "wk_weighting_filter", "wk_response", "vlz",
           "levels_summary"]

#: Reference acceleration of every level (m/s²): L = 20·log10(a / A_REF).
A_REF: float = 1e-6
#: A band (or cut-off) is resolved at fs_hz when its upper edge is below this fraction of fs_hz.
NYQUIST_FRACTION: float = 0.45
#: Order of the 1/3-octave Butterworth band-pass prototype (the band-pass has twice as many poles).
BAND_ORDER: int = 3
#: Order of the Butterworth band-pass of :func:`overall_level` and low-pass of :func:`peak_level`.
BROADBAND_ORDER: int = 4
#: ISO 2631-1:1997 Wk parameters (Hz, dimensionless): band limiting f1, f2 (Q1 = Q2 = 1/√2),
#: acceleration–velocity transition f3, f4, Q4, upward step f5, Q5, f6, Q6, gain K.
WK_PARAMETERS: Dict[str, float] = {"f1": 0.4, "f2": 100.0, "f3": 12.5, "f4": 12.5, "Q4": 0.63,
                                   "f5": 2.37, "Q5": 0.91, "f6": 3.35, "Q6": 0.91, "K": 1.0}
#: ISO 2631-1:1997 Wd parameters (horizontal x/y axes): the same band limiting as Wk, the
#: acceleration–velocity transition f3 = f4 = 2 Hz, Q4 = 0.63, no upward step, K = 1 (Annex A).
#: Read by tblad.evaluation; the weighting machinery below serves both.
WD_PARAMETERS: Dict[str, float] = {"f1": 0.4, "f2": 100.0, "f3": 2.0, "f4": 2.0, "Q4": 0.63,
                                   "K": 1.0}
#: The frequency weightings of ISO 2631-1:1997 this module implements, by name.
ISO2631_WEIGHTINGS: Dict[str, Dict[str, float]] = {"Wk": WK_PARAMETERS, "Wd": WD_PARAMETERS}
#: :func:`vlz` applies Wk at fs_hz·m, m the smallest integer with fs_hz·m ≥ this rate (Hz).
WK_MIN_RATE_HZ: float = 16000.0

_R10 = (1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0)
_Q12 = 1.0 / math.sqrt(2.0)
_RINGOUT_ENERGY = 1e-8
_SLOW_TAU_S = 1.0


# ------------------------------------------------------------------------------------------------
# Input checks (every message names the argument and what is allowed)
# ------------------------------------------------------------------------------------------------
def _check_a(a) -> np.ndarray:
    arr = np.asarray(a, dtype=np.float64)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError("a: expected a non-empty 1-D array of accelerations in m/s², "
                         f"got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("a: contains NaN or infinite values; only finite accelerations (m/s²) are allowed")
    return arr


def _check_positive(name: str, value, unit: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a finite number > 0 {unit}, got {value!r}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"{name}: expected a finite number > 0 {unit}, got {value!r}")
    return v


def _check_fs(fs_hz) -> float:
    return _check_positive("fs_hz", fs_hz, "Hz")


def _check_resolved(name: str, value: float, edge_hz: float, fs_hz: float, what: str) -> None:
    """Refuse a frequency whose upper edge ``edge_hz`` is at or above NYQUIST_FRACTION·fs_hz."""
    limit = NYQUIST_FRACTION * fs_hz
    if edge_hz >= limit:
        raise ValueError(f"{name}: {value:g} Hz puts {what} at {edge_hz:.4g} Hz, at or above "
                         f"{NYQUIST_FRACTION:g}·fs_hz = {limit:.4g} Hz; fs_hz must exceed "
                         f"{edge_hz / NYQUIST_FRACTION:.4g} Hz (got {fs_hz:g} Hz)")


def _check_segment(segment_s, fs_hz: float, name: str = "segment_s") -> float:
    seg = _check_positive(name, segment_s, "s")
    if seg * fs_hz < 1.0:
        raise ValueError(f"{name}: {seg:g} s is shorter than one sample at fs_hz = {fs_hz:g} Hz; "
                         f"expected at least {1.0 / fs_hz:.4g} s")
    return seg


# ------------------------------------------------------------------------------------------------
# Helpers
# ------------------------------------------------------------------------------------------------
def _db(mean_square) -> np.ndarray:
    """10·log10(mean square / A_REF²) (dB re 1e-6 m/s²); −inf where the mean square is 0."""
    ms = np.asarray(mean_square, dtype=np.float64)
    with np.errstate(divide="ignore"):
        return 10.0 * np.log10(ms / A_REF ** 2)


def _ringout_samples(sos: np.ndarray) -> int:
    """Samples after which the slowest pole's energy has decayed to _RINGOUT_ENERGY."""
    _, p, _ = signal.sos2zpk(sos)
    r = float(np.max(np.abs(p))) if p.size else 0.0
    if r <= 0.0:
        return 0
    return int(math.ceil(math.log(_RINGOUT_ENERGY) / (2.0 * math.log(r))))


def _filter_with_ringout(sos: np.ndarray, a: np.ndarray) -> np.ndarray:
    """``sosfilt`` of the record followed by zeros until the response has rung out."""
    pad = _ringout_samples(sos)
    return signal.sosfilt(sos, np.concatenate([a, np.zeros(pad)]) if pad else a)


def _segment_bounds(n: int, n_seg: int) -> List[Tuple[int, int]]:
    """Consecutive segments of n_seg samples, plus one ending at the last sample if n % n_seg."""
    if n_seg >= n:
        return [(0, n)]
    bounds = [(k * n_seg, (k + 1) * n_seg) for k in range(n // n_seg)]
    if n % n_seg:
        bounds.append((n - n_seg, n))
    return bounds


def _segment_mean_squares(y: np.ndarray, n: int, fs_hz: float, segment_s: float) -> np.ndarray:
    """Mean square of y[:n] over each segment of _segment_bounds."""
    cs = np.concatenate([[0.0], np.cumsum(y[:n] ** 2)])
    bounds = _segment_bounds(n, max(1, int(round(segment_s * fs_hz))))
    return np.array([(cs[b] - cs[a_]) / (b - a_) for a_, b in bounds])


def _slow_mean_square(x2: np.ndarray, fs_hz: float, tau_s: float) -> np.ndarray:
    """Exponential average of x² (time constant tau_s), exact for x² held over each sample.

    dy/dt = (x² − y)/τ discretised with a zero-order hold on x²: y[n] = α·y[n−1] + (1−α)·x²[n−1],
    α = exp(−1/(fs·τ)), y[0] = 0 (the meter starts at rest); a step of x² at t = 0 gives
    y(t_n) = 1 − exp(−t_n/τ) exactly.
    """
    alpha = math.exp(-1.0 / (fs_hz * tau_s))
    return signal.lfilter([0.0, 1.0 - alpha], [1.0, -alpha], x2)


# ------------------------------------------------------------------------------------------------
# 1/3-octave bands (IEC 61260-1:2014, base 10)
# ------------------------------------------------------------------------------------------------
def _band_numbers(f_lo: float, f_hi: float) -> np.ndarray:
    """Band numbers x (fm = 1000·10^(x/10) Hz) from the band nearest f_lo to the band nearest f_hi."""
    x_lo = int(round(10.0 * math.log10(f_lo / 1000.0)))
    x_hi = int(round(10.0 * math.log10(f_hi / 1000.0)))
    return np.arange(x_lo, x_hi + 1)


def _nominal(x: int) -> float:
    n = x + 30                       # band number re 1 Hz
    return float(_R10[n % 10] * 10.0 ** (n // 10))


def third_octave_centres(f_lo: float, f_hi: float) -> Tuple[np.ndarray, np.ndarray]:
    """Nominal and exact base-10 1/3-octave mid-band frequencies (Hz) per IEC 61260-1:2014.

    Exact fm = 1000·10^(x/10) Hz for integer band numbers x; the band edges are fm·10^(±1/20) Hz.
    The nominal labels are the R10 preferred numbers (1, 1.25, 1.6, 2, 2.5, 3.15, 4, 5, 6.3, 8)
    × 10^k: …, 50, 63, 80, 100, 125, 160, 200 Hz …

    :param f_lo: lowest band (Hz): the band whose exact centre is nearest to it in band number
        (``round(10·log10(f_lo/1000))``), so nominal labels such as 1 or 200 select their band.
    :param f_hi: highest band (Hz), snapped likewise; ``f_hi ≥ f_lo``.
    :returns: ``(nominal_hz, exact_hz)``, two (n,) arrays in ascending order.
    :raises ValueError: if f_lo or f_hi is not a finite number > 0 Hz, or f_hi < f_lo.
    """
    lo = _check_positive("f_lo", f_lo, "Hz")
    hi = _check_positive("f_hi", f_hi, "Hz")
    x = _band_numbers(lo, hi)
    if x.size == 0:
        raise ValueError(f"f_hi: expected a frequency ≥ f_lo = {lo:g} Hz (in band number), got {hi:g} Hz")
    exact = 1000.0 * 10.0 ** (x / 10.0)
    nominal = np.array([_nominal(int(k)) for k in x])
    return nominal, exact


@functools.lru_cache(maxsize=512)
def _band_sos(x: int, fs_hz: float) -> np.ndarray:
    fm = 1000.0 * 10.0 ** (x / 10.0)
    return signal.butter(BAND_ORDER, [fm * 10.0 ** (-0.05), fm * 10.0 ** 0.05], btype="bandpass",
                         fs=fs_hz, output="sos")


def third_octave_filter(fm_hz: float, fs_hz: float) -> np.ndarray:
    """Second-order sections of the 1/3-octave band filter nearest ``fm_hz`` at ``fs_hz``.

    Butterworth band-pass of order 3 (6 poles, 3 sections) whose −3 dB points are the exact band
    edges fm·10^(±1/20) (``scipy.signal.butter`` prewarps them, so they are exact in the digital
    filter too). Apply with ``scipy.signal.sosfilt``.

    :param fm_hz: mid-band frequency (Hz), snapped to the nearest base-10 band.
    :param fs_hz: sampling rate (Hz); the band's upper edge must be below 0.45·fs_hz.
    :returns: (3, 6) sos array.
    """
    fs = _check_fs(fs_hz)
    fm = _check_positive("fm_hz", fm_hz, "Hz")
    x = int(round(10.0 * math.log10(fm / 1000.0)))
    edge = 1000.0 * 10.0 ** (x / 10.0 + 0.05)
    _check_resolved("fm_hz", fm, edge, fs, "the band's upper edge")
    return _band_sos(x, fs).copy()


@dataclass(frozen=True)
class BandLevels:
    """1/3-octave band levels of one record (dB re 1e-6 m/s²).

    :ivar nominal_hz: (n,) nominal mid-band frequencies (Hz).
    :ivar exact_hz: (n,) exact mid-band frequencies 1000·10^(x/10) (Hz).
    :ivar level_db: (n,) event levels: 10·log10(band energy / duration / A_REF²).
    :ivar segment_s: segment length (s), or None when no segments were asked for.
    :ivar segment_level_db: (n, m) level of each band in each segment, or None.
    :ivar max_level_db: (n,) largest segment level of each band, or None.
    """
    nominal_hz: np.ndarray
    exact_hz: np.ndarray
    level_db: np.ndarray
    segment_s: Optional[float] = None
    segment_level_db: Optional[np.ndarray] = None
    max_level_db: Optional[np.ndarray] = None


def third_octave_band_levels(a, fs_hz: float, f_lo: float = 1.0, f_hi: float = 200.0, *,
                             segment_s: Optional[float] = None) -> BandLevels:
    """1/3-octave band levels L = 20·log10(a_rms/1e-6 m/s²) over the whole event, and per segment.

    Each band is filtered by :func:`third_octave_filter` (IEC 61260-1 class 1) with ``sosfilt``,
    once and causally: the band level is a mean square, which depends only on |H|, and a single
    pass keeps |H| the designed, class-1 one (``sosfiltfilt`` would square it: −6 dB at the band
    edges, outside the class-1 limit of 5.3 dB). The event level counts the output's ring-out after
    the last sample (see the module docstring), so no energy is lost to the filter's delay.

    :param a: (n,) acceleration (m/s²).
    :param fs_hz: sampling rate (Hz).
    :param f_lo: lowest band, nominal or exact centre (Hz), default 1 Hz.
    :param f_hi: highest band (Hz), default 200 Hz; its upper edge fm·10^(1/20) must be below
        0.45·fs_hz.
    :param segment_s: if given, also the level in each segment of this length (s) and its maximum.
    :returns: :class:`BandLevels`.
    :raises ValueError: for an empty, non-1-D or non-finite ``a``, fs_hz ≤ 0, a band range that is
        not positive and ascending, a highest band not resolved at fs_hz (naming ``f_hi`` and the
        fs needed), or a segment_s ≤ 0 or shorter than a sample.
    """
    arr = _check_a(a)
    fs = _check_fs(fs_hz)
    nominal, exact = third_octave_centres(f_lo, f_hi)
    _check_resolved("f_hi", float(f_hi), float(exact[-1]) * 10.0 ** 0.05, fs,
                    f"the upper edge of the {nominal[-1]:g} Hz band")
    seg = None if segment_s is None else _check_segment(segment_s, fs)
    n = arr.size
    levels = np.empty(exact.size)
    seg_levels = []
    for i, x in enumerate(_band_numbers(float(f_lo), float(f_hi))):
        y = _filter_with_ringout(_band_sos(int(x), fs), arr)
        levels[i] = _db(np.sum(y ** 2) / n)
        if seg is not None:
            seg_levels.append(_db(_segment_mean_squares(y, n, fs, seg)))
    if seg is None:
        return BandLevels(nominal, exact, levels)
    seg_arr = np.vstack(seg_levels)
    return BandLevels(nominal, exact, levels, seg, seg_arr, seg_arr.max(axis=1))


def max_band_level(a, fs_hz: float, f_lo: float = 1.0, f_hi: float = 200.0, *,
                   segment_s: Optional[float] = None) -> Tuple[float, float]:
    """The largest 1/3-octave band level between the bands f_lo and f_hi, and its band.

    Without ``segment_s`` the largest event level; with it, the largest segment level of any band
    (the maximum over bands of each band's maximum over segments).

    :returns: ``(level_db, nominal_hz)``: the level (dB re 1e-6 m/s²) and the band's nominal
        mid-band frequency (Hz).
    :raises ValueError: as :func:`third_octave_band_levels`.
    """
    bl = third_octave_band_levels(a, fs_hz, f_lo, f_hi, segment_s=segment_s)
    values = bl.level_db if bl.max_level_db is None else bl.max_level_db
    i = int(np.argmax(values))
    return float(values[i]), float(bl.nominal_hz[i])


# ------------------------------------------------------------------------------------------------
# Band-limited, peak and running levels
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LevelReading:
    """One filtered signal's levels (dB re 1e-6 m/s²).

    :ivar event_db: level of the whole event (energy including the filter's ring-out / duration).
    :ivar max_db: largest segment level.
    :ivar segment_db: (m,) level of each segment.
    :ivar segment_s: segment length (s).
    :ivar max_slow_db: largest value of the ISO 8041 "slow" running RMS (τ = 1 s) of the same
        filtered signal within the record.
    """
    event_db: float
    max_db: float
    segment_db: np.ndarray
    segment_s: float
    max_slow_db: float


def _reading(y: np.ndarray, n: int, fs_hz: float, segment_s: float) -> LevelReading:
    seg = _db(_segment_mean_squares(y, n, fs_hz, segment_s))
    slow = _slow_mean_square(y[:n] ** 2, fs_hz, _SLOW_TAU_S)
    return LevelReading(float(_db(np.sum(y ** 2) / n)), float(seg.max()), seg, segment_s,
                        float(_db(slow.max())))


def overall_level(a, fs_hz: float, f_lo: float, f_hi: float, *, segment_s: float = 1.0) -> LevelReading:
    """Band-limited RMS level between f_lo and f_hi: the event level and its maximum over segments.

    The acceleration is filtered by a Butterworth band-pass of order 4 (4th-order high-pass skirt
    at f_lo, 4th-order low-pass skirt at f_hi, −3 dB at both; ``scipy.signal.butter``, second-order
    sections, ``sosfilt`` once), then L = 20·log10(a_rms/1e-6 m/s²) over the event (ring-out
    included) and over each ``segment_s`` segment (default 1 s).

    :param a: (n,) acceleration (m/s²).
    :param fs_hz: sampling rate (Hz).
    :param f_lo: lower −3 dB frequency (Hz), > 0.
    :param f_hi: upper −3 dB frequency (Hz), > f_lo and below 0.45·fs_hz.
    :param segment_s: segment length (s).
    :returns: :class:`LevelReading`.
    :raises ValueError: as :func:`third_octave_band_levels` (naming ``f_lo``/``f_hi``).
    """
    arr = _check_a(a)
    fs = _check_fs(fs_hz)
    lo = _check_positive("f_lo", f_lo, "Hz")
    hi = _check_positive("f_hi", f_hi, "Hz")
    if hi <= lo:
        raise ValueError(f"f_hi: expected a frequency > f_lo = {lo:g} Hz, got {hi:g} Hz")
    _check_resolved("f_hi", hi, hi, fs, "the upper −3 dB frequency")
    seg = _check_segment(segment_s, fs)
    sos = signal.butter(BROADBAND_ORDER, [lo, hi], btype="bandpass", fs=fs, output="sos")
    return _reading(_filter_with_ringout(sos, arr), arr.size, fs, seg)


def peak_level(a, fs_hz: float, f_cut: float) -> float:
    """Peak level 20·log10(max|a_lp| / 1e-6 m/s²) of the acceleration low-passed at f_cut.

    a_lp: Butterworth low-pass of order 4, −3 dB at f_cut, ``sosfilt`` once (ring-out included).

    :param a: (n,) acceleration (m/s²).
    :param fs_hz: sampling rate (Hz).
    :param f_cut: cut-off (Hz), below 0.45·fs_hz.
    :returns: the peak level (dB re 1e-6 m/s²); −inf for an all-zero record.
    :raises ValueError: for bad ``a``/``fs_hz``, or f_cut ≤ 0 or not resolved (naming ``f_cut``).
    """
    arr = _check_a(a)
    fs = _check_fs(fs_hz)
    fc = _check_positive("f_cut", f_cut, "Hz")
    _check_resolved("f_cut", fc, fc, fs, "the cut-off")
    sos = signal.butter(BROADBAND_ORDER, fc, btype="lowpass", fs=fs, output="sos")
    peak = float(np.max(np.abs(_filter_with_ringout(sos, arr))))
    return float(_db(peak ** 2))


def running_rms(a, fs_hz: float, *, window_s: float = 1.0, kind: str = "rect") -> np.ndarray:
    """Running RMS of the acceleration (m/s²), one value per sample.

    * ``kind="rect"``: a_rms(t_n) = [ (1/N) Σ_{k=n−N+1..n} a[k]² ]^½, N = round(window_s·fs_hz)
      samples (default 1 s), samples before the record counted as 0 (the first N−1 values ramp
      up); ``scipy.signal.lfilter`` with N taps of 1/N on a².
    * ``kind="slow"``: the exponential time weighting of ISO 8041 ("slow", τ = window_s, 1 s by
      default): a_rms(t) = [ (1/τ) ∫_{−∞}^{t} a²(ξ)·exp(−(t−ξ)/τ) dξ ]^½, discretised exactly for a²
      held constant over each sample (zero-order hold): y[n] = α·y[n−1] + (1−α)·a²[n−1],
      α = exp(−1/(fs·τ)), ``scipy.signal.lfilter``; a step of a² at t = 0 reaches 1 − e^(−1) at
      t = τ exactly.

    :param a: (n,) acceleration (m/s²).
    :param fs_hz: sampling rate (Hz).
    :param window_s: window length (rect) or time constant τ (slow), s.
    :param kind: ``"rect"`` or ``"slow"``.
    :returns: (n,) running RMS (m/s²).
    :raises ValueError: for bad ``a``/``fs_hz``, window_s ≤ 0 or shorter than a sample, or an
        unknown kind.
    """
    arr = _check_a(a)
    fs = _check_fs(fs_hz)
    win = _check_segment(window_s, fs, "window_s")
    if kind == "rect":
        n_win = max(1, int(round(win * fs)))
        ms = signal.lfilter(np.full(n_win, 1.0 / n_win), [1.0], arr ** 2)
    elif kind == "slow":
        ms = _slow_mean_square(arr ** 2, fs, win)
    else:
        raise ValueError(f"kind: expected 'rect' or 'slow', got {kind!r}")
    return np.sqrt(np.maximum(ms, 0.0))


# ------------------------------------------------------------------------------------------------
# Wk (ISO 2631-1:1997) and the Z vibration level
# ------------------------------------------------------------------------------------------------
def _weighting_params(weighting: str) -> Dict[str, float]:
    if weighting not in ISO2631_WEIGHTINGS:
        raise ValueError(f"weighting: expected one of {sorted(ISO2631_WEIGHTINGS)}, got {weighting!r}")
    return ISO2631_WEIGHTINGS[weighting]


def _iso2631_sections(weighting: str = "Wk") -> List[Tuple[List[float], List[float], float]]:
    """Analogue sections of an ISO 2631-1:1997 weighting (Annex A) as (b, a) polynomials in s
    (highest power first) with the frequency (Hz) each is prewarped at. A weighting without f5/f6
    (Wd) has no upward step."""
    p = _weighting_params(weighting)
    w1, w2, w3, w4 = (2.0 * math.pi * p[k] for k in ("f1", "f2", "f3", "f4"))
    sections = [
        # high-pass: 1 / (1 + √2·ω1/s + (ω1/s)²) = s² / (s² + √2·ω1·s + ω1²)
        ([1.0, 0.0, 0.0], [1.0, w1 / _Q12, w1 ** 2], p["f1"]),
        # low-pass: 1 / (1 + √2·s/ω2 + (s/ω2)²)
        ([w2 ** 2], [1.0, w2 / _Q12, w2 ** 2], p["f2"]),
        # a-v transition: (1 + s/ω3) / (1 + s/(Q4·ω4) + (s/ω4)²)
        ([w4 ** 2 / w3, w4 ** 2], [1.0, w4 / p["Q4"], w4 ** 2], p["f4"]),
    ]
    if "f5" in p:
        w5, w6 = 2.0 * math.pi * p["f5"], 2.0 * math.pi * p["f6"]
        # upward step: (1 + s/(Q5·ω5) + (s/ω5)²) / (1 + s/(Q6·ω6) + (s/ω6)²) · (ω5/ω6)²
        sections.append(([p["K"], p["K"] * w5 / p["Q5"], p["K"] * w5 ** 2], [1.0, w6 / p["Q6"], w6 ** 2],
                         math.sqrt(p["f5"] * p["f6"])))
    else:
        sections[0] = ([p["K"], 0.0, 0.0], sections[0][1], sections[0][2])
    return sections


def iso2631_response(f_hz, weighting: str = "Wk") -> np.ndarray:
    """Complex analogue weighting W(j2πf) of ISO 2631-1:1997 Annex A (band limiting included) at
    f_hz (Hz); ``weighting`` is ``"Wk"`` (vertical) or ``"Wd"`` (horizontal)."""
    s = 2j * np.pi * np.asarray(f_hz, dtype=np.float64)
    h = np.ones_like(s)
    for b, a_, _ in _iso2631_sections(weighting):
        h = h * np.polyval(b, s) / np.polyval(a_, s)
    return h


def wk_response(f_hz) -> np.ndarray:
    """Complex analogue Wk(j2πf) of ISO 2631-1:1997 (band limiting included) at f_hz (Hz)."""
    return iso2631_response(f_hz, "Wk")


@functools.lru_cache(maxsize=64)
def _weighting_sos(fs_hz: float, weighting: str) -> np.ndarray:
    sos = []
    for b, a_, f_warp in _iso2631_sections(weighting):
        z, p, k = signal.tf2zpk(b, a_)
        w = 2.0 * math.pi * f_warp
        r = 2.0 * fs_hz * math.tan(w / (2.0 * fs_hz)) / w   # H(s/r) maps f_warp exactly
        z, p, k = z * r, p * r, k * r ** (len(p) - len(z))
        zd, pd, kd = signal.bilinear_zpk(z, p, k, fs_hz)
        sos.append(signal.zpk2sos(zd, pd, kd))
    return np.vstack(sos)


def _wk_sos(fs_hz: float) -> np.ndarray:
    return _weighting_sos(fs_hz, "Wk")


def iso2631_weighting_filter(fs_hz: float, weighting: str = "Wk") -> np.ndarray:
    """Second-order sections of the ISO 2631-1:1997 weighting ``"Wk"`` or ``"Wd"`` at fs_hz.

    Each analogue section (Annex A) is mapped with ``scipy.signal.bilinear_zpk`` after prewarping
    at its own characteristic frequency, as :func:`wk_weighting_filter` describes; use it at
    ≥ WK_MIN_RATE_HZ for the accuracy given there.

    :param fs_hz: sampling rate (Hz); f2 = 100 Hz must be below 0.45·fs_hz.
    :param weighting: ``"Wk"`` (vertical, z) or ``"Wd"`` (horizontal, x and y).
    :returns: sos array (4 sections for Wk, 3 for Wd).
    :raises ValueError: for fs_hz ≤ 0 or ≤ 100/0.45 Hz (naming ``fs_hz``) or an unknown weighting.
    """
    fs = _check_fs(fs_hz)
    _weighting_params(weighting)
    _check_wk_rate(fs)
    return _weighting_sos(fs, weighting).copy()


def wk_weighting_filter(fs_hz: float) -> np.ndarray:
    """Second-order sections of the ISO 2631-1:1997 Wk weighting at fs_hz.

    The standard's analogue sections (high-pass f1 = 0.4 Hz and low-pass f2 = 100 Hz, both
    Q = 1/√2; transition f3 = f4 = 12.5 Hz, Q4 = 0.63; upward step f5 = 2.37 Hz, Q5 = 0.91,
    f6 = 3.35 Hz, Q6 = 0.91; K = 1) are each mapped with ``scipy.signal.bilinear_zpk`` after
    prewarping at their own characteristic frequency (f1, f2, f4 and √(f5·f6)), so each is exact
    there. The bilinear map compresses the response towards fs/2: the error against the analogue
    Wk is 0.29 dB at 100 Hz for fs = 1 kHz, 0.07 dB at 2 kHz, and 0.05 dB at 400 Hz for
    fs = 16 kHz (docs/levels.md); :func:`vlz` therefore applies it at ≥ WK_MIN_RATE_HZ.

    :param fs_hz: sampling rate (Hz); f2 = 100 Hz must be below 0.45·fs_hz.
    :returns: (4, 6) sos array (unit gain convention of the standard, K = 1).
    :raises ValueError: for fs_hz ≤ 0 or ≤ 100/0.45 Hz (naming ``fs_hz``).
    """
    return iso2631_weighting_filter(fs_hz, "Wk")


def _check_wk_rate(fs: float) -> None:
    f2 = WK_PARAMETERS["f2"]
    if f2 >= NYQUIST_FRACTION * fs:
        raise ValueError(f"fs_hz: Wk's band-limiting f2 = {f2:g} Hz is at or above "
                         f"{NYQUIST_FRACTION:g}·fs_hz = {NYQUIST_FRACTION * fs:.4g} Hz; fs_hz must exceed "
                         f"{f2 / NYQUIST_FRACTION:.4g} Hz (got {fs:g} Hz)")


def _wk_upsampled(arr: np.ndarray, fs: float) -> Tuple[np.ndarray, float]:
    m = max(1, int(math.ceil(WK_MIN_RATE_HZ / fs)))
    x = signal.resample_poly(arr, m, 1) if m > 1 else arr
    return x, fs * m


def vlz(a, fs_hz: float, *, segment_s: float = 1.0) -> LevelReading:
    """Z vibration level VLz = 20·log10(a_w,rms / 1e-6 m/s²), a_w the Wk-weighted acceleration.

    The record is upsampled by the smallest integer m with fs_hz·m ≥ 16 kHz
    (``scipy.signal.resample_poly``), weighted by :func:`wk_weighting_filter` at that rate
    (``sosfilt`` once) and its mean square taken over

    * the whole event (ring-out included) → ``event_db``;
    * consecutive rectangular segments of ``segment_s`` = 1 s (the module's segment rule) →
      ``segment_db`` and their maximum ``max_db`` = VLz,max, the reading used here for the
      maximum over the passage;
    * the ISO 8041 "slow" exponential running RMS (τ = 1 s) → its maximum ``max_slow_db``.

    :param a: (n,) vertical acceleration (m/s²).
    :param fs_hz: sampling rate (Hz), above 100/0.45 = 222.2 Hz so the record covers Wk's band.
    :param segment_s: segment length (s).
    :returns: :class:`LevelReading`.
    :raises ValueError: for bad ``a``, ``fs_hz`` (≤ 222.2 Hz refused) or ``segment_s``.
    """
    arr = _check_a(a)
    fs = _check_fs(fs_hz)
    _check_wk_rate(fs)
    seg = _check_segment(segment_s, fs)
    x, fs_int = _wk_upsampled(arr, fs)
    y = _filter_with_ringout(_wk_sos(fs_int), x)
    return _reading(y, x.size, fs_int, seg)


# ------------------------------------------------------------------------------------------------
# Summary
# ------------------------------------------------------------------------------------------------
def _json_db(v) -> Optional[float]:
    v = float(v)
    return round(v, 3) if math.isfinite(v) else None


def levels_summary(a, fs_hz: float, *, f_lo: float = 1.0, f_hi: float = 200.0) -> dict:
    """Every level definition of this module for one record, as a JSON-ready dict (dB re 1e-6 m/s²).

    Keys (levels rounded to 0.001 dB, −inf as None):

    * ``third_octave``: ``nominal_hz``, ``exact_hz``, ``event_db``, ``max_1s_db`` of the bands
      f_lo … f_hi;
    * ``max_band_event_db`` / ``max_band_event_hz``, ``max_band_1s_db`` / ``max_band_1s_hz``: the
      loudest band by event level and by 1 s maximum, with its nominal centre;
    * ``overall_edges_hz`` and ``overall_event_db``, ``overall_max_1s_db``, ``overall_max_slow_db``:
      the band-limited level between the lower edge of the f_lo band and the upper edge of the f_hi
      band (the range the bands cover);
    * ``peak_db`` and ``peak_cut_hz``: the peak level low-passed at the upper edge of the f_hi band;
    * ``running_rms_rect_max_db``, ``running_rms_slow_max_db``: maxima of the unfiltered running
      RMS (1 s rectangular; ISO 8041 slow);
    * ``vlz_event_db``, ``vlz_max_1s_db``, ``vlz_max_slow_db``: the Wk-weighted Z vibration level;
    * ``reference_m_s2``, ``fs_hz``, ``duration_s``, ``band_range_hz``.

    :raises ValueError: as the functions it calls.
    """
    arr = _check_a(a)
    fs = _check_fs(fs_hz)
    bl = third_octave_band_levels(arr, fs, f_lo, f_hi, segment_s=1.0)
    lo_edge = float(bl.exact_hz[0]) * 10.0 ** -0.05
    hi_edge = float(bl.exact_hz[-1]) * 10.0 ** 0.05
    ov = overall_level(arr, fs, lo_edge, hi_edge, segment_s=1.0)
    iz, im = int(np.argmax(bl.level_db)), int(np.argmax(bl.max_level_db))
    rect = running_rms(arr, fs, window_s=1.0, kind="rect")
    slow = running_rms(arr, fs, window_s=_SLOW_TAU_S, kind="slow")
    z = vlz(arr, fs, segment_s=1.0)
    return {
        "reference_m_s2": A_REF,
        "fs_hz": fs,
        "duration_s": arr.size / fs,
        "band_range_hz": [float(bl.nominal_hz[0]), float(bl.nominal_hz[-1])],
        "third_octave": {
            "nominal_hz": [float(v) for v in bl.nominal_hz],
            "exact_hz": [round(float(v), 4) for v in bl.exact_hz],
            "event_db": [_json_db(v) for v in bl.level_db],
            "max_1s_db": [_json_db(v) for v in bl.max_level_db],
        },
        "max_band_event_db": _json_db(bl.level_db[iz]),
        "max_band_event_hz": float(bl.nominal_hz[iz]),
        "max_band_1s_db": _json_db(bl.max_level_db[im]),
        "max_band_1s_hz": float(bl.nominal_hz[im]),
        "overall_edges_hz": [round(lo_edge, 4), round(hi_edge, 4)],
        "overall_event_db": _json_db(ov.event_db),
        "overall_max_1s_db": _json_db(ov.max_db),
        "overall_max_slow_db": _json_db(ov.max_slow_db),
        "peak_db": _json_db(peak_level(arr, fs, hi_edge)),
        "peak_cut_hz": round(hi_edge, 4),
        "running_rms_rect_max_db": _json_db(_db(float(np.max(rect)) ** 2)),
        "running_rms_slow_max_db": _json_db(_db(float(np.max(slow)) ** 2)),
        "vlz_event_db": _json_db(z.event_db),
        "vlz_max_1s_db": _json_db(z.max_db),
        "vlz_max_slow_db": _json_db(z.max_slow_db),
    }
