"""The coupled train–track–bridge run of a case file, its outputs, and the speed sweep.

A case file (JSON, SI) has the sections ``bridge``, ``tracks`` (named track definitions, e.g.
``ladder`` and ``slab``), ``track`` (the name used by default), ``vehicle``, ``train``,
``irregularity`` and ``run``; any section may instead be ``{"file": "other.json"}``, a path relative
to the case file. See examples/paper_ladder.json and docs/case_file.md.

Command line::

    tblad run CASE [--speed KMH] [--track ladder|slab] [--out DIR] [--overwrite] [--contact corresponding|hertz-creep]
    tblad sweep CASE --speeds 40:100:10 [--seeds N] [--workers N | --scheduler ADDRESS] [--quiet] [--out DIR]

A run's folder (results.nc, summary.csv, summary.json, figures) is written whole; docs/outputs.md.
"""
from __future__ import annotations

import argparse
import copy
import dataclasses
import json
import logging
import math
import time
from pathlib import Path
from typing import Any, Callable, Dict, Mapping, Optional, Sequence

import numpy as np

from . import _core, _lazy, model_cache

__all__ = ["load_case", "CaseModel", "build_case", "RunResult", "run_case", "run_sweep",
           "acceleration_level_db", "main_run", "main_sweep"]

A0_DB = 1e-6  # reference acceleration of the levels (m/s²)
EVALUATION_MARGIN_M = 15.0  # vehicle maxima: wheels within this distance of the bridge (m)
# The chosen level (deck_level_db, sleeper_level_db): unweighted, band-limited to the 1/3-octave
# bands 1 … 200 Hz, maximum over 1 s segments — the reading of the paper's "maximum acceleration
# level" that covers the band where an isolating track acts (docs/levels.md).
LEVEL_BAND_HZ = (1.0, 200.0)

_SECTIONS = ("bridge", "tracks", "track", "vehicle", "train", "irregularity", "run")
#: The most time steps a run may take unless ``run.max_steps`` says otherwise: 130 times the 6-car
#: passage at 40 km/h and dt = 0.5 ms (38 448 steps), about 1.5 h at the case study's ~1 ms per step.
DEFAULT_MAX_STEPS = 5_000_000
# Newmark's γ of a run with the `corresponding` constraint unless run.newmark_gamma says otherwise
# (the core's kConstraintNewmarkGamma, which the benchmark uses too)
DEFAULT_GAMMA_CONSTRAINT = _core.CONSTRAINT_NEWMARK_GAMMA
# levels reported for these probes (vertical acceleration at the side span's and the middle span's
# mid-span): deck at the track, and the sleeper (ladder beam; the slab track has none)
_LEVEL_PROBES = ("deck.vertical", "sleeper.vertical")

log = logging.getLogger("tblad")
#: imported on a second thread during every run's time loop (run_case): the postprocessing's filters
_POST_RUN_MODULES = ("scipy.signal",)
#: and, for a run whose results are written (``tblad run``), the netCDF writers
_WRITER_MODULES = ("xarray", "h5netcdf")


# ----------------------------------------------------------------------------- case files
def _merge(base: Mapping[str, Any], over: Mapping[str, Any]) -> Dict[str, Any]:
    """``base`` with ``over`` laid on top, nested objects merged key by key."""
    out = dict(base)
    for k, v in over.items():
        out[k] = _merge(out[k], v) if isinstance(v, Mapping) and isinstance(out.get(k), Mapping) else v
    return out


def _resolve(section: Any, base: Path, where: str) -> Any:
    """A section given as ``{"file": "other.json"}`` (a path relative to the case file) is read from
    that file; any other keys beside ``file`` are laid on top of what it holds (nested objects
    merged), e.g. ``{"file": "bridge_3x27.json", "modes": {"max_frequency_hz": 250}}``. A bridge
    with a ``model`` is no reference: ``{"model": "modes", "file": "modes.csv"}`` names its mode-set
    file (relative to the case file, read by build_case)."""
    if isinstance(section, Mapping) and "file" in section and "model" not in section:
        if not isinstance(section["file"], str) or not section["file"]:
            raise ValueError(f"{where}.file: must be a path (a non-empty string), got {section['file']!r}")
        over = {k: v for k, v in section.items() if k != "file"}
        p = (base / section["file"]).resolve()
        if not p.is_file():
            raise FileNotFoundError(f"{where}.file: no such file {p}")
        with open(p) as f:
            try:
                data = json.load(f)
            except json.JSONDecodeError as e:
                raise ValueError(f"{where}.file: {p} is not valid JSON: {e}") from None
        # a file may hold the section itself or the section under its name (beside comments and
        # the "$schema" an editor reads)
        key = where.split(".")[-1]
        if isinstance(data, Mapping) and [k for k in data if not str(k).startswith("_") and k != "$schema"] == [key]:
            data = data[key]
        if over:
            if not isinstance(data, Mapping):
                raise ValueError(f"{where}.file: {p} does not hold an object the other keys could be laid on")
            data = _merge(data, over)
        return data
    return section


