"""Moving-force analysis of a beam: a train of constant axle loads crossing a simply supported or
continuous beam (the moving-force model of EN 1991-2 §6.4 and of the HSLM trains).

The whole time loop runs in C++ (Newmark, GIL released); results come back as numpy arrays.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np

from . import _core

__all__ = ["MovingLoadResult", "run", "train_axles", "fryba_midspan", "rayleigh"]


@dataclasses.dataclass(frozen=True)
class MovingLoadResult:
    """Histories of a moving-load run.

    Attributes:
        time: (nt,) s, from 0 (train at ``x_start``) in steps of dt.
        deflection: (nt, nx) m, positive downward, at ``record_x``.
        acceleration: (nt, nx) m/s², positive downward, at ``record_x``.
        record_x: (nx,) m, the recording points along the beam.
        dofs: number of free DOFs of the beam model.
        steps: number of Newmark steps taken.
        wall_s: wall time of the C++ step loop (s).
    """

    time: np.ndarray
    deflection: np.ndarray
    acceleration: np.ndarray
    record_x: np.ndarray
    dofs: int
    steps: int
    wall_s: float


def rayleigh(f1_hz: float, f2_hz: float, xi1: float, xi2: float | None = None) -> tuple[float, float]:
    """Rayleigh coefficients (alpha in 1/s, beta in s) giving ratios xi1, xi2 at f1 < f2 (Hz), Eq. (18)."""
    r = _core.rayleigh_from_frequencies(f1_hz, f2_hz, xi1, xi1 if xi2 is None else xi2)
    return r.alpha, r.beta


def train_axles(n_cars: int, *, car_length_m: float = 22.5, bogie_spacing_m: float = 15.6,
                wheelbase_m: float = 2.5, axle_load_n: float = 132e3) -> tuple[np.ndarray, np.ndarray]:
    """Axle offsets (m, behind the first axle) and loads (N) of a train of identical 4-axle cars.

    Defaults: the Beijing Metro Line 5 B-type car of the paper (22.5 m, 2s = 15.6 m, 2d = 2.5 m,
    132 kN per axle).
    """
    if int(n_cars) != n_cars or n_cars < 1:
        raise ValueError(f"n_cars: must be a positive integer, got {n_cars!r}")
    for name, v in (("car_length_m", car_length_m), ("bogie_spacing_m", bogie_spacing_m),
                    ("wheelbase_m", wheelbase_m), ("axle_load_n", axle_load_n)):
        if not (v > 0 and math.isfinite(v)):
            raise ValueError(f"{name}: must be a finite number > 0, got {v!r}")
    if bogie_spacing_m + wheelbase_m > car_length_m:
        raise ValueError("bogie_spacing_m: bogie spacing plus wheelbase must fit in car_length_m")
    s, d = bogie_spacing_m, wheelbase_m
    car = np.array([0.0, d, s, s + d])
    offsets = np.concatenate([car + i * car_length_m for i in range(int(n_cars))])
    return offsets, np.full(offsets.size, float(axle_load_n))


def run(*, spans_m: Sequence[float], EI_nm2: float, mass_kg_per_m: float,
        axle_offsets_m: Sequence[float], axle_loads_n: Sequence[float], speed_m_s: float,
        element_length_m: float = 0.5, lumped_mass: bool = False, x_start_m: float = 0.0,
        rayleigh_alpha: float = 0.0, rayleigh_beta: float = 0.0, dt_s: float = 1e-3,
        t_end_s: float | None = None, record_x_m: Sequence[float] | None = None,
        gamma: float = 0.5, beta: float = 0.25) -> MovingLoadResult:
    """Runs constant axle forces across a continuous beam on rigid point supports.

    Args:
        spans_m: span lengths (m); supports at both ends of every span.
        EI_nm2: bending stiffness (N·m²). mass_kg_per_m: mass per length (kg/m).
        axle_offsets_m: distance of every axle behind the first (m). axle_loads_n: loads (N, downward).
        speed_m_s: train speed (m/s). x_start_m: first axle's position at t = 0 (m).
        rayleigh_alpha, rayleigh_beta: C = alpha·M + beta·K (1/s, s).
        dt_s: Newmark step (s). t_end_s: end time (s); default until the last axle has left.
        record_x_m: recording points (m); default every mid-span.
        gamma, beta: Newmark parameters; 1/2 and 1/4 = constant average acceleration.
    """
    spans = [float(s) for s in spans_m]
    if record_x_m is None:
        edges = np.concatenate([[0.0], np.cumsum(spans)])
        record_x_m = 0.5 * (edges[:-1] + edges[1:])
    opts = _core.NewmarkOptions()
    opts.dt, opts.gamma, opts.beta = float(dt_s), float(gamma), float(beta)
    kind = _core.MassKind.lumped if lumped_mass else _core.MassKind.consistent
    rec = _core.run_moving_load(spans, float(EI_nm2), float(mass_kg_per_m), float(element_length_m), kind,
                                [float(v) for v in axle_offsets_m], [float(v) for v in axle_loads_n],
                                float(speed_m_s), float(x_start_m), float(rayleigh_alpha),
                                float(rayleigh_beta), opts, -1.0 if t_end_s is None else float(t_end_s),
                                [float(v) for v in record_x_m])
    return MovingLoadResult(time=np.asarray(rec.times), deflection=np.asarray(rec.deflection),
                            acceleration=np.asarray(rec.acceleration),
                            record_x=np.asarray(record_x_m, dtype=float), dofs=rec.dofs,
                            steps=rec.steps, wall_s=rec.wall_seconds)


def fryba_midspan(*, span_m: float, EI_nm2: float, mass_kg_per_m: float, axle_offsets_m: Sequence[float],
                  axle_loads_n: Sequence[float], speed_m_s: float, times_s: Sequence[float],
                  x_m: float | None = None, x_start_m: float = 0.0, rayleigh_alpha: float = 0.0,
                  rayleigh_beta: float = 0.0, modes: int = 100) -> tuple[np.ndarray, np.ndarray]:
    """Frýba's modal series (Frýba 1999, §1) for forces crossing a simply supported beam.

    Returns (deflection in m, acceleration in m/s²), both positive downward, at ``x_m`` (default
    mid-span) for each time in ``times_s``. Modal damping ξ_n = alpha/(2ω_n) + beta·ω_n/2.
    """
    x = span_m / 2 if x_m is None else x_m
    d, a = _core.fryba_moving_forces(float(span_m), float(EI_nm2), float(mass_kg_per_m),
                                     float(rayleigh_alpha), float(rayleigh_beta), int(modes),
                                     [float(v) for v in axle_loads_n], [float(v) for v in axle_offsets_m],
                                     float(speed_m_s), float(x_start_m), float(x),
                                     [float(t) for t in times_s])
    return np.asarray(d), np.asarray(a)
