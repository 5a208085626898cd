"""The standards' evaluations of a run: deck acceleration (EN 1990 Annex A2), car-body comfort
(Sperling's Wz, ISO 2631-1 weighted RMS) and running safety (Q/P, ΔP/P after GB/T 5599; (Y/Q)₂ₘ
after EN 14363), per car, each as an :class:`Evaluation` with its value, limit and verdict.

Every function takes a history and its sampling rate ``fs_hz`` (Hz) and says its units and sign.
Filters are ``scipy.signal`` designs; the ISO 2631-1 weightings are the ones of
:mod:`tblad.levels` (one implementation, parameterised by weighting name).

What could and could not be verified (docs/evaluation.md gives the sources in full):

* **Sperling's Wz** — the formula, both correction factors F(f) and the summation over a
  spectrum follow Sperling's method as published in the railway ride-comfort literature
  (GB 5599-85 and its successor GB/T 5599-2019 use it with the 5 s record length quoted here);
  the rating scale (1 … 4) is Sperling's. The GB/T 5599-2019 grades for passenger cars (2.5
  excellent, 2.75 good, 3.0 qualified) are as quoted in the literature; the standard's own text
  was not available: ``limit_verified`` is False. The upper frequency of the summation (40 Hz
  here) is not verified.
* **ISO 2631-1:1997 Wk, Wd** — the analogue transfer functions of Annex A (tblad.levels); Wk
  reproduces Table 3 (tested in test_levels). The comfort-reaction scale of Annex C (informative)
  is reported as a label only; it is not checked against the standard's text. There is no limit.
* **EN 12299 mean comfort N_MV** — not implemented: its Wb/Wd/Wc weightings and the 5 s / 5 min
  statistics could not be verified here.
* **EN 1990:2002/A1:2005 A2.4.4.2.1** — the frequency range (the greater of 30 Hz, 1.5 × the first
  mode's frequency, the third mode's frequency) and the recommended limits γ_bt = 3.5 m/s²
  (ballasted), γ_df = 5 m/s² (direct-fastened) are the clause's as commonly cited (its text was
  not consulted); both limits are corroborated by the literature: the 0.35 g for ballasted decks
  (Zacher & Baeßler on ballast stability), the 5 m/s² for non-ballasted decks (a study of running
  safety on non-ballasted bridges that names it the Eurocode limit); ``limit_verified`` True. The
  values are recommended ones: A2.4.4.2.1(4) is open to national choice. The filter that realises "frequencies up to f_cut" is this module's
  choice (the standard prescribes none).
* **GB/T 5599-2019** — Q/P and ΔP/P are computed sample by sample, unfiltered, as the case study
  has always done; the standard's limits (here 0.8 and 0.65, as quoted in the literature) and its
  filter or time window could not be verified: ``limit_verified`` is False.
* **EN 14363** — (Y/Q)₂ₘ: forces low-passed at 20 Hz, the ratio averaged over a sliding 2 m
  window, evaluated every 0.5 m (the UIC 518 / EN 14363 assessment table); the limit 0.8 is the
  well-known (Y/Q)_lim, not checked against the 2016 text (``limit_verified`` False). EN 14363's
  ΔQ/Q0 belongs to the stationary twist test, not to the running test, and is not evaluated;
  the statistics over test zones (percentiles) do not apply to one simulated passage: the
  maximum is reported.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import levels as _lv
from ._lazy import LazyModule
from .levels import _check_positive  # one check of a positive number for both modules

signal = LazyModule("scipy.signal")  # imported on first use (tblad._lazy)

__all__ = ["ContactLossEvent", "SafetyIndices", "safety_indices", "Evaluation", "SperlingResult", "SPERLING_SEGMENT_S", "SPERLING_BAND_HZ",
           "SPERLING_SCALE", "GBT5599_SPERLING_GRADES", "sperling_correction", "sperling_wz",
           "iso2631_weighted_rms", "ISO2631_COMFORT_SCALE", "iso2631_comfort_reaction",
           "EN1990_LIMITS_MS2", "EN1990_TRACK_KIND", "EN1990_EDGE_PERIODS", "en1990_cutoff_hz",
           "en1990_deck_acceleration",
           "zero_phase_lowpass", "derailment_quotient", "offload_factor",
           "GBT5599_DERAILMENT_LIMIT", "GBT5599_OFFLOAD_LIMIT", "EN14363_YQ_LIMIT",
           "EN14363_WINDOW_M", "EN14363_STEP_M", "EN14363_LOWPASS_HZ", "en14363_yq_2m",
           "per_car_max", "evaluate_run"]


# ------------------------------------------------------------------------------------------------
# Result
# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Evaluation:
    """One evaluated quantity against a standard's limit.

    :ivar quantity: what was evaluated, e.g. ``"sperling_wz_vertical"``.
    :ivar value: the value (in ``unit``), or None where it could not be evaluated (see ``note``).
    :ivar unit: its unit (``"-"`` for a ratio or index).
    :ivar limit: the limit value, or None where the standard sets none (a scale only).
    :ivar passed: ``value <= limit``; None without a value or a limit.
    :ivar standard: the standard or method, e.g. ``"EN 1990:2002/A1:2005"``.
    :ivar clause: the clause or table.
    :ivar limit_verified: True when the limit value is corroborated by a source named in the
        module docstring, False when it is quoted without the standard's text at hand, None when
        there is no limit.
    :ivar note: how it was computed, what is not verified.
    :ivar where: where the value occurs (``t_s``, ``wheel``, ``car``, ``segment``, …).
    """
    quantity: str
    value: Optional[float]
    unit: str
    limit: Optional[float]
    passed: Optional[bool]
    standard: str
    clause: str
    limit_verified: Optional[bool]
    note: str = ""
    where: Dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> Dict[str, Any]:
        """JSON-ready dict (floats rounded to 6 significant digits)."""
        d = dataclasses.asdict(self)
        d["value"] = _round(self.value)
        d["limit"] = _round(self.limit)
        d["where"] = {k: _round(v) if isinstance(v, float) else v for k, v in self.where.items()}
        return d


def _round(v):
    if v is None:
        return None
    v = float(v)
    if not math.isfinite(v):
        return None
    return float(f"{v:.6g}")


def _verdict(value: Optional[float], limit: Optional[float]) -> Optional[bool]:
    if value is None or limit is None or not math.isfinite(value):
        return None
    return bool(value <= limit)


# ------------------------------------------------------------------------------------------------
# Input checks (every message names the argument)
# ------------------------------------------------------------------------------------------------
def _check_history(name: str, a, ndim: int = 1, unit: str = "m/s²") -> np.ndarray:
    arr = np.asarray(a, dtype=np.float64)
    if arr.ndim != ndim or arr.size == 0:
        shape = "(n,)" if ndim == 1 else "(nt, n)"
        raise ValueError(f"{name}: expected a non-empty {ndim}-D array {shape} in {unit}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: contains NaN or infinite values; only finite values ({unit}) are allowed")
    return arr


def _check_band(f_hz: float, fs_hz: float, what: str) -> None:
    """Refuse a frequency at or above NYQUIST_FRACTION·fs (the record cannot carry it)."""
    limit = _lv.NYQUIST_FRACTION * fs_hz
    if f_hz >= limit:
        raise ValueError(f"fs_hz: {fs_hz:g} Hz does not resolve {what} at {f_hz:g} Hz "
                         f"(must be below {_lv.NYQUIST_FRACTION:g}·fs_hz = {limit:.4g} Hz); "
                         f"fs_hz must exceed {f_hz / _lv.NYQUIST_FRACTION:.4g} Hz")


# ------------------------------------------------------------------------------------------------
# Filters
# ------------------------------------------------------------------------------------------------
def zero_phase_lowpass(x, fs_hz: float, f_cut_hz: float, *, order: int = 8, axis: int = 0) -> np.ndarray:
    """``x`` low-passed forward and backward (``scipy.signal.sosfiltfilt``) so that the combined,
    zero-phase response is −3 dB exactly at ``f_cut_hz``.

    Butterworth of ``order`` per pass; the forward–backward magnitude is |H|² =
    1/(1 + (t/t_c)^(2·order)), t = tan(πf/fs), so t_c = tan(π·f_cut/fs)·(√2 − 1)^(−1/(2·order)) puts
    |H|² = 1/√2 at f_cut (the bilinear map's warping included). Order 8: 0.9885 at 0.8·f_cut,
    1 − 1e-5 at 0.5·f_cut, 4e-5 at 2·f_cut. Zero phase keeps a peak where it is.

    :param x: array (any unit), filtered along ``axis``.
    :param fs_hz: sampling rate (Hz).
    :param f_cut_hz: the combined −3 dB frequency (Hz), below 0.45·fs_hz.
    :returns: array of x's shape.
    """
    fs = _check_positive("fs_hz", fs_hz, "Hz")
    fc = _check_positive("f_cut_hz", f_cut_hz, "Hz")
    _check_band(fc, fs, "the cut-off")
    t_c = math.tan(math.pi * fc / fs) * (math.sqrt(2.0) - 1.0) ** (-1.0 / (2 * order))
    f_design = math.atan(t_c) * fs / math.pi
    sos = signal.butter(order, f_design, btype="lowpass", fs=fs, output="sos")
    return signal.sosfiltfilt(sos, np.asarray(x, dtype=np.float64), axis=axis)


# ------------------------------------------------------------------------------------------------
# Sperling's ride index Wz
# ------------------------------------------------------------------------------------------------
#: Record length of one Wz evaluation (s): GB/T 5599-2019 evaluates Wz over 5 s records (the
#: 1985 edition used 18–20 s), as reported by Zhang et al., J. Tongji Univ. 2023 (DOI
#: 10.11908/j.issn.0253-374x.22146).
SPERLING_SEGMENT_S: float = 5.0
#: Frequency range of the Wz summation (Hz): from 0.5 Hz, where Sperling's correction factors
#: start, to 40 Hz (the upper end is not verified; F(f) = 1 above 20 / 26 Hz).
SPERLING_BAND_HZ: Tuple[float, float] = (0.5, 40.0)
#: Sperling's rating scale (Wz: sensation), as tabulated e.g. in Urban Rail Transit 2015, Table 4
#: (Springer, s40864-015-0007-8).
SPERLING_SCALE: Tuple[Tuple[float, str], ...] = (
    (1.0, "just noticeable"), (2.0, "clearly noticeable"), (2.5, "more pronounced but not unpleasant"),
    (3.0, "strong, irregular, but still tolerable"), (3.25, "very irregular"),
    (3.5, "extremely irregular, unpleasant"), (4.0, "extremely unpleasant; prolonged exposure harmful"))
#: GB/T 5599-2019 grades of Wz for passenger cars as quoted in the literature (not verified
#: against the standard's text): excellent ≤ 2.5, good ≤ 2.75, qualified ≤ 3.0.
GBT5599_SPERLING_GRADES: Tuple[Tuple[float, str], ...] = ((2.5, "excellent"), (2.75, "good"),
                                                           (3.0, "qualified"))
_SPERLING_K_CM = 0.896      # Wz = 0.896·(a³/f·F(f))^(1/10), a in cm/s²


def sperling_correction(f_hz, direction: str) -> np.ndarray:
    """Sperling's frequency correction factor F(f) (dimensionless).

    vertical: F = 0.325·f² (0.5 ≤ f < 5.9 Hz), 400/f² (5.9 ≤ f < 20 Hz), 1 (f ≥ 20 Hz);
    lateral:  F = 0.8·f²   (0.5 ≤ f < 5.4 Hz), 650/f² (5.4 ≤ f < 26 Hz), 1 (f ≥ 26 Hz);
    0 below 0.5 Hz (outside the method). The branches nearly meet (vertical 11.31/11.49 at
    5.9 Hz, lateral 23.3/22.3 at 5.4 Hz, 0.96/1 at 26 Hz), as published.

    :param f_hz: frequencies (Hz), array-like.
    :param direction: ``"vertical"`` or ``"lateral"``.
    """
    f = np.asarray(f_hz, dtype=np.float64)
    if direction == "vertical":
        c1, f1, c2, f2 = 0.325, 5.9, 400.0, 20.0
    elif direction == "lateral":
        c1, f1, c2, f2 = 0.8, 5.4, 650.0, 26.0
    else:
        raise ValueError(f"direction: expected 'vertical' or 'lateral', got {direction!r}")
    with np.errstate(divide="ignore"):
        return np.where(f < 0.5, 0.0, np.where(f < f1, c1 * f ** 2,
                                               np.where(f < f2, c2 / np.where(f > 0, f, 1.0) ** 2, 1.0)))


@dataclass(frozen=True)
class SperlingResult:
    """Wz of a record.

    :ivar wz: the largest segment Wz (–).
    :ivar segment_wz: (m,) Wz of each segment.
    :ivar segment_s: segment length used (s); the whole record when it is shorter.
    :ivar segment_start_s: (m,) start of each segment from the record's first sample (s).
    :ivar direction: ``"vertical"`` or ``"lateral"``.
    """
    wz: float
    segment_wz: np.ndarray
    segment_s: float
    segment_start_s: np.ndarray
    direction: str


def _wz_of(x: np.ndarray, fs: float, direction: str, f_lo: float, f_hi: float) -> float:
    n = x.size
    spec = np.fft.rfft(x - x.mean())
    f = np.fft.rfftfreq(n, 1.0 / fs)
    amp = 2.0 * np.abs(spec) / n                 # peak amplitude of each component (m/s²)
    if n % 2 == 0:
        amp[-1] *= 0.5                            # the Nyquist bin is not doubled
    sel = (f >= f_lo) & (f <= f_hi)
    a_cm = 100.0 * amp[sel]
    s = float(np.sum(a_cm ** 3 * sperling_correction(f[sel], direction) / f[sel]))
    # Wz = (Σ Wz_i^10)^(1/10) with Wz_i = 0.896·(a_i³/f_i·F(f_i))^(1/10)
    return _SPERLING_K_CM * s ** 0.1 if s > 0 else 0.0


def sperling_wz(a, fs_hz: float, direction: str, *, segment_s: float = SPERLING_SEGMENT_S,
                f_lo: float = SPERLING_BAND_HZ[0], f_hi: float = SPERLING_BAND_HZ[1]) -> SperlingResult:
    """Sperling's ride index of a car-body acceleration record.

    Per segment of ``segment_s`` seconds (consecutive from the first sample, plus one ending at
    the last sample when the record is not a whole number of them — the segment rule of
    :mod:`tblad.levels`; one segment if the record is shorter), the mean is removed, the one-sided
    amplitude spectrum a_i (peak amplitude of each FFT line, rectangular window) is taken, and

        Wz = ( Σ_i Wz_i^10 )^(1/10),   Wz_i = 0.896·( a_i³ / f_i · F(f_i) )^(1/10),   a_i in cm/s²

    over f_lo ≤ f_i ≤ f_hi (:func:`sperling_correction` gives F). In SI units the factor is
    0.896·100^0.3 = 3.567 (printed 3.57) with a in m/s². A tone of amplitude A at a line frequency f gives
    Wz = 0.896·((100·A)³·F(f)/f)^(1/10) exactly. The summation over FFT lines depends on the
    line spacing 1/segment_s (a tone between lines spreads over several, and the cube does not
    preserve its energy): Wz is comparable only at equal segment lengths.

    :param a: (n,) acceleration (m/s², either sign convention: only amplitudes enter).
    :param fs_hz: sampling rate (Hz); f_hi must be below 0.45·fs_hz.
    :param direction: ``"vertical"`` or ``"lateral"`` (selects F).
    :param segment_s: segment length (s), default 5 s (GB/T 5599-2019).
    :param f_lo, f_hi: summation range (Hz).
    :returns: :class:`SperlingResult`; ``wz`` is the largest segment value.
    :raises ValueError: bad ``a`` (NaN, not 1-D, empty), fs_hz too low for f_hi (naming
        ``fs_hz``), a record shorter than 1/f_lo (no spectral line at f_lo; naming ``a``), an
        unknown direction.
    """
    arr = _check_history("a", a)
    fs = _check_positive("fs_hz", fs_hz, "Hz")
    seg = _check_positive("segment_s", segment_s, "s")
    lo = _check_positive("f_lo", f_lo, "Hz")
    hi = _check_positive("f_hi", f_hi, "Hz")
    if hi <= lo:
        raise ValueError(f"f_hi: expected a frequency > f_lo = {lo:g} Hz, got {hi:g} Hz")
    sperling_correction(1.0, direction)
    _check_band(hi, fs, "the upper end of the Wz summation")
    n_seg = min(arr.size, max(1, int(round(seg * fs))))
    if n_seg / fs < 1.0 / lo - 1e-12:
        raise ValueError(f"a: a segment of {n_seg / fs:.4g} s has no spectral line at f_lo = {lo:g} Hz; "
                         f"the record (or segment_s) must be at least {1.0 / lo:g} s")
    bounds = _lv._segment_bounds(arr.size, n_seg)
    wz = np.array([_wz_of(arr[i:j], fs, direction, lo, hi) for i, j in bounds])
    return SperlingResult(float(wz.max()), wz, n_seg / fs, np.array([i / fs for i, _ in bounds]), direction)


def _sperling_rating(wz: float) -> str:
    for bound, label in SPERLING_SCALE:
        if wz <= bound:
            return label
    return SPERLING_SCALE[-1][1]


def _gbt_grade(wz: float) -> str:
    for bound, label in GBT5599_SPERLING_GRADES:
        if wz <= bound:
            return label
    return "not qualified"


# ------------------------------------------------------------------------------------------------
# ISO 2631-1:1997 weighted RMS
# ------------------------------------------------------------------------------------------------
#: ISO 2631-1:1997 Annex C (informative) comfort reactions to the overall weighted RMS (m/s²),
#: as reproduced in the literature (the ranges overlap by design): (upper bound, reaction).
ISO2631_COMFORT_SCALE: Tuple[Tuple[float, str], ...] = (
    (0.315, "not uncomfortable"), (0.63, "a little uncomfortable"), (1.0, "fairly uncomfortable"),
    (1.6, "uncomfortable"), (2.5, "very uncomfortable"), (math.inf, "extremely uncomfortable"))


def iso2631_comfort_reaction(a_w: float) -> str:
    """The Annex C reaction whose range's upper bound first exceeds a_w (m/s²)."""
    for bound, label in ISO2631_COMFORT_SCALE:
        if a_w < bound:
            return label
    return ISO2631_COMFORT_SCALE[-1][1]


def iso2631_weighted_rms(a, fs_hz: float, weighting: str) -> float:
    """Frequency-weighted RMS acceleration a_w = [ (1/T)·∫ a_w²(t) dt ]^(1/2) of ISO 2631-1:1997
    (§6.1, Eq. 1), in m/s².

    The weighting (``"Wk"`` vertical, ``"Wd"`` horizontal; Annex A, band limiting included) is
    :func:`tblad.levels.iso2631_weighting_filter`, applied once (``sosfilt``) after upsampling the
    record by the smallest integer m with fs·m ≥ 16 kHz (the digital weighting then follows the
    analogue one within 0.06 dB to 400 Hz; docs/levels.md); the output's ring-out after the last
    sample is counted and the energy divided by the record's duration T (the event convention of
    tblad.levels). A steady tone of amplitude A at f gives |W(f)|·A/√2.

    :param a: (n,) acceleration (m/s²).
    :param fs_hz: sampling rate (Hz), above 100/0.45 = 222.2 Hz (the weightings' band limit).
    :param weighting: ``"Wk"`` or ``"Wd"``.
    :returns: a_w (m/s²).
    :raises ValueError: bad ``a``, ``fs_hz`` too low (naming ``fs_hz``), unknown ``weighting``.
    """
    arr = _check_history("a", a)
    fs = _check_positive("fs_hz", fs_hz, "Hz")
    _lv._weighting_params(weighting)
    _check_band(_lv.WK_PARAMETERS["f2"], fs, "the weighting's band limit f2")
    x, fs_up = _lv._wk_upsampled(arr, fs)
    y = _lv._filter_with_ringout(_lv._weighting_sos(fs_up, weighting), x)
    return float(math.sqrt(np.sum(y ** 2) / x.size))


# ------------------------------------------------------------------------------------------------
# EN 1990 Annex A2: deck acceleration
# ------------------------------------------------------------------------------------------------
#: EN 1990:2002/A1:2005 A2.4.4.2.1(4)P, recommended values of the peak deck acceleration (m/s²):
#: γ_bt for ballasted track, γ_df for direct-fastened decks (track and structure designed for
#: high-speed traffic).
EN1990_LIMITS_MS2: Dict[str, float] = {"ballasted": 3.5, "direct_fastened": 5.0}
#: This project's track kinds: the ladder track and the slab track are ballastless, the rails
#: fastened to the ladder beams or the slab, so γ_df = 5 m/s² applies (an engineering judgement:
#: the ladder track's isolators are not a ballast bed; the 3.5 m/s² limit guards ballast stability).
#: A "deck" track (the wheels directly on the deck, the benchmarks' idealisation) has no ballast either.
EN1990_TRACK_KIND: Dict[str, str] = {"ladder": "direct_fastened", "slab": "direct_fastened",
                                     "deck": "direct_fastened"}
_EN1990 = "EN 1990:2002/A1:2005 Annex A2"


def en1990_cutoff_hz(frequencies_hz: Sequence[float]) -> float:
    """Upper frequency of the deck-acceleration check, EN 1990 A2.4.4.2.1(4)P: the greater of
    30 Hz, 1.5 × the first mode's frequency and the third mode's frequency (Hz).

    :param frequencies_hz: natural frequencies (Hz) of the member's modes (the deck's vertical
        modes for the vertical acceleration), any order; at least three.
    """
    f = np.sort(np.asarray(frequencies_hz, dtype=np.float64).ravel())
    if f.size < 3 or not np.all(np.isfinite(f)) or f[0] <= 0:
        raise ValueError(f"frequencies_hz: expected at least three finite mode frequencies > 0 Hz, "
                         f"got {f.tolist()}")
    return float(max(30.0, 1.5 * f[0], f[2]))


#: The zero-phase filter's start and end transients (its odd-extension padding) decay within
#: this many periods of f_cut; the peak is not searched there (measured: a record cut abruptly in
#: a 5–20 Hz tone reads up to 1.6× the amplitude at its last sample, within 1e-3 of the tone
#: after 4.5/f_cut).
EN1990_EDGE_PERIODS: float = 6.0


def en1990_deck_acceleration(a, fs_hz: float, f_cut: float, *, within=None) -> Tuple[float, int]:
    """Peak deck acceleration of EN 1990 A2.4.4.2.1: max |a_f(t)|, a_f the acceleration with the
    frequencies up to f_cut kept (:func:`zero_phase_lowpass`, Butterworth order 8 per pass,
    combined −3 dB at f_cut: a tone at half f_cut keeps 1 − 1e-5 of its amplitude, one at twice
    f_cut 4e-5). The standard gives the frequency range, not a filter; this is the realisation.
    The whole record is filtered; the peak is searched outside its first and last
    EN1990_EDGE_PERIODS/f_cut seconds (the filter's edge transients) and, if given, inside
    ``within``.

    :param a: (n,) vertical deck acceleration (m/s², either sign: the peak of |a_f|).
    :param fs_hz: sampling rate (Hz), above f_cut/0.45.
    :param f_cut: upper frequency (Hz), see :func:`en1990_cutoff_hz`.
    :param within: optional (n,) bool mask of the samples to search (e.g. the train on the bridge).
    :returns: ``(peak_ms2, index)``: the peak and the sample where it occurs.
    :raises ValueError: bad ``a`` or ``within``, ``fs_hz`` too low for f_cut, f_cut ≤ 0, a record
        with nothing left to search once the edges are excluded (naming ``a``).
    """
    arr = _check_history("a", a)
    fs = _check_positive("fs_hz", fs_hz, "Hz")
    fc = _check_positive("f_cut", f_cut, "Hz")
    _check_band(fc, fs, "the EN 1990 A2 cut-off f_cut")
    search = np.ones(arr.size, bool)
    if within is not None:
        search = np.asarray(within, dtype=bool)
        if search.shape != arr.shape:
            raise ValueError(f"within: expected a bool mask of shape {arr.shape}, got {search.shape}")
    n_edge = int(math.ceil(EN1990_EDGE_PERIODS * fs / fc))
    search = search.copy()
    search[:n_edge] = False
    search[max(0, arr.size - n_edge):] = False
    if not search.any():
        raise ValueError(f"a: {arr.size} samples ({arr.size / fs:.3g} s) leave nothing to search once the "
                         f"filter's edges ({n_edge / fs:.3g} s each) are excluded")
    y = np.abs(zero_phase_lowpass(arr, fs, fc))
    k = int(np.argmax(np.where(search, y, -1.0)))
    return float(y[k]), k


# ------------------------------------------------------------------------------------------------
# Running safety
# ------------------------------------------------------------------------------------------------
#: GB/T 5599-2019 limits as quoted in the literature (not verified against the standard's text):
#: derailment quotient Q/P and wheel-load reduction ΔP/P.
GBT5599_DERAILMENT_LIMIT: float = 0.8
GBT5599_OFFLOAD_LIMIT: float = 0.65
_GBT = "GB/T 5599-2019"
#: EN 14363: (Y/Q)_lim = 0.8 (flange climbing; not verified against the 2016 text); the assessment
#: quantity (Y/Q)₂ₘ: forces low-passed at 20 Hz, a 2 m sliding mean, evaluated every 0.5 m
#: (UIC 518 / EN 14363 assessment table, gensys.se course notes).
EN14363_YQ_LIMIT: float = 0.8
EN14363_WINDOW_M: float = 2.0
EN14363_STEP_M: float = 0.5
EN14363_LOWPASS_HZ: float = 20.0
_EN14363 = "EN 14363:2016"


def derailment_quotient(P, Q) -> np.ndarray:
    """Q/P = |Q|/P per sample and wheel (–); NaN where P ≤ 0 (the wheel has left the rail: the
    quotient is undefined and such samples are reported as contact losses, never hidden).

    :param P: (nt, nw) vertical wheel–rail force (N, ≥ 0 in contact).
    :param Q: (nt, nw) lateral wheel–rail force (N, either sign; |Q| enters).
    """
    P = _check_history("P", P, 2, "N")
    Q = _check_history("Q", Q, 2, "N")
    if Q.shape != P.shape:
        raise ValueError(f"Q: expected the shape of P {P.shape}, got {Q.shape}")
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(P > 0, np.abs(Q) / np.where(P > 0, P, 1.0), np.nan)


def offload_factor(P, P_static) -> np.ndarray:
    """ΔP/P = (P_static − P)/P_static per sample and wheel (–; 1 = the wheel unloaded, negative =
    more than its static load).

    :param P: (nt, nw) vertical wheel–rail force (N).
    :param P_static: (nw,) static wheel loads (N, > 0).
    """
    P = _check_history("P", P, 2, "N")
    P0 = np.asarray(P_static, dtype=np.float64)
    if P0.shape != (P.shape[1],) or not np.all(np.isfinite(P0)) or not np.all(P0 > 0):
        raise ValueError(f"P_static: expected ({P.shape[1]},) finite loads > 0 N, got shape {P0.shape}")
    return (P0[None, :] - P) / P0[None, :]


def en14363_yq_2m(Y, Q, fs_hz: float, speed_m_s: float, *, lowpass_hz: Optional[float] = EN14363_LOWPASS_HZ,
                  window_m: float = EN14363_WINDOW_M, step_m: float = EN14363_STEP_M) -> Tuple[np.ndarray, np.ndarray]:
    """EN 14363's (Y/Q)₂ₘ per wheel: the lateral force Y and the vertical force Q (EN 14363's
    letters: Y lateral, Q vertical — in this project's channels ``wheel_Q`` and ``wheel_P``) are
    low-passed at ``lowpass_hz`` (:func:`zero_phase_lowpass`; None skips it), the signed ratio Y/Q
    is taken per sample, averaged over a sliding window of ``window_m`` of track (rectangular, the
    window's samples at constant speed: N = round(window_m/(v·dt))), evaluated every ``step_m``,
    and its magnitude returned. Both signs count, as both tails (0.15 % and 99.85 %) are assessed
    in the standard; averaging the signed ratio keeps the low-pass's ringing from adding to it
    (|Y| would rectify the ringing: +4 % on a 50 ms pulse).

    A rectangular pulse of Y/Q = r over L ≤ window_m metres gives r·L/window_m at its maximum
    (without the low-pass; tested).

    :param Y: (nt, nw) lateral wheel–rail force (N, either sign).
    :param Q: (nt, nw) vertical wheel–rail force (N); a window containing a sample with Q ≤ 0 (no
        contact) is NaN.
    :param fs_hz: sampling rate (Hz).
    :param speed_m_s: train speed (m/s), constant.
    :returns: ``(values, centre_index)``: (m, nw) |(Y/Q)₂ₘ| at each evaluation point, and (m,)
        the sample index at each window's centre.
    :raises ValueError: bad ``Y``/``Q`` (NaN, shapes), fs_hz too low for the 20 Hz filter, a
        record shorter than the window (naming ``Y``).
    """
    Y = _check_history("Y", Y, 2, "N")
    Q = _check_history("Q", Q, 2, "N")
    if Q.shape != Y.shape:
        raise ValueError(f"Q: expected the shape of Y {Y.shape}, got {Q.shape}")
    fs = _check_positive("fs_hz", fs_hz, "Hz")
    v = _check_positive("speed_m_s", speed_m_s, "m/s")
    w = _check_positive("window_m", window_m, "m")
    st = _check_positive("step_m", step_m, "m")
    n_win = max(1, int(round(w * fs / v)))
    n_step = max(1, int(round(st * fs / v)))
    if Y.shape[0] < n_win:
        raise ValueError(f"Y: {Y.shape[0]} samples cover {Y.shape[0] * v / fs:.3g} m at {v:g} m/s, "
                         f"shorter than the {w:g} m window")
    contact = Q > 0
    if lowpass_hz is not None:
        Y = zero_phase_lowpass(Y, fs, lowpass_hz)
        Q = zero_phase_lowpass(Q, fs, lowpass_hz)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(contact & (Q > 0), Y / np.where(Q > 0, Q, 1.0), np.nan)
    # sliding mean over full windows: cumulative sums; a NaN anywhere in a window makes it NaN
    bad = np.isnan(r)
    cs = np.vstack([np.zeros((1, r.shape[1])), np.cumsum(np.where(bad, 0.0, r), axis=0)])
    cb = np.vstack([np.zeros((1, r.shape[1])), np.cumsum(bad, axis=0)])
    starts = np.arange(0, r.shape[0] - n_win + 1, n_step)
    mean = (cs[starts + n_win] - cs[starts]) / n_win
    mean[(cb[starts + n_win] - cb[starts]) > 0] = np.nan
    return np.abs(mean), starts + n_win // 2


@dataclass(frozen=True)
class ContactLossEvent:
    """One interval without wheel–rail contact of one wheel."""

    wheel: int      #: wheel index (column of P)
    car: int        #: car index, wheel // wheels_per_car
    t_start: float  #: first sample without contact (s)
    t_end: float    #: last sample without contact (s)

    @property
    def duration(self) -> float:
        return self.t_end - self.t_start


@dataclass(frozen=True)
class SafetyIndices:
    """Derailment and offload factors of a passage.

    Wheels are the columns of P and Q: car by car, wheelset by wheelset (front first), left then
    right (2·j = left wheel of wheelset j).

    Attributes:
        times: (nt,) s.
        derailment: (nt, nw) Q/P = |Q|/P (–); NaN where P = 0 (no contact: see ``contact_loss``).
        offload: (nt, nw) ΔP/P = (P_static − P)/P_static (–); 1 where the wheel has left the rail.
        max_derailment_per_wheel, max_offload_per_wheel: (nw,) maxima over the passage.
        max_derailment_per_car, max_offload_per_car: (ncar,).
        max_derailment, max_offload: overall maxima; ``*_at``: (time s, wheel) where they occur.
        contact_loss: intervals without contact, per wheel, in time order.
        wheels_per_car: wheels per car (8 for a 4-axle car).
    """

    times: np.ndarray
    derailment: np.ndarray
    offload: np.ndarray
    max_derailment_per_wheel: np.ndarray
    max_offload_per_wheel: np.ndarray
    max_derailment_per_car: np.ndarray
    max_offload_per_car: np.ndarray
    max_derailment: float
    max_offload: float
    max_derailment_at: tuple
    max_offload_at: tuple
    contact_loss: List[ContactLossEvent]
    wheels_per_car: int


def _nanmax_cols(a: np.ndarray) -> np.ndarray:
    out = np.full(a.shape[1], np.nan)
    ok = ~np.all(np.isnan(a), axis=0)
    if np.any(ok):
        out[ok] = np.nanmax(a[:, ok], axis=0)
    return out


def _argmax_at(a: np.ndarray, times: np.ndarray) -> tuple:
    if a.size == 0 or np.all(np.isnan(a)):
        return (float("nan"), -1)
    k = int(np.nanargmax(a))
    i, j = np.unravel_index(k, a.shape)
    return (float(times[i]), int(j))


def safety_indices(P: Any, Q: Any, P_static: Any, times: Any, *, in_contact: Any = None,
                   wheels_per_car: int = 8) -> SafetyIndices:
    """Derailment factor Q/P and offload factor ΔP/P per wheel from force histories.

    Args:
        P: (nt, nw) N, vertical wheel forces (≥ 0; 0 = no contact).
        Q: (nt, nw) N, lateral wheel forces (either sign: the factor uses |Q|).
        P_static: (nw,) N or a scalar, the static wheel loads.
        times: (nt,) s, increasing.
        in_contact: (nt, nw) bool, optional; default ``P > 0``. Intervals where it is false are
            reported as :class:`ContactLossEvent` (never hidden) and excluded from Q/P.
        wheels_per_car: wheels per car for the per-car maxima; nw must be a multiple of it.
    """
    P = np.asarray(P, dtype=float)
    Q = np.asarray(Q, dtype=float)
    times = np.asarray(times, dtype=float)
    if P.ndim != 2:
        raise ValueError(f"P: must have shape (nt, n_wheels), got {P.shape}")
    nt, nw = P.shape
    if Q.shape != P.shape:
        raise ValueError(f"Q: must have the shape of P {P.shape}, got {Q.shape}")
    if times.shape != (nt,):
        raise ValueError(f"times: must have shape ({nt},), got {times.shape}")
    if nt > 1 and not np.all(np.diff(times) > 0):
        raise ValueError("times: must be increasing")
    Ps = np.broadcast_to(np.asarray(P_static, dtype=float), (nw,)) if np.ndim(P_static) == 0 \
        else np.asarray(P_static, dtype=float)
    if Ps.shape != (nw,):
        raise ValueError(f"P_static: must have shape ({nw},) or be a scalar, got {Ps.shape}")
    if not np.all(Ps > 0):
        raise ValueError("P_static: static wheel loads must be > 0")
    if isinstance(wheels_per_car, bool) or int(wheels_per_car) != wheels_per_car or wheels_per_car < 1 \
            or nw % int(wheels_per_car):
        raise ValueError(f"wheels_per_car: must be a positive integer dividing n_wheels = {nw}, "
                         f"got {wheels_per_car!r}")
    wpc = int(wheels_per_car)
    if in_contact is None:
        contact = P > 0
    else:
        contact = np.asarray(in_contact, dtype=bool)
        if contact.shape != P.shape:
            raise ValueError(f"in_contact: must have the shape of P {P.shape}, got {contact.shape}")
    dq = np.where(contact, derailment_quotient(P, Q), np.nan)
    off = offload_factor(P, Ps)
    ncar = nw // wpc
    mdw = _nanmax_cols(dq)
    mow = off.max(axis=0) if nt else np.full(nw, np.nan)
    mdc = np.array([np.nanmax(mdw[c * wpc:(c + 1) * wpc]) if not np.all(np.isnan(mdw[c * wpc:(c + 1) * wpc]))
                    else np.nan for c in range(ncar)])
    moc = np.array([np.max(mow[c * wpc:(c + 1) * wpc]) for c in range(ncar)]) if nt else np.full(ncar, np.nan)
    events: List[ContactLossEvent] = []
    for j in range(nw):
        lost = ~contact[:, j]
        if not np.any(lost):
            continue
        edges = np.diff(np.concatenate([[0], lost.astype(int), [0]]))
        starts = np.flatnonzero(edges == 1)
        ends = np.flatnonzero(edges == -1) - 1
        for a, b in zip(starts, ends):
            events.append(ContactLossEvent(wheel=j, car=j // wpc, t_start=float(times[a]),
                                           t_end=float(times[b])))
    events.sort(key=lambda e: (e.t_start, e.wheel))
    return SafetyIndices(
        times=times, derailment=dq, offload=off, max_derailment_per_wheel=mdw,
        max_offload_per_wheel=mow, max_derailment_per_car=mdc, max_offload_per_car=moc,
        max_derailment=float(np.nanmax(mdw)) if not np.all(np.isnan(mdw)) else float("nan"),
        max_offload=float(np.max(mow)) if nt else float("nan"),
        max_derailment_at=_argmax_at(dq, times), max_offload_at=_argmax_at(off, times),
        contact_loss=events, wheels_per_car=wpc)


def per_car_max(values: np.ndarray, wheels_per_car: int) -> List[Tuple[Optional[float], Optional[int]]]:
    """Per car, the largest finite value over time and the car's wheels, with the wheel's global
    index: ``[(value, wheel), ...]``; ``(None, None)`` for a car with no finite value.

    :param values: (nt, nw) per-wheel values (NaN / −inf = not evaluated).
    :param wheels_per_car: wheels per car; nw must be a multiple of it.
    """
    v = np.asarray(values, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] % int(wheels_per_car):
        raise ValueError(f"values: expected (nt, n_cars·{wheels_per_car}) per-wheel values, got shape {v.shape}")
    out = []
    for c in range(v.shape[1] // wheels_per_car):
        blk = v[:, c * wheels_per_car:(c + 1) * wheels_per_car]
        ok = np.isfinite(blk)
        if not ok.any():
            out.append((None, None))
            continue
        k = int(np.argmax(np.where(ok, blk, -np.inf)))
        i, j = np.unravel_index(k, blk.shape)
        out.append((float(blk[i, j]), int(c * wheels_per_car + j)))
    return out


# ------------------------------------------------------------------------------------------------
# A run, per car
# ------------------------------------------------------------------------------------------------
def _window(mask: np.ndarray) -> Optional[slice]:
    """The span from the first to the last True sample of a (nt,) mask, or None."""
    if not mask.any():
        return None
    i0 = int(np.argmax(mask))
    i1 = mask.size - int(np.argmax(mask[::-1]))
    return slice(i0, i1)


def _max_of(evals: List[Evaluation], key: str) -> Dict[str, Any]:
    """The evaluation with the largest value among the cars, with its car index."""
    best, car = None, None
    for c, e in enumerate(evals):
        if e.value is not None and math.isfinite(e.value) and (best is None or e.value > best.value):
            best, car = e, c
    if best is None:
        return {"quantity": key, "value": None, "car": None}
    d = best.to_dict()
    d["car"] = car
    return d


def evaluate_run(*, t, carbody_vertical, carbody_lateral, car_window, wheel_P, wheel_Q, static_P,
                 wheel_zone, speed_m_s: float, wheels_per_car: int,
                 deck: Mapping[str, np.ndarray], deck_window, deck_frequencies_hz: Sequence[float],
                 track_kind: str) -> Dict[str, Any]:
    """Every evaluation of this module for one run, per car, as a JSON-ready dict.

    :param t: (nt,) time (s), uniformly sampled.
    :param carbody_vertical, carbody_lateral: (nt, cars) car-body accelerations (m/s²).
    :param car_window: (nt, cars) bool, True while the car is in the evaluation zone; the comfort
        indices use each car's span from its first to its last True sample.
    :param wheel_P, wheel_Q: (nt, nw) vertical and lateral wheel–rail forces (N).
    :param static_P: (nw,) static wheel loads (N).
    :param wheel_zone: (nt, nw) bool, True while the wheel is in the evaluation zone (the safety
        maxima are taken there; (Y/Q)₂ₘ at windows whose centre is there).
    :param speed_m_s: train speed (m/s).
    :param wheels_per_car: wheels per car (8 for four wheelsets).
    :param deck: name → (nt,) vertical deck acceleration (m/s²) of each probe.
    :param deck_window: (nt,) bool, the time the train is on or near the bridge.
    :param deck_frequencies_hz: the deck's vertical mode frequencies (Hz) for the cut-off.
    :param track_kind: key of :data:`EN1990_TRACK_KIND` (``"ladder"``, ``"slab"``, ``"deck"``) or directly
        ``"ballasted"`` / ``"direct_fastened"``.

    Keys: ``deck`` (per probe and ``max`` with its ``probe``), ``carbody`` and ``safety`` (``cars``:
    one dict of evaluations per car, 0 = leading car; ``max``: per quantity the largest with its
    ``car``), ``not_evaluated`` (what was left out and why).
    """
    t = np.asarray(t, dtype=np.float64)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"t: expected a (nt,) time array with nt ≥ 2, got shape {t.shape}")
    dt = float(t[1] - t[0])
    fs = 1.0 / dt
    az = _check_history("carbody_vertical", carbody_vertical, 2)
    ay = _check_history("carbody_lateral", carbody_lateral, 2)
    cw = np.asarray(car_window, dtype=bool)
    if az.shape != ay.shape or cw.shape != az.shape or az.shape[0] != t.size:
        raise ValueError(f"car_window: carbody_vertical, carbody_lateral and car_window must all be "
                         f"({t.size}, cars); got {az.shape}, {ay.shape}, {cw.shape}")
    P = _check_history("wheel_P", wheel_P, 2, "N")
    Qf = _check_history("wheel_Q", wheel_Q, 2, "N")
    zone = np.asarray(wheel_zone, dtype=bool)
    if zone.shape != P.shape or P.shape[0] != t.size:
        raise ValueError(f"wheel_zone: expected the shape of wheel_P ({t.size}, nw), got {zone.shape}")
    wpc = int(wheels_per_car)
    if P.shape[1] != az.shape[1] * wpc:
        raise ValueError(f"wheels_per_car: {wpc} wheels × {az.shape[1]} cars ≠ {P.shape[1]} wheels")
    kind = EN1990_TRACK_KIND.get(track_kind, track_kind)
    if kind not in EN1990_LIMITS_MS2:
        raise ValueError(f"track_kind: expected one of {sorted(EN1990_TRACK_KIND)} or "
                         f"{sorted(EN1990_LIMITS_MS2)}, got {track_kind!r}")

    # ---- deck (EN 1990 A2.4.4.2.1)
    f_cut = en1990_cutoff_hz(deck_frequencies_hz)
    dwin = _window(np.asarray(deck_window, dtype=bool))
    deck_out: Dict[str, Any] = {}
    deck_evals: List[Tuple[str, Evaluation]] = []
    for name, a in deck.items():
        if dwin is None:
            continue
        within = np.zeros(t.size, bool)
        within[dwin] = True
        peak, k = en1990_deck_acceleration(_check_history(f"deck[{name!r}]", a), fs, f_cut, within=within)
        lim = EN1990_LIMITS_MS2[kind]
        e = Evaluation("deck_acc_vertical_peak", peak, "m/s^2", lim, _verdict(peak, lim), _EN1990,
                       "A2.4.4.2.1(4)P, γ_df" if kind == "direct_fastened" else "A2.4.4.2.1(4)P, γ_bt",
                       True,  # both recommended values corroborated (docs/evaluation.md §4, §10)
                       f"peak of |a| with frequencies up to {f_cut:g} Hz (zero-phase Butterworth, -3 dB at "
                       f"f_cut), the record's first and last {EN1990_EDGE_PERIODS / f_cut:.3g} s excluded "
                       f"(filter edges); track kind {kind} ({track_kind})", {"t_s": float(t[k]), "f_cut_hz": f_cut})
        deck_out[name] = e.to_dict()
        deck_evals.append((name, e))
    if deck_evals:
        name, e = max(deck_evals, key=lambda ne: ne[1].value)
        deck_out["max"] = dict(e.to_dict(), probe=name)
    deck_out["f_cut_hz"] = f_cut

    # ---- car body (Sperling, ISO 2631-1)
    cars_cb: List[Dict[str, Evaluation]] = []
    for c in range(az.shape[1]):
        win = _window(cw[:, c])
        ev: Dict[str, Evaluation] = {}
        for direction, acc, wname in (("vertical", az[:, c], "Wk"), ("lateral", ay[:, c], "Wd")):
            rec = acc[win] if win is not None else acc[:0]
            if rec.size / fs < 1.0 / SPERLING_BAND_HZ[0]:
                note = f"the car's window ({rec.size / fs:.3g} s) is shorter than {1.0 / SPERLING_BAND_HZ[0]:g} s"
                ev[f"sperling_wz_{direction}"] = Evaluation(f"sperling_wz_{direction}", None, "-",
                                                            GBT5599_SPERLING_GRADES[-1][0], None,
                                                            f"Sperling; {_GBT}", "Appendix E", False, note)
                ev[f"iso2631_{wname.lower()}_rms_{direction}"] = Evaluation(
                    f"iso2631_{wname.lower()}_rms_{direction}", None, "m/s^2", None, None,
                    "ISO 2631-1:1997", "6.1, Annex A", None, note)
                continue
            sp = sperling_wz(rec, fs, direction)
            i_seg = int(np.argmax(sp.segment_wz))
            ev[f"sperling_wz_{direction}"] = Evaluation(
                f"sperling_wz_{direction}", sp.wz, "-", GBT5599_SPERLING_GRADES[-1][0],
                _verdict(sp.wz, GBT5599_SPERLING_GRADES[-1][0]),
                f"Sperling; {_GBT}", "Appendix E (Wz); grades for passenger cars", False,
                f"max over {sp.segment_wz.size} segment(s) of {sp.segment_s:g} s, "
                f"{SPERLING_BAND_HZ[0]:g}-{SPERLING_BAND_HZ[1]:g} Hz; Sperling: {_sperling_rating(sp.wz)}; "
                f"GB/T 5599 grade (unverified): {_gbt_grade(sp.wz)}",
                {"t_s": float(t[win][0] + sp.segment_start_s[i_seg]), "segment_s": sp.segment_s,
                 "segments": int(sp.segment_wz.size)})
            aw = iso2631_weighted_rms(rec, fs, wname)
            ev[f"iso2631_{wname.lower()}_rms_{direction}"] = Evaluation(
                f"iso2631_{wname.lower()}_rms_{direction}", aw, "m/s^2", None, None, "ISO 2631-1:1997",
                f"6.1 Eq. (1), weighting {wname} (Annex A); comfort scale Annex C (informative)", None,
                f"a_w over the car's window ({rec.size / fs:.3g} s); Annex C reaction (scale not verified): "
                f"{iso2631_comfort_reaction(aw)}", {"t_start_s": float(t[win][0]), "t_end_s": float(t[win][-1])})
        cars_cb.append(ev)
    cb_keys = list(cars_cb[0]) if cars_cb else []
    carbody = {"cars": [{k: e.to_dict() for k, e in ev.items()} for ev in cars_cb],
               "max": {k: _max_of([ev[k] for ev in cars_cb], k) for k in cb_keys}}

    # ---- running safety
    qp = np.where(zone, derailment_quotient(P, Qf), np.nan)
    off = np.where(zone, offload_factor(P, static_P), np.nan)
    yq_all, centre = en14363_yq_2m(Qf, P, fs, speed_m_s)
    yq = np.where(zone[centre], yq_all, np.nan)
    lost_windows = int(np.sum(zone[centre] & np.isnan(yq_all)))
    tc = t[centre]
    cars_sf: List[Dict[str, Evaluation]] = []
    for c, ((vq, wq), (vo, wo), (vy, wy)) in enumerate(zip(per_car_max(qp, wpc), per_car_max(off, wpc),
                                                           per_car_max(yq, wpc))):
        def at(values, times, wheel):
            if wheel is None:
                return {}
            col = np.where(np.isfinite(values[:, wheel]), values[:, wheel], -np.inf)
            return {"t_s": float(times[int(np.argmax(col))]), "wheel": int(wheel)}
        cars_sf.append({
            "gbt5599_derailment_quotient": Evaluation(
                "gbt5599_derailment_quotient", vq, "-", GBT5599_DERAILMENT_LIMIT,
                _verdict(vq, GBT5599_DERAILMENT_LIMIT), _GBT, "derailment quotient Q/P", False,
                "|Q|/P per sample, unfiltered (the standard's filter / time window not verified); "
                "samples without contact excluded and reported as contact losses", at(qp, t, wq)),
            "gbt5599_wheel_load_reduction": Evaluation(
                "gbt5599_wheel_load_reduction", vo, "-", GBT5599_OFFLOAD_LIMIT,
                _verdict(vo, GBT5599_OFFLOAD_LIMIT), _GBT, "wheel-load reduction ΔP/P", False,
                "(P_static − P)/P_static per sample, unfiltered (the standard's definition of P̄, filter and "
                "window not verified)", at(off, t, wo)),
            "en14363_yq_2m": Evaluation(
                "en14363_yq_2m", vy, "-", EN14363_YQ_LIMIT, _verdict(vy, EN14363_YQ_LIMIT), _EN14363,
                "(Y/Q)_2m, flange climbing", False,
                f"forces low-passed at {EN14363_LOWPASS_HZ:g} Hz, {EN14363_WINDOW_M:g} m sliding mean every "
                f"{EN14363_STEP_M:g} m; maximum over the passage (the test-zone percentiles do not apply to "
                f"one passage)", at(yq, tc, wy)),
        })
    sf_keys = list(cars_sf[0]) if cars_sf else []
    safety = {"cars": [{k: e.to_dict() for k, e in ev.items()} for ev in cars_sf],
              "max": {k: _max_of([ev[k] for ev in cars_sf], k) for k in sf_keys},
              "en14363_windows_without_contact": lost_windows}
    return {
        "deck": deck_out,
        "carbody": carbody,
        "safety": safety,
        "not_evaluated": [
            "EN 12299 mean comfort N_MV: its weightings and 5 s / 5 min statistics could not be verified",
            "EN 14363 ΔQ/Q0: a stationary twist-test criterion, not a running one",
            "EN 14363 test-zone statistics (percentiles): one simulated passage; the maximum is reported",
            "EN 1990 A2 lateral deck acceleration: the clause limits the vertical acceleration",
        ],
    }