def load_case(path_or_dict: Any) -> Dict[str, Any]:
    """Reads a case (path or dict), resolving ``{"file": ...}`` sections (and a track's own
    ``irregularity``), and validates it against the case file's schema (:class:`tblad.schema.Case`);
    adds ``_base_dir``. The case is returned as written (with its comments), the sections merged.

    :raises ValueError: one line naming the first bad field (``train.cars``,
        ``tracks.ladder.fastener.vertical.k_n_per_m``) and what is allowed.
    """
    if isinstance(path_or_dict, Mapping):
        case = copy.deepcopy(dict(path_or_dict))
        case.pop("_loaded", None)
        base = Path(case.get("_base_dir", "."))
    else:
        p = Path(path_or_dict)
        if not p.is_file():
            raise FileNotFoundError(f"case: no such file {p}")
        try:
            case = json.loads(p.read_text())
        except json.JSONDecodeError as e:
            raise ValueError(f"case: {p} is not valid JSON: {e}") from None
        base = p.resolve().parent
    if not isinstance(case, Mapping):
        raise ValueError(f"case: the top level must be a JSON object with the sections {sorted(_SECTIONS)}, "
                         f"got {type(case).__name__}")
    for key in ("bridge", "vehicle", "irregularity"):
        if key in case:
            case[key] = _resolve(case[key], base, key)
    if isinstance(case.get("tracks"), Mapping):
        tracks = {}
        for name, t in case["tracks"].items():
            t = _resolve(t, base, "track")
            if isinstance(t, Mapping) and "irregularity" in t:
                t = dict(t, irregularity=_resolve(t["irregularity"], base, f"tracks.{name}.irregularity"))
            tracks[name] = t
        case["tracks"] = tracks
    _validated(case)
    case["_base_dir"] = str(base)
    case["_loaded"] = True
    return case


def _validated(case: Mapping[str, Any]) -> Dict[str, Any]:
    """The case checked against the schema: normalised sections (comments dropped, the keys given)."""
    from . import schema
    return schema.validate("case", {k: v for k, v in case.items() if k not in ("_base_dir", "_loaded")})


@dataclasses.dataclass
class CaseModel:
    """The assembled parts of one run (C++ objects) and the options."""

    bridge: Any
    track: Any
    train: Any
    irregularity: Any
    options: Any
    track_type: str
    speed_kmh: float
    n_cars: int
    train_length_m: float
    assembly_s: float


def _steps_or_refuse(travel_m: float, speed_kmh: float, dt: float, max_steps: int) -> int:
    """The steps of a run over ``travel_m`` (m) at ``speed_kmh`` with ``dt`` (s); a ValueError
    naming the fields that drive it when they are more than ``max_steps``."""
    steps = math.ceil(travel_m / (speed_kmh / 3.6 * dt) - 1e-9)
    if steps > max_steps:
        raise ValueError(
            f"run.dt_s: the run would take {steps:,} steps ({travel_m:.1f} m at {speed_kmh:g} km/h with "
            f"dt {dt:g} s; the distance from run.start_gap_m, the track's spans, run.end_gap_m and the "
            f"train's length), more than run.max_steps = {max_steps:,}: choose a larger run.dt_s, a "
            f"higher speed, smaller gaps, or raise run.max_steps")
    return steps


def _deck_length_hint(case: Mapping[str, Any], track_type: str) -> Optional[float]:
    """The deck's length (m) from a validated case's numbers (the track's or the frame bridge's
    spans), or None when only a built model knows it (a bridge given as a mode set)."""
    for spans in (case["tracks"][track_type].get("spans_m"), case["bridge"].get("spans_m")):
        if spans:
            return float(sum(spans))
    return None


def _check_steps(case: Mapping[str, Any], run: Mapping[str, Any], speed: float, dt: float,
                 n_cars: Optional[int], deck_m: Optional[float]) -> None:
    """The step count's first estimate from a validated case, before any allocation (see build_case)."""
    if deck_m is None:
        return
    cars = n_cars if n_cars is not None else case["train"].get("cars", 6)
    gaps = float(run.get("start_gap_m", 1.0)) + float(run.get("end_gap_m", 1.0))
    length = float(cars) * float(case["train"].get("car_length_m", 22.5))
    _steps_or_refuse(deck_m + gaps + length, speed, dt, int(run.get("max_steps", DEFAULT_MAX_STEPS)))


