"""One-sided power spectral densities (PSDs) of track irregularities, and unit converters.

Convention (the whole package uses it; ``docs/irregularity.md`` repeats it):

* the argument is the **spatial angular frequency** Ω in rad/m (Ω = 2π f = 2π/λ, with f the spatial
  frequency in cycle/m = 1/m and λ the wavelength in m);
* the value is a **one-sided** PSD S(Ω) in **m²/(rad/m)**, defined for Ω > 0, such that the variance of
  the irregularity over a wavelength band [λ_min, λ_max] is σ² = ∫ S(Ω) dΩ over [2π/λ_max, 2π/λ_min];
* every component is a length in metres: vertical profile v, alignment a, cross-level c (the height
  difference z_L − z_R, not an angle) and gauge deviation g = y_L − y_R (see ``profiles``).

Other conventions convert with: S_f(f) = 2π S(2π f) (per cycle/m, in m²/(1/m)); two-sided
S₂(Ω) = S(Ω)/2 on −∞ < Ω < ∞; per wavelength S_λ(λ) = S(2π/λ)·2π/λ² (in m²/m).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, Optional, Sequence, Tuple

import numpy as np

from .._lazy import LazyModule

integrate = LazyModule("scipy.integrate")  # imported on first use (tblad._lazy)

__all__ = [
    "COMPONENTS", "PSD", "FRAPsd", "GermanPsd", "ChinaBallastlessPsd", "SatoPsd", "TabulatedPsd",
    "FRA_TABLE", "GERMAN_TABLE", "GERMAN_OMEGA_C", "GERMAN_OMEGA_R", "GERMAN_OMEGA_S",
    "TBT3352_TABLE", "TBT3352_F_RANGE", "SATO_A_DEFAULT",
    "fra_spectra", "german_spectra", "china_ballastless_spectra", "sato_spectra",
    "omega_from_frequency", "frequency_from_omega", "omega_from_wavelength", "wavelength_from_omega",
    "psd_per_cycle_from_per_rad", "psd_per_rad_from_per_cycle", "two_sided_from_one_sided",
    "one_sided_from_two_sided", "psd_per_wavelength", "band_omega",
]

TWO_PI = 2.0 * math.pi
#: The four irregularity components, in the order used everywhere (seed streams, plots, CSV).
COMPONENTS: Tuple[str, ...] = ("vertical", "alignment", "cross_level", "gauge")
_CM2_TO_M2 = 1.0e-4  # 1 cm² = 1e-4 m²
_MM2_TO_M2 = 1.0e-6  # 1 mm² = 1e-6 m²


# --------------------------------------------------------------------------------------------
# Converters between conventions (element-wise on numpy arrays or floats)
# --------------------------------------------------------------------------------------------
def omega_from_frequency(f):
    """Spatial angular frequency Ω = 2π f (rad/m) from the spatial frequency f (cycle/m = 1/m)."""
    return TWO_PI * np.asarray(f, dtype=np.float64)


def frequency_from_omega(omega):
    """Spatial frequency f = Ω/(2π) (1/m) from the spatial angular frequency Ω (rad/m)."""
    return np.asarray(omega, dtype=np.float64) / TWO_PI


def omega_from_wavelength(wavelength_m):
    """Ω = 2π/λ (rad/m) from the wavelength λ (m)."""
    return TWO_PI / np.asarray(wavelength_m, dtype=np.float64)


def wavelength_from_omega(omega):
    """λ = 2π/Ω (m) from the spatial angular frequency Ω (rad/m)."""
    return TWO_PI / np.asarray(omega, dtype=np.float64)


def psd_per_cycle_from_per_rad(s_omega):
    """S_f = 2π S_Ω: a PSD per rad/m (m²/(rad/m)) at Ω = 2πf as a PSD per cycle/m (m²/(1/m)) at f.

    Both describe the same variance: S_f df = S_Ω dΩ with dΩ = 2π df.
    """
    return TWO_PI * np.asarray(s_omega, dtype=np.float64)


def psd_per_rad_from_per_cycle(s_f):
    """S_Ω = S_f/(2π): inverse of :func:`psd_per_cycle_from_per_rad`."""
    return np.asarray(s_f, dtype=np.float64) / TWO_PI


def two_sided_from_one_sided(s_one):
    """Two-sided PSD S₂(Ω) = S₁(Ω)/2 (defined for −∞ < Ω < ∞, even), same variance."""
    return 0.5 * np.asarray(s_one, dtype=np.float64)


def one_sided_from_two_sided(s_two):
    """One-sided PSD S₁(Ω) = 2 S₂(Ω) for Ω > 0: inverse of :func:`two_sided_from_one_sided`."""
    return 2.0 * np.asarray(s_two, dtype=np.float64)


def psd_per_wavelength(psd: "PSD", wavelength_m):
    """PSD per unit wavelength S_λ(λ) = S(2π/λ)·2π/λ² in m²/m, so that σ² = ∫ S_λ dλ.

    :param psd: a :class:`PSD` (one-sided, per rad/m).
    :param wavelength_m: wavelengths λ in m, any shape, > 0.
    """
    lam = np.asarray(wavelength_m, dtype=np.float64)
    return psd(TWO_PI / lam) * TWO_PI / lam**2


def band_omega(band_m: Sequence[float], *, field: str = "band_m") -> Tuple[float, float]:
    """Convert a wavelength band [λ_min, λ_max] (m) to (Ω_lo, Ω_hi) = (2π/λ_max, 2π/λ_min) in rad/m.

    :raises ValueError: naming ``field`` if the band is not two finite numbers 0 < λ_min < λ_max.
    """
    try:
        lo, hi = (float(v) for v in band_m)
    except (TypeError, ValueError):
        raise ValueError(f"{field}: expected [lambda_min, lambda_max] in m, got {band_m!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
        raise ValueError(f"{field}: need finite wavelengths 0 < lambda_min < lambda_max (m), got {band_m!r}")
    return TWO_PI / hi, TWO_PI / lo


def _omega_array(omega) -> np.ndarray:
    arr = np.asarray(omega, dtype=np.float64)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise ValueError("omega: the spatial angular frequency must be finite and > 0 (rad/m)")
    return arr


# --------------------------------------------------------------------------------------------
# Base class
# --------------------------------------------------------------------------------------------
class PSD:
    """A one-sided PSD S(Ω) in m²/(rad/m) of spatial angular frequency Ω in rad/m.

    Call it on Ω (float or array of any shape, every value > 0) to get S with the same shape.
    Subclasses implement ``_evaluate`` and may set ``breakpoints`` (rad/m, kinks for the quadrature)
    and ``omega_range`` (rad/m, the range where the PSD is defined; outside it ``__call__`` raises).
    """

    #: Ω values (rad/m) where S has a kink; passed to the quadrature of :meth:`variance`.
    breakpoints: Tuple[float, ...] = ()
    #: (Ω_min, Ω_max) in rad/m where the PSD is defined, or None for all Ω > 0.
    omega_range: Optional[Tuple[float, float]] = None

    def __call__(self, omega):
        """S(Ω) in m²/(rad/m); ``omega`` in rad/m (float or array, > 0)."""
        arr = _omega_array(omega)
        out = np.asarray(self._evaluate(arr), dtype=np.float64)
        return out[()] if out.ndim == 0 else out

    def _evaluate(self, omega: np.ndarray) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def per_cycle(self, f):
        """The same PSD per cycle/m: S_f(f) = 2π S(2π f) in m²/(1/m), f in 1/m."""
        return psd_per_cycle_from_per_rad(self(omega_from_frequency(f)))

    def variance(self, band_m: Sequence[float] = (1.0, 80.0)) -> float:
        """σ² = ∫ S dΩ over the wavelength band [λ_min, λ_max] (m), in m² (adaptive quadrature)."""
        lo, hi = band_omega(band_m)
        # integrate piece by piece between the kinks (any number of them, e.g. a long table)
        edges = [lo] + sorted(p for p in self.breakpoints if lo < p < hi) + [hi]
        total = 0.0
        for a, b in zip(edges[:-1], edges[1:]):
            total += integrate.quad(lambda w: float(self(w)), a, b, limit=200, epsabs=0.0,
                                    epsrel=1e-11)[0]
        return float(total)

    def rms(self, band_m: Sequence[float] = (1.0, 80.0)) -> float:
        """σ = sqrt(variance over the band), in m."""
        return math.sqrt(self.variance(band_m))


def _check_component(component: str, allowed: Sequence[str] = COMPONENTS) -> str:
    if component not in allowed:
        raise ValueError(f"component: expected one of {list(allowed)}, got {component!r}")
    return component


# --------------------------------------------------------------------------------------------
# US FRA classes 1-6
# --------------------------------------------------------------------------------------------
#: US FRA track classes: A_v, A_a in cm²·rad/m, Ω_s, Ω_c in rad/m (k = 0.25 is applied separately).
#: Source: the FRA track-geometry fits as tabulated in Garg & Dukkipati, "Dynamics of Railway
#: Vehicle Systems" (1984), and in Zhai, "Vehicle-Track Coupled Dynamics" (2020, ch. 3);
#: transcribed from those secondary sources.
FRA_TABLE: Dict[int, Dict[str, float]] = {
    1: {"A_v": 1.2107, "A_a": 3.3634, "omega_s": 0.6046, "omega_c": 0.8245},
    2: {"A_v": 1.0181, "A_a": 1.2107, "omega_s": 0.9308, "omega_c": 0.8245},
    3: {"A_v": 0.6816, "A_a": 0.4128, "omega_s": 0.8520, "omega_c": 0.8245},
    4: {"A_v": 0.5376, "A_a": 0.3027, "omega_s": 1.1312, "omega_c": 0.8245},
    5: {"A_v": 0.2095, "A_a": 0.0762, "omega_s": 0.8209, "omega_c": 0.8245},
    6: {"A_v": 0.0339, "A_a": 0.0339, "omega_s": 0.4380, "omega_c": 0.8245},
}


@dataclass(frozen=True)
class FRAPsd(PSD):
    """US FRA track-class PSD (classes 1–6), one-sided, S in m²/(rad/m), Ω in rad/m.

    The published forms, with Ω in rad/m, A in cm²·rad/m, give S in cm²/(rad/m):

    * vertical profile  S_v = k A_v Ω_c² / (Ω² (Ω² + Ω_c²))
    * alignment         S_a = k A_a Ω_c² / (Ω² (Ω² + Ω_c²))
    * cross-level/gauge S_c = S_g = 4 k A_v Ω_c² / ((Ω² + Ω_c²)(Ω² + Ω_s²))

    with k = 0.25; this class multiplies by 1e-4 m²/cm². Cross-level is the height difference
    z_L − z_R (m), gauge the deviation y_L − y_R (m).

    :param component: one of ``COMPONENTS``.
    :param track_class: FRA class 1 (worst) … 6 (best), see :data:`FRA_TABLE`.
    :param k: the safety factor of the fit, 0.25 (the usual value; 0.5…1 are used for worse track).
    """

    component: str
    track_class: int
    k: float = 0.25

    def __post_init__(self):
        _check_component(self.component)
        if isinstance(self.track_class, bool) or self.track_class not in FRA_TABLE:
            raise ValueError(f"track_class: expected an FRA class 1..6, got {self.track_class!r}")
        if not (math.isfinite(self.k) and self.k > 0):
            raise ValueError(f"k: expected a finite factor > 0, got {self.k!r}")

    @property
    def parameters(self) -> Dict[str, float]:
        """A_v, A_a in m²·rad/m (SI), Ω_s, Ω_c in rad/m."""
        p = FRA_TABLE[self.track_class]
        return {"A_v": p["A_v"] * _CM2_TO_M2, "A_a": p["A_a"] * _CM2_TO_M2,
                "omega_s": p["omega_s"], "omega_c": p["omega_c"]}

    def _evaluate(self, omega):
        p = self.parameters
        w2, c2, s2 = omega**2, p["omega_c"] ** 2, p["omega_s"] ** 2
        if self.component == "vertical":
            return self.k * p["A_v"] * c2 / (w2 * (w2 + c2))
        if self.component == "alignment":
            return self.k * p["A_a"] * c2 / (w2 * (w2 + c2))
        return 4.0 * self.k * p["A_v"] * c2 / ((w2 + c2) * (w2 + s2))


def fra_spectra(track_class: int, *, k: float = 0.25) -> Dict[str, PSD]:
    """The four FRA PSDs of a track class: ``{component: FRAPsd}``."""
    return {c: FRAPsd(c, track_class, k) for c in COMPONENTS}


# --------------------------------------------------------------------------------------------
# German (DB) low / high interference
# --------------------------------------------------------------------------------------------
#: Ω_c, Ω_r, Ω_s of the German spectra (rad/m).
GERMAN_OMEGA_C, GERMAN_OMEGA_R, GERMAN_OMEGA_S = 0.8246, 0.0206, 0.4380
#: A_a, A_v, A_g in m·rad (as the sources print it; dimensionally m²·rad/m) for low / high
#: interference. Source: the ORE B176 / DB spectra as tabulated in Zhai, "Vehicle-Track Coupled
#: Dynamics" (2020), and Chen & Zhai (1999); transcribed from those secondary sources.
GERMAN_TABLE: Dict[str, Dict[str, float]] = {
    "low": {"A_a": 2.119e-7, "A_v": 4.032e-7, "A_g": 5.32e-8},
    "high": {"A_a": 6.125e-7, "A_v": 1.080e-6, "A_g": 1.032e-7},
}


@dataclass(frozen=True)
class GermanPsd(PSD):
    """German (DB) high-speed track PSD, low or high interference; S in m²/(rad/m), Ω in rad/m.

    * vertical    S_v = A_v Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²))
    * alignment   S_a = A_a Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²))
    * cross-level S_θ = (A_v/b²) Ω_c² Ω² / ((Ω² + Ω_r²)(Ω² + Ω_c²)(Ω² + Ω_s²))   [rad²/(rad/m)]
    * gauge       S_g = A_g Ω_c² Ω² / ((Ω² + Ω_r²)(Ω² + Ω_c²)(Ω² + Ω_s²))

    The published cross-level S_θ is that of the angle θ (rad), with b = 0.75 m half the
    contact-point spacing. This class returns the height difference c = z_L − z_R = 2b·θ, whose PSD
    (2b)² S_θ = 4 A_v Ω_c² Ω² / ((Ω² + Ω_r²)(Ω² + Ω_c²)(Ω² + Ω_s²)) in m²/(rad/m) does not depend
    on b; :meth:`cross_level_angle` gives S_θ itself.

    :param component: one of ``COMPONENTS``.
    :param level: ``"low"`` or ``"high"`` interference.
    """

    component: str
    level: str

    #: half the contact-point spacing (m) that defines the published cross-level angle
    B_M = 0.75

    def __post_init__(self):
        _check_component(self.component)
        if self.level not in GERMAN_TABLE:
            raise ValueError(f"level: expected 'low' or 'high', got {self.level!r}")

    def _evaluate(self, omega):
        p = GERMAN_TABLE[self.level]
        w2 = omega**2
        c2, r2, s2 = GERMAN_OMEGA_C**2, GERMAN_OMEGA_R**2, GERMAN_OMEGA_S**2
        base = c2 / ((w2 + r2) * (w2 + c2))
        if self.component == "vertical":
            return p["A_v"] * base
        if self.component == "alignment":
            return p["A_a"] * base
        if self.component == "cross_level":
            return 4.0 * p["A_v"] * base * w2 / (w2 + s2)  # (2b)² · (A_v/b²)(...): b cancels
        return p["A_g"] * base * w2 / (w2 + s2)

    def cross_level_angle(self, omega):
        """The published cross-level PSD of the angle, S_θ(Ω) in rad²/(rad/m) (b = 0.75 m)."""
        if self.component != "cross_level":
            raise ValueError(f"cross_level_angle: only for component 'cross_level', not {self.component!r}")
        return self(omega) / (2.0 * self.B_M) ** 2


def german_spectra(level: str) -> Dict[str, PSD]:
    """The four German PSDs of an interference level: ``{component: GermanPsd}``."""
    return {c: GermanPsd(c, level) for c in COMPONENTS}


# --------------------------------------------------------------------------------------------
# Chinese ballastless track, TB/T 3352-2014
# --------------------------------------------------------------------------------------------
#: TB/T 3352-2014 "PSD of ballastless track irregularities of high-speed railway":
#: S(f) = A / f^k (f in 1/m, S in mm²/(1/m)), piecewise between breakpoints f (1/m).
#: Per component: ``breaks`` (f_1 < f_2 < ...), ``segments`` ((A_1, k_1), (A_2, k_2), ...), segment i
#: holding on [f_{i-1}, f_i]. Transcribed from the standard's fitting table as reproduced in the
#: literature; the segments meet at the breakpoints within 0.3 % (checked by a test). The standard
#: fits left/right-rail vertical profile and alignment; this package applies them to v and a.
TBT3352_TABLE: Dict[str, Dict[str, tuple]] = {
    "vertical": {"breaks": (0.0187, 0.0474, 0.1533),
                 "segments": ((1.0544e-5, 3.3891), (3.5588e-3, 1.9271), (1.9784e-2, 1.3643),
                              (3.9488e-4, 3.4516))},
    "alignment": {"breaks": (0.0450, 0.1234),
                  "segments": ((3.9513e-3, 1.8670), (1.1047e-2, 1.5354), (7.5633e-4, 2.8171))},
    "cross_level": {"breaks": (0.0258, 0.1163),
                    "segments": ((3.6148e-3, 1.7278), (4.3685e-2, 1.0461), (4.5867e-3, 2.0939))},
    "gauge": {"breaks": (0.1090, 0.2938),
              "segments": ((5.4978e-2, 0.8282), (5.0701e-3, 1.9037), (1.8778e-4, 4.5948))},
}
#: Spatial-frequency range (1/m) of TB/T 3352-2014: wavelengths 2 m to 200 m.
TBT3352_F_RANGE: Tuple[float, float] = (0.005, 0.5)


@dataclass(frozen=True)
class ChinaBallastlessPsd(PSD):
    """Chinese ballastless-track PSD (TB/T 3352-2014); S in m²/(rad/m), Ω in rad/m.

    The standard gives S_f(f) = A/f^k in mm²/(1/m) for f in 1/m (see :data:`TBT3352_TABLE`); this
    class returns S(Ω) = 1e-6 · S_f(Ω/2π) / (2π).

    :param component: one of ``COMPONENTS``.
    :param extrapolate: the standard covers 2–200 m (f = 0.005–0.5 1/m). With ``False`` (default) a
        frequency outside raises ValueError; with ``True`` the first and last power laws continue.
    """

    component: str
    extrapolate: bool = False

    def __post_init__(self):
        _check_component(self.component)
        if not isinstance(self.extrapolate, bool):
            raise ValueError(f"extrapolate: expected true/false, got {self.extrapolate!r}")

    @property
    def breakpoints(self):  # type: ignore[override]
        return tuple(TWO_PI * f for f in TBT3352_TABLE[self.component]["breaks"])

    @property
    def omega_range(self):  # type: ignore[override]
        return None if self.extrapolate else (TWO_PI * TBT3352_F_RANGE[0], TWO_PI * TBT3352_F_RANGE[1])

    def _evaluate(self, omega):
        f = omega / TWO_PI
        if not self.extrapolate:
            lo, hi = TBT3352_F_RANGE
            # a relative slack of 1e-9 lets the band edges 2π/200 and 2π/2 through after rounding
            if np.any(f < lo * (1 - 1e-9)) or np.any(f > hi * (1 + 1e-9)):
                raise ValueError(
                    f"omega: TB/T 3352-2014 covers wavelengths 2-200 m (Omega = {TWO_PI*lo:.5g}-"
                    f"{TWO_PI*hi:.5g} rad/m); got Omega in [{np.min(omega):.5g}, {np.max(omega):.5g}] "
                    "rad/m. Narrow the band or set extrapolate=True")
        table = TBT3352_TABLE[self.component]
        idx = np.searchsorted(np.asarray(table["breaks"]), f, side="right")
        a = np.array([s[0] for s in table["segments"]])[idx]
        k = np.array([s[1] for s in table["segments"]])[idx]
        return (a / f**k) * _MM2_TO_M2 / TWO_PI


def china_ballastless_spectra(*, extrapolate: bool = False) -> Dict[str, PSD]:
    """The four TB/T 3352-2014 PSDs: ``{component: ChinaBallastlessPsd}``."""
    return {c: ChinaBallastlessPsd(c, extrapolate) for c in COMPONENTS}


# --------------------------------------------------------------------------------------------
# Sato
# --------------------------------------------------------------------------------------------
#: Default Sato roughness coefficient (m²·(rad/m)²): the good-track end of the usual range
#: 4.15e-8 … 5.0e-7 (Sato 1977, as quoted by Zhai 2020).
SATO_A_DEFAULT = 4.15e-8


@dataclass(frozen=True)
class SatoPsd(PSD):
    """Sato's spectrum S(Ω) = A/Ω³ in m²/(rad/m), Ω in rad/m.

    :param A: roughness coefficient in m²·(rad/m)² (printed as "m·rad" in the sources), usually
        4.15e-8 (good track) … 5.0e-7; default :data:`SATO_A_DEFAULT`.
    """

    A: float = SATO_A_DEFAULT

    def __post_init__(self):
        if isinstance(self.A, bool) or not (math.isfinite(self.A) and self.A > 0):
            raise ValueError(f"A: expected a finite Sato coefficient > 0 (m^2 (rad/m)^2), got {self.A!r}")

    def _evaluate(self, omega):
        return self.A / omega**3


def sato_spectra(A: float = SATO_A_DEFAULT, components: Sequence[str] = ("vertical",)) -> Dict[str, PSD]:
    """Sato's PSD for the given components (default the vertical profile only)."""
    return {_check_component(c): SatoPsd(A) for c in components}