def build_case(case: Mapping[str, Any], *, track_type: Optional[str] = None,
               speed_kmh: Optional[float] = None, contact: Optional[str] = None,
               dt_s: Optional[float] = None, n_cars: Optional[int] = None,
               approach_m: Optional[float] = None, modes: Optional[int] = None) -> CaseModel:
    """Builds the bridge, track, train, irregularity and options of a loaded case."""
    from . import bridge as bridge_mod
    from . import track as track_mod
    from . import vehicle as vehicle_mod

    t0 = time.perf_counter()
    # the case as given, checked again (it may have been changed since load_case): the readers
    # below take the validated sections and check only what needs computation
    raw = case
    case = _validated(raw)
    base_dir = raw.get("_base_dir")
    run = case["run"]
    track_type = track_type or case["track"]
    if track_type not in case["tracks"]:
        raise ValueError(f"track: {track_type!r} is not one of {sorted(case['tracks'])}")
    speed = float(speed_kmh) if speed_kmh is not None else float(run.get("speed_kmh", 80.0))
    if not (speed > 0 and math.isfinite(speed)):
        raise ValueError(f"speed_kmh: must be a finite number > 0, got {speed!r}")
    dt = float(dt_s) if dt_s is not None else float(run.get("dt_s", 1e-3))
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError(f"dt_s: must be a finite number > 0 (s), got {dt_s!r}")
    if n_cars is not None and (isinstance(n_cars, bool) or not isinstance(n_cars, (int, np.integer)) or n_cars < 1):
        # an integer, not coerced: 2.7, True or "1" are errors, not 2, 1 or 1
        raise ValueError(f"n_cars: must be an integer >= 1, got {n_cars!r}")
    # the work is known before anything is allocated: a first estimate of the steps from the
    # case's numbers alone (the deck's length from its spans), before the bridge's modes are solved;
    # the exact count, from the built track, is checked again below
    _check_steps(case, run, speed, dt, n_cars, _deck_length_hint(case, track_type))
    bdef = copy.deepcopy(case["bridge"])
    if modes is not None:
        bdef["modes"] = {"count": int(modes)}
    # the bridge and the track model are the same for every run of a study: built once per process
    # while a study's cache is active (tblad.model_cache), else here
    bkey = model_cache.key_of("bridge", bdef, raw.get("_base_dir"))
    bridge = model_cache.get("bridge", bkey, lambda: bridge_mod._build_validated(bdef, Path(base_dir or "."), "dict").modal)
    tdef = copy.deepcopy(case["tracks"][track_type])
    # a track may carry its own irregularity (measured on it); the case-wide one is the default
    irr_def = tdef.pop("irregularity", None)
    if irr_def is None:
        irr_def = case["irregularity"]
    if approach_m is not None:
        tdef["approach_m"] = float(approach_m)
    if "gravity_m_per_s2" in tdef:
        raise ValueError(f"tracks.{track_type}.gravity_m_per_s2: gravity is set once for the whole run, by "
                         f"run.gravity_m_per_s2 (m/s², > 0, default 9.81); remove it from the track")
    where = f"tracks.{track_type}"
    track = model_cache.get("track", model_cache.key_of("track", bkey, tdef, track_type),
                            lambda: track_mod.build_track(
                                (track_mod._deck_spec if tdef["type"] == "deck" else track_mod._spec)(tdef, where),
                                bridge, where=where))
    tr = case["train"]
    cars = int(n_cars) if n_cars is not None else int(tr.get("cars", 6))
    car_length = float(tr.get("car_length_m", 22.5))
    train_length = cars * car_length

    opts = _core.CoupledOptions()
    opts.speed = speed / 3.6
    opts.dt = dt
    # the front wheelset starts start_gap_m before the bridge (the whole train before it) and the run
    # ends when the last wheelset is end_gap_m past it
    opts.x_front_start = track.bridge_begin - float(run.get("start_gap_m", 1.0))
    opts.x_last_end = track.bridge_end + float(run.get("end_gap_m", 1.0))
    # the work is known before the run allocates: the steps from the distance the train travels
    max_steps = int(run.get("max_steps", DEFAULT_MAX_STEPS))
    travel_m = (opts.x_last_end - opts.x_front_start) + train_length
    steps = _steps_or_refuse(travel_m, speed, dt, max_steps)
    car = _core.assemble_vehicle(vehicle_mod._spec(case["vehicle"]))
    train = vehicle_mod.build_train(car, cars, car_length_m=car_length, car_length_field="train.car_length_m")
    model = (contact or run.get("contact", "corresponding")).replace("-", "_")
    if model not in ("corresponding", "hertz_creep"):  # the contact argument (the case's is validated)
        raise ValueError(f"contact: must be 'corresponding' or 'hertz-creep', got {contact!r}")
    opts.contact = getattr(_core.ContactModel, model)
    if model == "hertz_creep" and "hertz" in run:
        from .schema import HertzCreep
        for k, v in run["hertz"].items():
            setattr(opts.hertz, HertzCreep.CORE[k], v)
        try:
            opts.hertz.validate()
        except ValueError as e:  # the core names its parameter: put it at its place in the case
            name, _, why = str(e).partition(":")
            key = {c: j for j, c in HertzCreep.CORE.items()}.get(name.strip(), name.strip())
            raise ValueError(f"run.hertz.{key}:{why}") from None
    if run.get("contact_geometry") is not None:  # wheel/rail profiles instead of the cone
        from .contact_geometry import apply_case_geometry
        apply_case_geometry(run["contact_geometry"], model, train, opts)
    opts.force_tolerance = float(run.get("force_tolerance_n", 0.1))
    opts.gap_tolerance = float(run.get("gap_tolerance_m", 1e-11))
    opts.flexibility_window = float(run.get("flexibility_window_m", 10.0))
    opts.max_iterations = int(run.get("max_iterations", 50))
    opts.substep_levels = int(run.get("substep_levels", 2))
    # gravity loads the train and the track: zero or negative is not a physical run (Q/P, ΔP/P
    # divide by the static wheel loads); the schema requires > 0
    opts.gravity = float(run.get("gravity_m_per_s2", 9.81))
    opts.record_every = int(run.get("record_every", 1))
    if opts.record_every > steps:
        raise ValueError(f"run.record_every: {opts.record_every} is beyond the run's {steps} steps; "
                         f"allowed: 1 .. {steps}")
    # the levels' bands must be resolved by the recorded sampling rate (tblad.levels refuses a band
    # edge at or above 0.45·fs): check before the run, not after it
    from .levels import NYQUIST_FRACTION as nyq
    edge_hz = LEVEL_BAND_HZ[1] * 10 ** 0.05
    fs = 1.0 / (dt * opts.record_every)
    if edge_hz >= nyq * fs:
        raise ValueError(f"run.dt_s: the levels' 1/3-octave bands reach {edge_hz:.0f} Hz (the "
                         f"{LEVEL_BAND_HZ[1]:g} Hz band), which needs a recorded sampling rate above "
                         f"{edge_hz / nyq:.0f} Hz: dt_s × record_every < {nyq / edge_hz * 1e3:.2f} ms, "
                         f"got {dt * opts.record_every * 1e3:g} ms")
    # Newmark's γ with β = (γ + ½)²/4. The rigid `corresponding` contact needs a little numerical
    # dissipation: with γ = ½ the trapezoidal rule leaves the constrained wheel–rail system's
    # highest modes undamped, and the moving constraint pumps a ringing at half the sampling rate
    # (rail accelerations of ~500 Hz growing over a passage; a 24-car train at dt = 1 ms diverges).
    # γ = 0.51 damps it (numerical damping ratio ≈ (γ − ½)·ω·dt/2, 1.5e-4 at the bridge's first
    # mode at dt = 1 ms) and keeps every summary number within 1 % of γ = ½ at dt = 0.25 ms
    # (docs/validation.md §6b). The force law's backward-difference rates damp that mode already.
    gamma = float(run.get("newmark_gamma", DEFAULT_GAMMA_CONSTRAINT if model == "corresponding" else 0.5))
    opts.gamma, opts.beta = gamma, (gamma + 0.5) ** 2 / 4.0
    opts.stop_on_nonconvergence = run.get("on_nonconvergence", "stop") == "stop"
    opts.contact_rate_backward = run.get("contact_rate", "backward") == "backward"

    # irregularity over the whole path of the wheels (with a margin for interpolation)
    x_from = opts.x_front_start - train_length - 5.0
    x_to = opts.x_last_end + train_length + 5.0
    from .irregularity import definition as irr_def_mod
    where_irr = f"tracks.{track_type}.irregularity" if "irregularity" in case["tracks"][track_type] else "irregularity"
    prof = irr_def_mod.profiles_from_spec(irr_def_mod._spec(irr_def, base_dir=base_dir, where=where_irr),
                                          (x_from, x_to))
    irr = _core.RailIrregularity()
    x, rails = prof.to_arrays()
    if x.size >= 2:
        irr.x0 = float(x[0])
        irr.dx = float(x[1] - x[0])
        irr.z_left, irr.z_right, irr.y_left, irr.y_right = (np.ascontiguousarray(r) for r in rails)
    return CaseModel(bridge=bridge, track=track, train=train, irregularity=irr, options=opts,
                     track_type=track_type, speed_kmh=speed, n_cars=cars, train_length_m=train_length,
                     assembly_s=time.perf_counter() - t0)


# ----------------------------------------------------------------------------- results
def acceleration_level_db(a: np.ndarray, dt: float, f_lo: float = LEVEL_BAND_HZ[0],
                          f_hi: float = LEVEL_BAND_HZ[1]) -> float:
    """The case study's chosen acceleration level (dB re 1e-6 m/s²) of a (nt,) history sampled
    every dt (s): the unweighted band-limited level over the 1/3-octave bands f_lo … f_hi (Hz; the
    lower edge of the f_lo band to the upper edge of the f_hi band), the maximum over consecutive
    1 s segments (tblad.levels.overall_level)."""
    from . import levels as levels_mod
    nominal, exact = levels_mod.third_octave_centres(f_lo, f_hi)
    lo, hi = float(exact[0]) * 10 ** -0.05, float(exact[-1]) * 10 ** 0.05
    return float(levels_mod.overall_level(np.asarray(a, float), 1.0 / dt, lo, hi, segment_s=1.0).max_db)


@dataclasses.dataclass
class RunResult:
    """Named channels of one run (numpy arrays with units) and its summary.

    ``channels[name] = (array, unit, description)``; time-like arrays have shape (nt,), per-wheel
    arrays (nt, n_wheels) with wheel index (car·4 + wheelset)·2 + side (side 0 = left). The
    labelled form, :meth:`to_dataset` (an xarray Dataset with ``time``, ``car`` and ``wheel``
    dimensions, the wheel labelled by ``wheel_car``, ``wheelset`` and ``side``), is what
    :meth:`save` writes as results.nc (tblad.results_io).
    """

    channels: Dict[str, tuple]
    summary: Dict[str, Any]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.channels[name][0]

    def to_dataset(self):
        """The channels as an ``xarray.Dataset``: every variable with ``units`` and a
        ``description`` stating its sign, the provenance as global attributes."""
        from . import results_io
        return results_io.to_dataset(self.channels, self.summary)

    def save(self, out_dir: Path, *, overwrite: bool = False, compress: bool = False,
             also: Sequence[Callable[[Path], Any]] = ()) -> Path:
        """Writes the run folder ``out_dir`` whole: results.nc (every channel, labelled, netCDF4),
        summary.csv (the scalar summary numbers, one row) and, last, summary.json (with
        ``"complete": true``), all into a temporary sibling folder renamed into place when done.

        :param overwrite: replace an existing result folder (else an existing one is an error).
        :param compress: zlib level 1 in results.nc (off: writing stays fast).
        :param also: more writers, each called with the temporary folder (figures).
        :returns: the folder.
        """
        from . import output, results_io

        def write(tmp: Path) -> None:
            for w in also:
                w(tmp)
            results_io.write_run_folder(self.channels, self.summary, tmp, compress=compress)

        return output.replace_folder(Path(out_dir) if str(out_dir) else out_dir, write, overwrite=overwrite)