# --------------------------------------------------------------------------------------------
# User table
# --------------------------------------------------------------------------------------------
_FREQ_UNITS = ("1/m", "rad/m")
_LENGTH_UNITS = {"m": 1.0, "mm": 1.0e-3}


class TabulatedPsd(PSD):
    """A PSD given as a table of (frequency, S) rows, interpolated linearly in log S vs log frequency.

    :param table: array-like of shape (n, 2), n ≥ 2: column 0 the frequency, strictly increasing and
        > 0; column 1 the one-sided PSD, finite and > 0 (log-log interpolation needs S > 0).
    :param freq_unit: ``"1/m"`` (f in cycle/m, S in length²/(1/m)) or ``"rad/m"`` (Ω in rad/m,
        S in length²/(rad/m)). Required: a wrong guess is a silent factor 2π.
    :param units: the length unit of S, ``"m"`` (default) or ``"mm"``.
    :param outside: what to do for Ω outside the table: ``"raise"`` (default, ValueError) or
        ``"zero"`` (S = 0). The table is never extrapolated.
    :param field: the name used in error messages (e.g. ``"irregularity.vertical"``).
    """

    def __init__(self, table, *, freq_unit: str, units: str = "m", outside: str = "raise",
                 field: str = "table"):
        self.field = field
        if freq_unit not in _FREQ_UNITS:
            raise ValueError(f"{field}: freq_unit must be '1/m' or 'rad/m', got {freq_unit!r}")
        if units not in _LENGTH_UNITS:
            raise ValueError(f"{field}: units must be 'm' or 'mm', got {units!r}")
        if outside not in ("raise", "zero"):
            raise ValueError(f"{field}: outside must be 'raise' or 'zero', got {outside!r}")
        try:
            arr = np.array(table, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"{field}: expected rows [frequency, PSD] of numbers, got {table!r:.80}") from None
        if arr.ndim != 2 or arr.shape[1] != 2:
            raise ValueError(f"{field}: expected rows of 2 columns [frequency, PSD], got shape {arr.shape}")
        if arr.shape[0] < 2:
            raise ValueError(f"{field}: expected at least 2 rows [frequency, PSD], got {arr.shape[0]}")
        freq, s = arr[:, 0], arr[:, 1]
        bad = np.flatnonzero(~np.isfinite(freq) | (freq <= 0))
        if bad.size:
            raise ValueError(f"{field}: frequency must be finite and > 0; row {bad[0]} has {freq[bad[0]]!r}")
        bad = np.flatnonzero(np.diff(freq) <= 0)
        if bad.size:
            raise ValueError(f"{field}: frequency must be strictly increasing; rows {bad[0]} and "
                             f"{bad[0] + 1} have {freq[bad[0]]!r}, {freq[bad[0] + 1]!r}")
        bad = np.flatnonzero(~np.isfinite(s) | (s <= 0))
        if bad.size:
            raise ValueError(f"{field}: PSD must be finite and > 0 (log-log interpolation); row {bad[0]} "
                             f"has {s[bad[0]]!r}")
        scale = _LENGTH_UNITS[units] ** 2
        if freq_unit == "1/m":
            self.omega_nodes = omega_from_frequency(freq)
            self.s_nodes = psd_per_rad_from_per_cycle(s) * scale
        else:
            self.omega_nodes = freq.copy()
            self.s_nodes = s * scale
        self.outside = outside
        self.breakpoints = tuple(self.omega_nodes[1:-1])
        self.omega_range = (float(self.omega_nodes[0]), float(self.omega_nodes[-1]))
        self._log_w = np.log(self.omega_nodes)
        self._log_s = np.log(self.s_nodes)

    def _evaluate(self, omega):
        lo, hi = self.omega_range
        # a relative slack of 1e-12 absorbs the rounding of 2π f at the table's end rows
        inside = (omega >= lo * (1 - 1e-12)) & (omega <= hi * (1 + 1e-12))
        if self.outside == "raise" and not np.all(inside):
            raise ValueError(
                f"{self.field}: Omega in [{np.min(omega):.6g}, {np.max(omega):.6g}] rad/m is outside the "
                f"table's range [{lo:.6g}, {hi:.6g}] rad/m; extend the table, narrow the band, or "
                "use outside='zero'")
        out = np.exp(np.interp(np.log(omega), self._log_w, self._log_s))
        return np.where(inside, out, 0.0)

    def __repr__(self) -> str:
        return (f"TabulatedPsd({self.field}: {self.omega_nodes.size} rows, Omega "
                f"{self.omega_range[0]:.4g}-{self.omega_range[1]:.4g} rad/m, outside={self.outside!r})")