def _postprocess(cm: CaseModel, r: Any, wall_s: float) -> RunResult:
    names = list(r.probe_names)
    disp = np.asarray(r.probe_disp)
    acc = np.asarray(r.probe_acc)
    t = np.asarray(r.time)
    dt = float(cm.options.dt) * cm.options.record_every
    ch: Dict[str, tuple] = {"time": (t, "s", "time from the start (front wheelset before the bridge)")}

    def probe(name):
        return names.index(name) if name in names else None

    spans = sorted({int(n.rsplit("span", 1)[1]) for n in names if n.startswith("girder.vertical.span")})
    summary: Dict[str, Any] = {"speed_kmh": cm.speed_kmh, "track": cm.track_type}
    for i in spans:
        k = probe(f"girder.vertical.span{i}")
        d = -(disp[:, k] - disp[0, k])
        ch[f"span{i}_mid_deflection"] = (d, "m", f"mid-span deflection of span {i} at the girder's "
                                         "shear centre, positive down, from the state before the train")
        summary[f"span{i}_mid_deflection_max_mm"] = float(d.max() * 1e3)
    for kind in ("deck", "sleeper", "rail"):
        for direction in ("vertical", "lateral"):
            for i in spans:
                for nm in (f"{kind}.{direction}.span{i}", f"{kind}.{direction}.left.span{i}"):
                    k = probe(nm)
                    if k is not None:
                        ch[nm.replace(".", "_") + "_acc"] = (acc[:, k], "m/s^2", f"acceleration of {nm}")
    side = spans[0] if spans else 1

    def amax(name):
        return float(np.abs(ch[name][0]).max()) if name in ch else None

    summary["deck_acc_vertical_max_ms2"] = amax(f"deck_vertical_span{side}_acc")
    summary["deck_acc_lateral_max_ms2"] = amax(f"deck_lateral_span{side}_acc")
    summary["sleeper_acc_vertical_max_ms2"] = amax(f"sleeper_vertical_span{side}_acc")
    summary["sleeper_acc_lateral_max_ms2"] = amax(f"sleeper_lateral_span{side}_acc")
    az = np.asarray(r.carbody_acc_z)
    ay = np.asarray(r.carbody_acc_y)
    ch["carbody_acc_vertical"] = (az, "m/s^2", "car-body vertical acceleration at the CG, (nt, cars)")
    ch["carbody_acc_lateral"] = (ay, "m/s^2", "car-body lateral acceleration at the CG, (nt, cars)")
    P = np.asarray(r.wheel_P)
    Q = np.asarray(r.wheel_Q)
    P0 = np.asarray(r.static_P)
    from . import evaluation as ev  # the one place where Q/P and ΔP/P are defined
    off = ev.offload_factor(P, P0)
    qp = ev.derailment_quotient(P, Q)
    ch["wheel_P"] = (P, "N", "vertical wheel–rail force per wheel, (nt, wheels)")
    ch["wheel_Q"] = (Q, "N", "lateral wheel–rail force on each wheel (+ left), (nt, wheels)")
    ch["offload_factor"] = (off, "-", "ΔP/P = (P_static − P)/P_static per wheel")
    ch["derailment_factor"] = (qp, "-", "Q/P per wheel (NaN while the wheel is unloaded: no contact)")
    ch["wheelset_x"] = (np.asarray(r.wheel_x), "m", "wheelset positions, (nt, wheelsets)")
    ch["static_P"] = (P0, "N", "static wheel loads, (wheels)")
    # The vehicle maxima are taken while the wheels (for the car body: all of a car's wheels) are
    # within EVALUATION_MARGIN_M of the bridge (at most half the approach): where a wheel passes
    # from the continued (statically condensed, massless) rail onto the modelled one, 'approach'
    # metres before the bridge, the change of the rail's inertia rings the wheelset for ~0.1 s;
    # that transient is the model's boundary, not the track's. A fixed margin keeps the maxima
    # comparable when the approach changes.
    xs = np.repeat(np.asarray(r.wheel_x), 2, axis=1)
    margin = min(EVALUATION_MARGIN_M, 0.5 * (cm.track.bridge_begin - cm.track.x_begin))
    zone = (xs >= cm.track.bridge_begin - margin) & (xs <= cm.track.bridge_end + margin)
    ch["safety_zone"] = (zone, "-", "True where the wheel is within the evaluation margin of the bridge")
    off_z = np.where(zone, off, -np.inf)
    qp_z = np.where(zone & np.isfinite(qp), qp, -np.inf)
    summary["safety_zone_m"] = [float(cm.track.bridge_begin - margin), float(cm.track.bridge_end + margin)]
    summary["offload_factor_max"] = float(off_z.max())
    summary["derailment_factor_max"] = float(qp_z.max()) if np.isfinite(qp_z.max()) else None
    summary["offload_factor_max_whole_run"] = float(off.max())
    # car-body maxima over the times when all of a car's wheelsets are in the same zone
    wx = np.asarray(r.wheel_x)
    per = wx.shape[1] // max(cm.n_cars, 1)
    car_zone = np.stack([((wx[:, per * c:per * (c + 1)] >= cm.track.bridge_begin - margin) &
                          (wx[:, per * c:per * (c + 1)] <= cm.track.bridge_end + margin)).all(axis=1)
                         for c in range(cm.n_cars)], axis=1)
    summary["carbody_acc_vertical_max_ms2"] = float(np.where(car_zone, np.abs(az), 0.0).max())
    summary["carbody_acc_lateral_max_ms2"] = float(np.where(car_zone, np.abs(ay), 0.0).max())
    summary["carbody_acc_vertical_max_whole_run_ms2"] = float(np.abs(az).max())
    wheels_per_car = P.shape[1] // max(cm.n_cars, 1)
    summary["offload_factor_max_per_car"] = [v for v, _ in ev.per_car_max(off_z, wheels_per_car)]
    summary["derailment_factor_max_per_car"] = [v for v, _ in ev.per_car_max(qp_z, wheels_per_car)]
    summary["static_wheel_load_kn"] = float(P0.mean() / 1e3)
    # contact losses inside the evaluation zone count; those at the modelled track's ends (where a
    # wheel passes to or from the massless continued rail) are reported apart as model-boundary events
    lo, hi = cm.track.bridge_begin - margin, cm.track.bridge_end + margin
    events = [dict(t_start_s=e.t_start, t_end_s=e.t_end, x_m=e.x, x_end_m=e.x_end, car=e.vehicle,
                   wheelset=e.wheelset, side="left" if e.side == 0 else "right") for e in r.contact_losses]
    inside = [e for e in events if lo <= e["x_m"] <= hi]
    summary["contact_losses"] = len(inside)
    summary["contact_loss_events"] = inside[:50]
    summary["contact_losses_at_track_ends"] = len(events) - len(inside)
    # every level definition (tblad.levels) for the deck and sleeper probes, over the time the
    # train is on the bridge or within the evaluation margin of it
    from . import levels as levels_mod
    t_on = _time_near_bridge(t, np.asarray(r.wheel_x), lo, hi)
    summary["levels"] = {}
    for base in _LEVEL_PROBES:
        for i in spans:
            nm = f"{base}.span{i}"
            key = nm.replace(".", "_") + "_acc"
            if key in ch:
                summary["levels"][nm] = levels_mod.levels_summary(ch[key][0][t_on], 1.0 / dt,
                                                                  f_lo=LEVEL_BAND_HZ[0], f_hi=LEVEL_BAND_HZ[1])
    summary["levels_window_s"] = [float(t[t_on][0]), float(t[t_on][-1])] if t_on.any() else None
    for probe, key in ((f"deck.vertical.span{side}", "deck_level_db"),
                       (f"sleeper.vertical.span{side}", "sleeper_level_db")):
        summary[key] = summary["levels"][probe]["overall_max_1s_db"] if probe in summary["levels"] else None
    summary["level_definition"] = (
        f"levels.<probe>.overall_max_1s_db: unweighted band-limited level of the vertical acceleration, "
        f"1/3-octave bands {LEVEL_BAND_HZ[0]:g}-{LEVEL_BAND_HZ[1]:g} Hz, max over 1 s segments while the "
        f"train is within the evaluation zone; 20·log10(a_rms/1e-6 m/s²); side span mid-span")
    # the standards' evaluations (tblad.evaluation), per car, over the same zones as the maxima
    # above: the car body while all of a car's wheels are in the zone, the wheels while in it,
    # the deck (every span's mid-span probe) while the train is on or near the bridge; the
    # EN 1990 A2 cut-off from the bridge's vertical modes
    vertical_hz = [float(f) for f, k in zip(cm.bridge.frequencies_hz, cm.bridge.kinds) if k == "vertical"]
    summary["standards"] = ev.evaluate_run(
        t=t, carbody_vertical=az, carbody_lateral=ay, car_window=car_zone, wheel_P=P, wheel_Q=Q,
        static_P=P0, wheel_zone=zone, speed_m_s=cm.speed_kmh / 3.6, wheels_per_car=wheels_per_car,
        deck={f"span{i}": ch[f"deck_vertical_span{i}_acc"][0] for i in spans
              if f"deck_vertical_span{i}_acc" in ch},
        deck_window=t_on, deck_frequencies_hz=vertical_hz, track_kind=str(cm.track.track_type))
    summary["unconverged_steps"] = len(r.unconverged)
    # steps that converged only when split into sub-steps (run.substep_levels), and the finest level
    summary["substepped_steps"] = int(r.substepped_steps)
    summary["substep_depth_max"] = int(r.substep_depth_max)
    summary["unconverged_events"] = [dict(t_s=u.t, x_m=u.x, car=u.vehicle, wheelset=u.wheelset,
                                          channel=("left", "right", "lateral")[u.channel],
                                          residual=u.residual) for u in r.unconverged[:50]]
    summary["wheel_rail_newton_iterations_mean"] = float(r.newton_iterations_mean)
    summary["dofs"] = int(r.dofs_track_bridge + r.dofs_vehicles)
    summary["dofs_track_bridge"] = int(r.dofs_track_bridge)
    summary["dofs_vehicles"] = int(r.dofs_vehicles)
    summary["modes"] = int(cm.track.n_modes)
    summary["steps"] = int(r.steps)
    summary["dt_s"] = float(cm.options.dt)
    summary["wall_s"] = float(wall_s)
    summary["loop_wall_s"] = float(r.wall_seconds)
    summary["setup_wall_s"] = float(r.setup_seconds + cm.assembly_s)
    summary["wheel_rail_iterations_mean"] = float(r.iterations_mean)
    summary["wheel_rail_iterations_max"] = int(r.iterations_max)
    summary["wheel_rail_residual_max"] = float(r.residual_max)
    summary["contact_model"] = str(cm.options.contact).split(".")[-1]
    summary["static_contact_force_kn"] = float(r.static_contact_force / 1e3)
    summary["train_weight_kn"] = float(r.train_weight / 1e3)
    return RunResult(channels=ch, summary=summary)


def _time_near_bridge(t: np.ndarray, wheel_x: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """(nt,) True while any wheelset is within [lo, hi] (m): the part of the run a level describes."""
    on = ((wheel_x >= lo) & (wheel_x <= hi)).any(axis=1)
    if not on.any():
        return on
    i0, i1 = int(np.argmax(on)), len(on) - int(np.argmax(on[::-1]))
    out = np.zeros_like(on)
    out[i0:i1] = True
    return out


def run_case(case: Any, *, speed_kmh: Optional[float] = None, track_type: Optional[str] = None,
             contact: Optional[str] = None, dt_s: Optional[float] = None, n_cars: Optional[int] = None,
             approach_m: Optional[float] = None, modes: Optional[int] = None,
             out_dir: Optional[Path] = None, overwrite: bool = False,
             prefetch: Sequence[str] = ()) -> RunResult:
    """Builds and runs one case (path, dict or loaded case); the time loop runs in C++ (GIL released).

    While it runs, a second thread imports what the postprocessing needs (scipy.signal) and the
    modules named in ``prefetch`` (``tblad run`` names the results writers, xarray and h5netcdf),
    so that their import time overlaps the loop; modules imported already are skipped.

    The summary carries ``provenance`` (tblad.output.provenance: version, git commit, the case's
    SHA-256 and seeds, these options, date, machine). With ``out_dir`` the run folder is written
    there (:meth:`RunResult.save`); whether it may be written (not an existing result folder unless
    ``overwrite``, not an input file or a folder holding one) is checked before anything is computed.
    """
    from . import output
    if isinstance(prefetch, str) or not all(isinstance(n, str) and n for n in prefetch):
        raise ValueError(f"run_case: prefetch must be a sequence of module names, got {prefetch!r}")
    prefetch = tuple(prefetch)
    if out_dir is not None:
        output.check_output_folder(out_dir, inputs=output.case_input_files(case), overwrite=overwrite)
    c = case if isinstance(case, Mapping) and case.get("_loaded") else load_case(case)
    t0 = time.perf_counter()
    cm = build_case(c, track_type=track_type, speed_kmh=speed_kmh, contact=contact, dt_s=dt_s,
                    n_cars=n_cars, approach_m=approach_m, modes=modes)
    opts = {"speed_kmh": cm.speed_kmh, "track": cm.track_type,
            "contact": str(cm.options.contact).split(".")[-1], "dt_s": float(cm.options.dt),
            "cars": cm.n_cars, "record_every": int(cm.options.record_every)}
    if approach_m is not None:
        opts["approach_m"] = float(approach_m)
    if modes is not None:
        opts["modes"] = int(modes)
    log.debug("time loop: %s track, %g km/h, %d car(s), dt %g s, contact %s", cm.track_type, cm.speed_kmh,
              cm.n_cars, float(cm.options.dt), opts["contact"])
    # the postprocessing's (and the results writers') libraries imported on a second thread while
    # the loop runs without the GIL, joined before anything else is imported (tblad._lazy)
    with _lazy.prefetching(_POST_RUN_MODULES + (_WRITER_MODULES if out_dir is not None else ()) + prefetch):
        r = _core.simulate_coupled(cm.track, cm.train, cm.irregularity, cm.options)
    stop = getattr(r, "interrupt_exception", None)  # Ctrl-C / SIGTERM: the partial run, then re-raised
    if stop is not None:
        _interrupted(cm, r, stop, output.provenance(c, opts), out_dir, overwrite, time.perf_counter() - t0)
    res = _postprocess(cm, r, time.perf_counter() - t0)
    res.summary["provenance"] = output.provenance(c, opts)
    if out_dir is not None:
        res.save(out_dir, overwrite=overwrite)
    return res


class RunInterrupted(KeyboardInterrupt):
    """A run stopped by Ctrl-C or SIGTERM before its end. ``result`` holds what was computed (its
    summary has ``"interrupted": true`` and ``"complete": false`` in the written summary.json),
    ``folder`` where it was written (None without ``out_dir``), ``t_s`` the time reached (s)."""

    def __init__(self, result: "RunResult", folder: Optional[Path], t_s: float, cause: BaseException):
        super().__init__()
        self.result, self.folder, self.t_s, self.cause = result, folder, t_s, cause

    def __str__(self) -> str:  # from the state: the folder may be set after the exception is made
        where = f"; what was computed is in {self.folder} (summary.json: complete false)" if self.folder else ""
        return f"run interrupted ({type(self.cause).__name__}) at t = {self.t_s:.3f} s of the run{where}"


def _interrupted(cm: "CaseModel", r: Any, stop: BaseException, provenance: Mapping,
                 out_dir: Optional[Path], overwrite: bool, wall_s: float) -> None:
    """Writes the partial run (when asked to) and raises RunInterrupted from the signal's exception."""
    folder = None
    try:
        res = _postprocess(cm, r, wall_s)
    except Exception as e:  # too short a record for some evaluation: keep the raw channels, say why
        t = np.asarray(r.time)
        ch = {"time": (t, "s", "time from the start (front wheelset before the bridge)"),
              "carbody_acc_vertical": (np.asarray(r.carbody_acc_z), "m/s^2", "car-body vertical acceleration at the CG, up +, (nt, cars)"),
              "carbody_acc_lateral": (np.asarray(r.carbody_acc_y), "m/s^2", "car-body lateral acceleration at the CG, left +, (nt, cars)"),
              "wheel_P": (np.asarray(r.wheel_P), "N", "wheel-rail normal force, compression +, (nt, wheels)"),
              "wheel_Q": (np.asarray(r.wheel_Q), "N", "wheel-rail lateral force, on the wheel, left +, (nt, wheels)"),
              "wheelset_x": (np.asarray(r.wheel_x), "m", "wheelset positions along the track, (nt, wheelsets)")}
        disp, acc = np.asarray(r.probe_disp), np.asarray(r.probe_acc)
        for k, name in enumerate(r.probe_names):
            ch[f"probe_{name}_disp"] = (disp[:, k], "m", f"probe {name}: displacement, up/left +")
            ch[f"probe_{name}_acc"] = (acc[:, k], "m/s^2", f"probe {name}: acceleration, up/left +")
        res = RunResult(summary={"speed_kmh": cm.speed_kmh, "track": cm.track_type,
                                 "postprocess_error": f"{type(e).__name__}: {e}"}, channels=ch)
    res.summary.update(interrupted=True, interrupted_at_s=float(r.interrupted_at), steps=int(r.steps),
                       steps_planned=int(r.steps_planned))
    res.summary["provenance"] = dict(provenance)
    if out_dir is not None:
        folder = res.save(out_dir, overwrite=overwrite)
    raise RunInterrupted(res, folder, float(r.interrupted_at), stop) from stop


def run_sweep(case: Any, speeds_kmh: Sequence[float], track_types: Sequence[str] = ("ladder", "slab"),
              **kw) -> Dict[str, Any]:
    """Runs every speed for every track type; returns {"speeds_kmh": [...], track: [summary, ...]}."""
    c = case if isinstance(case, Mapping) and case.get("_loaded") else load_case(case)
    out: Dict[str, Any] = {"speeds_kmh": [float(s) for s in speeds_kmh]}
    for tt in track_types:
        out[tt] = [run_case(c, speed_kmh=s, track_type=tt, **kw).summary for s in speeds_kmh]
    return out


# ----------------------------------------------------------------------------- CLI
def _parse_speeds(text: str) -> list:
    try:
        if ":" in text:
            a, b, s = (float(v) for v in text.split(":"))
            if s <= 0 or b < a:
                raise ValueError
            return [float(v) for v in np.arange(a, b + 0.5 * s, s)]
        return [float(v) for v in text.split(",")]
    except ValueError:
        raise ValueError(f"--speeds: expected START:STOP:STEP or a comma list in km/h, got {text!r}") from None


def main_run(argv: Sequence[str]) -> int:
    p = argparse.ArgumentParser(
        prog="tblad run", description="one coupled run of a case file",
        epilog="writes OUT/results.nc (labelled channels, netCDF4), summary.csv, summary.json (last, "
               "with \"complete\": true) and the figures, all at once: into a temporary folder "
               "renamed into place when complete")
    p.add_argument("case", type=Path, help="case file (JSON), e.g. examples/paper_ladder.json")
    p.add_argument("--speed", type=float, help="train speed (km/h); default the case's run.speed_kmh")
    p.add_argument("--track", help="track type (a key of the case's 'tracks', e.g. ladder or slab)")
    p.add_argument("--contact", choices=["corresponding", "hertz-creep"],
                   help="wheel-rail contact law (default the case's run.contact)")
    p.add_argument("--dt", type=float, help="time step (s); default the case's run.dt_s")
    p.add_argument("--out", default=None, help="output folder (default out/run_<track>_<speed>)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace an existing result folder (else an existing one is an error)")
    p.add_argument("--compress", action="store_true", help="zlib-compress results.nc (slower to write)")
    p.add_argument("--no-figures", action="store_true", help="write no figures (the results and summaries only)")
    a = p.parse_args(list(argv))
    from . import output
    case = load_case(a.case)
    # where the results go is settled before the run: a bad --out fails in a second, not after it
    if a.out is None:
        speed = float(a.speed) if a.speed is not None else float(case["run"].get("speed_kmh", 80.0))
        a.out = str(Path("out") / f"run_{a.track or case['track']}_{speed:g}")
    out = output.check_output_folder(a.out, inputs=output.case_input_files(a.case), overwrite=a.overwrite)
    try:
        res = run_case(case, speed_kmh=a.speed, track_type=a.track, contact=a.contact, dt_s=a.dt,
                       prefetch=_WRITER_MODULES)
    except RunInterrupted as e:  # Ctrl-C / SIGTERM: what was computed, marked incomplete, no figures
        e.folder = e.result.save(out, overwrite=a.overwrite, compress=a.compress)
        raise
    also = []
    if not a.no_figures:
        from .case_plots import plot_run
        also.append(lambda tmp: plot_run(res, tmp))
    res.save(out, overwrite=a.overwrite, compress=a.compress, also=also)
    print(json.dumps({k: v for k, v in res.summary.items() if k not in ("contact_loss_events", "provenance")},
                     indent=2))
    log.info("wrote %s/results.nc, summary.csv, summary.json%s", out, "" if a.no_figures else " and the figures")
    return 0


def main_sweep(argv: Sequence[str]) -> int:
    p = argparse.ArgumentParser(
        prog="tblad sweep",
        description="speed sweep of a case over its track types and irregularity seeds, with the "
                    "statistics over seeds per speed (tblad.study)",
        epilog="example: tblad sweep examples/paper_ladder.json --speeds 40:100:10 --seeds 10 --workers 2")
    p.add_argument("case", type=Path, help="case file (JSON)")
    p.add_argument("--speeds", default="40:100:10", help="km/h, START:STOP:STEP or a comma list")
    p.add_argument("--tracks", default=None, help="comma list of track types (default all of the case's)")
    p.add_argument("--seeds", type=int, default=1,
                   help="number of irregularity seeds: seed0, seed0 + 1, ... (default 1)")
    p.add_argument("--seed0", type=int, default=None,
                   help="first seed (default the case's irregularity.seed)")
    p.add_argument("--workers", type=int, default=1,
                   help="1: in this process (default); N > 1: a local Dask cluster of N worker processes")
    p.add_argument("--scheduler", default=None,
                   help="address of a running Dask scheduler (tcp://host:8786) to run on instead")
    p.add_argument("--quiet", action="store_true", help="no progress bar (none is drawn when stderr is no terminal)")
    p.add_argument("--overwrite", action="store_true",
                   help="discard a study stored in OUT (else one of the same case and options is resumed, "
                        "one of another case or options is an error)")
    p.add_argument("--out", default="out/sweep",
                   help="output folder; runs stored in OUT/runs are not run again")
    a = p.parse_args(list(argv))
    from . import output
    from . import study as study_mod
    case = load_case(a.case)
    speeds = _parse_speeds(a.speeds)
    tracks = a.tracks.split(",") if a.tracks else list(case["tracks"])
    if a.seeds < 1:
        raise ValueError(f"--seeds: must be an integer >= 1, got {a.seeds}")
    seed0 = a.seed0 if a.seed0 is not None else int(case["irregularity"].get("seed", 0))
    seeds = list(range(seed0, seed0 + a.seeds))
    out = output.check_output_folder(a.out, inputs=output.case_input_files(a.case), resume=True, kind="study")
    study = study_mod.run_study(case, speeds, tracks, seeds, workers=a.workers, scheduler=a.scheduler,
                                out_dir=out, progress=False if a.quiet else None, overwrite=a.overwrite)
    sweep = study_mod.mean_sweep(study)
    output.atomic_write_json(out / "sweep.json", sweep)
    from .case_plots import plot_sweep
    with output.atomic_files(out) as tmp:
        plot_sweep(sweep, tmp)
    study_mod.plot_study(study, out)
    nfail = len(study["failed"])
    log.info("wrote %s/study.json and study.nc (statistics over %d seed(s)), study_runs.csv, sweep.json "
             "(the means) and the figures%s", out, len(seeds),
             f"; {nfail} run(s) failed (runs/*.error.json)" if nfail else "")
    if nfail:
        log.error("%d of %d runs failed; their errors are in %s/runs/*.error.json", nfail,
                  len(speeds) * len(tracks) * len(seeds), out)
    return 0 if not nfail else 3
