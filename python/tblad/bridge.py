"""The bridge: the 3-D frame model of a viaduct, its modes, Rayleigh damping, mode-set import/export
and the ``tblad modes`` command.

The case file's ``"bridge"`` object is one of

* a frame model built here (``"model": "frame"``, the default)::

    {"model": "frame", "spans_m": [27, 27, 27], "continuous": true, "element_length_m": 1.0,
     "mass_matrix": "consistent", "bearing_depth_m": 1.05,
     "girder": {...}, "piers": {"name": {...}}, "bearing_types": {"name": {...}},
     "foundations": {"name": {...}}, "supports": [{...}, ...],
     "modes": {"max_frequency_hz": 30}, "damping": {"rayleigh": {...}}}

* a mode set computed elsewhere (``"model": "modes"``)::

    {"model": "modes", "file": "modes.csv", "damping": {"ratio": 0.02}}

Fields (SI; the unit is in the key's name):

``girder``: ``E_pa``, ``G_pa`` or ``poisson``, ``A_m2``, ``Iy_m4`` (vertical bending), ``Iz_m4``
(lateral bending), ``J_m4``, ``mass_kg_per_m`` or ``density_kg_per_m3`` (mass = ρ·A),
``polar_mass_kgm2_per_m`` (default ρ·(Iy + Iz), needs the density), ``added_mass_kg_per_m`` and
``added_polar_mass_kgm2_per_m`` (secondary dead load).

``piers.<name>``: ``height_m``, ``width_x_m`` (along the bridge), ``width_y_m`` (across),
``E_pa``, ``G_pa`` or ``poisson``, ``density_kg_per_m3``, optional ``top_mass_kg``.

``bearing_types.<name>`` and ``foundations.<name>``: six springs in global axes, all required:
``kx_n_per_m``, ``ky_n_per_m``, ``kz_n_per_m``, ``krx_nm_per_rad``, ``kry_nm_per_rad``,
``krz_nm_per_rad``; a value is a number ≥ 0 (0 = free) or ``"rigid"``. A foundation may also be
the string ``"fixed"``.

``supports``: one per span end, left to right: ``{"bearings": [{"type": name, "y_m": y}, ...],
"pier": name or null, "foundation": name or "fixed"}``; no pier = a rigid abutment.

``modes``: ``max_frequency_hz`` and/or ``count`` (the lowest modes kept).

``damping``: ``{"rayleigh": {"f1_hz", "f2_hz", "xi1", "xi2"}}`` (Eq. 18, applied per mode as
ξ_n = α/(2ω_n) + βω_n/2), ``{"rayleigh": {"modes": [1, 2], "xi": 0.02}}`` (from the model's own
modes n1, n2, 1-based), ``{"ratio": ξ}`` (every mode) or ``{"ratios": [...]}`` (per mode).

Keys starting with ``_`` are comments. Any other unknown key, wrong type or bad value raises
ValueError naming the field (``bridge.girder.Iy_m4``). See docs/bridge.md for the model.

Mode-set files (:func:`read_modes`, :func:`write_modes`), shapes per unit modal coordinate of
mass-normalised modes (Φᵀ·M·Φ = I, so w in m/√kg):

* CSV: ``#`` comment lines, then the header
  ``mode,frequency_hz,damping_ratio,kind,x_m,w,v,theta[,w_slope,v_slope][,modal_mass]`` and one row
  per mode and station (modes numbered from 1, every mode at the same stations in increasing x).
  ``damping_ratio`` and ``kind`` may be empty; ``modal_mass`` (kg), if given, rescales shapes that
  are not mass-normalised (φ/√m_n).
* JSON: ``{"format": "tblad-modes", "version": 1, "x_m": [...], "modes": [{"frequency_hz": f,
  "damping_ratio": ξ, "kind": k, "w": [...], "v": [...], "theta": [...], "w_slope": [...],
  "v_slope": [...], "modal_mass": m}]}`` (the last five optional).
"""
from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import logging
import math
import numbers
import os
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _core
from ._names import did_you_mean

__all__ = [
    "BridgeModel", "build", "load_bridge", "parse_frame_spec", "read_modes", "write_modes",
    "mode_table", "modal_damping", "static_deflection", "moving_load_modal", "moving_load_frame",
    "box_girder_section", "plot_modes", "main_modes",
]

RIGID = float("inf")
_SPRING_KEYS = ("kx_n_per_m", "ky_n_per_m", "kz_n_per_m", "krx_nm_per_rad", "kry_nm_per_rad",
                "krz_nm_per_rad")
PathLike = Union[str, os.PathLike]


# ------------------------------------------------------------------------------------------------
# small validators: every error names the field


def _keys(obj: Any, field: str, allowed: set, required: Sequence[str] = ()) -> Mapping[str, Any]:
    if not isinstance(obj, Mapping):
        raise ValueError(f"{field}: must be an object, got {type(obj).__name__}")
    for k in obj:
        if not (isinstance(k, str) and (k.startswith("_") or k in allowed)):
            raise ValueError(f"{field}.{k}: unknown key{did_you_mean([k], allowed)}; allowed: {', '.join(sorted(allowed))}")
    for k in required:
        if k not in obj:
            raise ValueError(f"{field}.{k}: required")
    return obj


def _num(obj: Mapping[str, Any], key: str, field: str, *, positive: bool = False,
         minimum: Optional[float] = None, default: Any = None) -> float:
    if key not in obj:
        if default is None:
            raise ValueError(f"{field}.{key}: required")
        return default
    v = obj[key]
    if isinstance(v, bool) or not isinstance(v, numbers.Real) or not math.isfinite(float(v)):
        raise ValueError(f"{field}.{key}: must be a finite number, got {v!r}")
    v = float(v)
    if positive and not v > 0:
        raise ValueError(f"{field}.{key}: must be > 0, got {v!r}")
    if minimum is not None and v < minimum:
        raise ValueError(f"{field}.{key}: must be >= {minimum}, got {v!r}")
    return v


def _spring(obj: Mapping[str, Any]) -> List[float]:
    """The six springs of a validated bearing type or foundation (N/m, N·m/rad; "rigid" = inf)."""
    return [RIGID if obj[k] == "rigid" else float(obj[k]) for k in _SPRING_KEYS]


def _shear_modulus(obj: Mapping[str, Any], E: float) -> float:
    """G (Pa) of a validated girder or pier: G_pa, or E/(2(1 + ν)) from ``poisson``."""
    if "G_pa" in obj:
        return float(obj["G_pa"])
    return E / (2.0 * (1.0 + float(obj["poisson"])))


# ------------------------------------------------------------------------------------------------
# the frame model from a case file's "bridge" object (validated by tblad.schema first)


def _girder(obj: Mapping[str, Any]) -> "_core.GirderSpec":
    g = _core.GirderSpec()
    g.E, g.A = float(obj["E_pa"]), float(obj["A_m2"])
    g.G = _shear_modulus(obj, g.E)
    g.Iy, g.Iz, g.J = float(obj["Iy_m4"]), float(obj["Iz_m4"]), float(obj["J_m4"])
    rho = float(obj["density_kg_per_m3"]) if "density_kg_per_m3" in obj else None
    g.mass = float(obj["mass_kg_per_m"]) if "mass_kg_per_m" in obj else rho * g.A
    # ρ·Ip about the centroid unless given
    g.polar_mass = float(obj["polar_mass_kgm2_per_m"]) if "polar_mass_kgm2_per_m" in obj else rho * (g.Iy + g.Iz)
    g.added_mass = float(obj.get("added_mass_kg_per_m", 0.0))
    g.added_polar_mass = float(obj.get("added_polar_mass_kgm2_per_m", 0.0))
    return g


def _pier(obj: Mapping[str, Any]) -> "_core.PierSpec":
    p = _core.PierSpec()
    p.height, p.width_x, p.width_y = float(obj["height_m"]), float(obj["width_x_m"]), float(obj["width_y_m"])
    p.E = float(obj["E_pa"])
    p.G = _shear_modulus(obj, p.E)
    p.density = float(obj["density_kg_per_m3"])
    p.top_mass = float(obj.get("top_mass_kg", 0.0))
    return p


def parse_frame_spec(bridge: Mapping[str, Any], field: str = "bridge") -> Tuple["_core.FrameBridgeSpec", Dict[str, Any]]:
    """Builds the C++ FrameBridgeSpec from a ``"bridge"`` object with ``"model": "frame"``, validated
    first against the case file's schema (:class:`tblad.schema.FrameBridge`).

    Returns (spec, options) with options ``{"count": int, "max_frequency_hz": float,
    "damping": dict}`` for the mode selection and damping.

    :raises ValueError: naming the field (``<field>.girder.Iy_m4``).
    """
    from . import schema
    data = schema.validate("bridge", bridge, field)
    if data.get("model", "frame") != "frame":
        raise ValueError(f"{field}.model: must be \"frame\" for a frame model, got {data['model']!r}")
    return _frame_spec(data, field)


def _frame_spec(bridge: Mapping[str, Any], field: str) -> Tuple["_core.FrameBridgeSpec", Dict[str, Any]]:
    """parse_frame_spec of validated data: what the schema cannot check, the names that refer to the
    tables and the support count, is checked here."""
    s = _core.FrameBridgeSpec()
    s.spans = [float(v) for v in bridge["spans_m"]]
    s.continuous = bool(bridge.get("continuous", True))
    s.joint_gap = float(bridge.get("joint_gap_m", 0.1))
    s.element_length = float(bridge.get("element_length_m", 1.0))
    s.mass_kind = _core.MassKind.lumped if bridge.get("mass_matrix") == "lumped" else _core.MassKind.consistent
    s.bearing_depth = float(bridge.get("bearing_depth_m", 0.0))
    s.girder = _girder(bridge["girder"])
    piers = {k: _pier(v) for k, v in bridge.get("piers", {}).items()}
    btypes = {k: _spring(v) for k, v in bridge["bearing_types"].items()}
    founds = {k: [RIGID] * 6 if v == "fixed" else _spring(v) for k, v in bridge.get("foundations", {}).items()}
    sups = bridge["supports"]
    if len(sups) != len(s.spans) + 1:
        raise ValueError(f"{field}.supports: must be a list of {len(s.spans) + 1} support lines "
                         f"(one per span end), got {len(sups)}")
    out = []
    for i, so in enumerate(sups):
        f = f"{field}.supports[{i}]"
        sup = _core.SupportSpec()
        bearings = []
        for j, bo in enumerate(so["bearings"]):
            fb = f"{f}.bearings[{j}]"
            if bo["type"] not in btypes:
                raise ValueError(f"{fb}.type: unknown bearing type {bo['type']!r}; defined: "
                                 f"{', '.join(btypes) or 'none'} (in {field}.bearing_types)")
            b = _core.BearingSpec()
            b.y = float(bo["y_m"])
            b.stiffness = btypes[bo["type"]]
            bearings.append(b)
        sup.bearings = bearings
        pier = so.get("pier")
        if pier is not None:
            if pier not in piers:
                raise ValueError(f"{f}.pier: unknown pier {pier!r}; defined: {', '.join(piers) or 'none'}"
                                 f" (in {field}.piers)")
            sup.has_pier = True
            sup.pier = piers[pier]
            fd = so.get("foundation", None)
            if fd is None:
                raise ValueError(f"{f}.foundation: required with a pier (a name in {field}.foundations "
                                 "or \"fixed\")")
            if fd == "fixed":
                sup.foundation = [RIGID] * 6
            elif fd in founds:
                sup.foundation = founds[fd]
            else:
                raise ValueError(f"{f}.foundation: unknown foundation {fd!r}; defined: "
                                 f"{', '.join(founds) or 'none'}, or \"fixed\"")
        elif "foundation" in so:
            raise ValueError(f"{f}.foundation: only with a pier (an abutment is rigid)")
        out.append(sup)
    s.supports = out
    modes = bridge.get("modes", {"max_frequency_hz": 30.0})
    return s, {"count": int(modes.get("count", 0)), "max_frequency_hz": float(modes.get("max_frequency_hz", 0.0)),
               "damping": bridge["damping"]}


def modal_damping(damping: Mapping[str, Any], frequencies_hz: np.ndarray, *,
                  field: str = "bridge.damping") -> Tuple[np.ndarray, Optional[Tuple[float, float]]]:
    """Damping ratios per mode from a ``"damping"`` object (validated against
    :class:`tblad.schema.Damping` first); returns (ratios, (α in 1/s, β in s) or None).

    :raises ValueError: naming the field (``<field>.rayleigh.f1_hz``), also for what needs the
        modes: a ratio per mode, mode numbers in range, a Rayleigh fit that gives a mode ξ ≥ 1.
    """
    from . import schema
    return _damping_ratios(schema.validate(schema.Damping, damping, field), frequencies_hz, field)


def _damping_ratios(damping: Mapping[str, Any], frequencies_hz: np.ndarray,
                    field: str) -> Tuple[np.ndarray, Optional[Tuple[float, float]]]:
    """modal_damping of a validated ``"damping"`` object."""
    f = np.asarray(frequencies_hz, dtype=float)
    if "ratio" in damping:
        return np.full(f.size, float(damping["ratio"])), None
    if "ratios" in damping:
        r = damping["ratios"]
        if len(r) < f.size:
            raise ValueError(f"{field}.ratios: needs one ratio per mode ({f.size}), got {len(r)}")
        return np.asarray(r[: f.size], dtype=float), None
    ro = damping["rayleigh"]
    fr = f"{field}.rayleigh"
    if "modes" in ro:
        m = ro["modes"]
        if not all(1 <= k <= f.size for k in m):
            raise ValueError(f"{fr}.modes: must be two mode numbers in 1..{f.size}, got {m}")
        f1, f2 = float(f[m[0] - 1]), float(f[m[1] - 1])
        xi1 = xi2 = float(ro["xi"])
    else:
        f1, f2, xi1 = float(ro["f1_hz"]), float(ro["f2_hz"]), float(ro["xi1"])
        xi2 = float(ro.get("xi2", xi1))
    try:
        r = _core.rayleigh_from_frequencies(f1, f2, xi1, xi2)
    except ValueError as e:
        raise ValueError(f"{fr}: {e}") from None
    xi = np.asarray(_core.rayleigh_modal_ratios(r.alpha, r.beta, f))
    for n in np.flatnonzero(xi >= 1.0):
        raise ValueError(f"{fr}: gives mode {n + 1} ({f[n]:.4g} Hz) a damping ratio {xi[n]:.3g} >= 1; "
                         "is that mode meant to be there (an unrestrained direction?)")
    return xi, (r.alpha, r.beta)


@dataclasses.dataclass
class BridgeModel:
    """A bridge ready for the track: the ModalBridge plus, for a frame model, the frame itself.

    Attributes:
        modal: the :class:`tblad._core.ModalBridge` (what the track assembler takes).
        frame: the assembled :class:`tblad._core.FrameBridge`, or None for an imported mode set.
        modes: the :class:`tblad._core.FrameModes` kept (with energy shares), or None.
        rayleigh: (α in 1/s, β in s) when the damping is Rayleigh, else None.
        spec: the :class:`tblad._core.FrameBridgeSpec`, or None.
        source: where the bridge came from (file path or "dict").
    """

    modal: "_core.ModalBridge"
    frame: Optional["_core.FrameBridge"] = None
    modes: Optional["_core.FrameModes"] = None
    rayleigh: Optional[Tuple[float, float]] = None
    spec: Optional["_core.FrameBridgeSpec"] = None
    source: str = "dict"


def _bridge_object(obj: Union[Mapping[str, Any], PathLike]) -> Tuple[Mapping[str, Any], Path, str]:
    if isinstance(obj, Mapping):
        base, src = Path.cwd(), "dict"
        data = obj
    else:
        path = Path(obj)
        if not path.is_file():
            raise FileNotFoundError(f"bridge file not found: {path}")
        try:
            data = json.loads(path.read_text())
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not valid JSON: {e}") from None
        base, src = path.resolve().parent, str(path)
    if isinstance(data, Mapping) and "bridge" in data:
        data = data["bridge"]
    if isinstance(data, str):  # a case file whose "bridge" names another file
        return _bridge_object(base / data)
    if isinstance(data, Mapping) and "file" in data and "model" not in data:
        # {"file": "bridge_3x27.json", ...}: the case files' reference form, the other keys laid
        # on top of what the file holds (nested objects merged), as a case run reads it
        if not isinstance(data["file"], str) or not data["file"]:
            raise ValueError(f"bridge.file: must be a path (a non-empty string), got {data['file']!r}")
        inner, ibase, isrc = _bridge_object(base / data["file"])
        over = {k: v for k, v in data.items() if k != "file" and not str(k).startswith("_")}
        if not over:
            return inner, ibase, isrc
        from .case_study import _merge
        return _merge(inner, over), ibase, isrc
    if not isinstance(data, Mapping):
        raise ValueError("bridge: must be an object (or a case file with a \"bridge\" key)")
    return data, base, src


def build(obj: Union[Mapping[str, Any], PathLike]) -> BridgeModel:
    """Builds the bridge of a case: a ``"bridge"`` object, a dict holding one under ``"bridge"``,
    or a path to a JSON file of either kind (a case's ``"bridge"`` may also be a file name or
    ``{"file": name}``, relative to the case file)."""
    from . import schema
    data, base, src = _bridge_object(obj)
    return _build_validated(schema.validate("bridge", data, "bridge"), base, src)


def _build_validated(data: Mapping[str, Any], base: Path, src: str) -> BridgeModel:
    """build() of a validated ``"bridge"`` object; a mode-set file is relative to ``base``."""
    if data.get("model", "frame") == "modes":
        modal = read_modes(base / data["file"], damping=data.get("damping"))
        sel = data.get("modes")
        if sel is not None:
            keep = np.ones(modal.modes, dtype=bool)
            if "max_frequency_hz" in sel:
                keep &= modal.frequencies_hz <= float(sel["max_frequency_hz"])
            if "count" in sel:
                keep &= np.arange(modal.modes) < int(sel["count"])
            modal = _subset(modal, np.flatnonzero(keep))
        return BridgeModel(modal=modal, source=src)
    spec, opt = _frame_spec(data, "bridge")
    frame = _core.FrameBridge(spec)
    modes = _core.solve_modes(frame, opt["count"], opt["max_frequency_hz"])
    xi, ray = _damping_ratios(opt["damping"], modes.frequencies_hz, "bridge.damping")
    modal = _core.make_modal_bridge(frame, modes, xi)
    return BridgeModel(modal=modal, frame=frame, modes=modes, rayleigh=ray, spec=spec, source=src)


def load_bridge(obj: Union[Mapping[str, Any], PathLike]) -> "_core.ModalBridge":
    """The :class:`tblad._core.ModalBridge` of a case's ``"bridge"`` (see :func:`build`)."""
    return build(obj).modal


def _subset(mb: "_core.ModalBridge", idx: np.ndarray) -> "_core.ModalBridge":
    if idx.size == 0:
        raise ValueError("bridge.modes: the selection keeps no mode")
    out = _core.ModalBridge()
    out.frequencies_hz = mb.frequencies_hz[idx]
    out.damping_ratios = mb.damping_ratios[idx]
    out.kinds = [mb.kinds[i] for i in idx] if mb.kinds else []
    out.x = mb.x
    for name in ("w", "v", "theta", "w_slope", "v_slope"):
        a = getattr(mb, name)
        setattr(out, name, a[:, idx] if a.size else a)
    out.validate()
    return out


# ------------------------------------------------------------------------------------------------
# mode-set files


def _modal_from_arrays(x, f, xi, kinds, w, v, th, ws, vs, field) -> "_core.ModalBridge":
    mb = _core.ModalBridge()
    mb.frequencies_hz = np.asarray(f, float)
    mb.damping_ratios = np.asarray(xi, float)
    mb.kinds = list(kinds)
    mb.x = np.asarray(x, float)
    mb.w, mb.v, mb.theta = (np.asarray(a, float) for a in (w, v, th))
    if ws is not None:
        mb.w_slope, mb.v_slope = np.asarray(ws, float), np.asarray(vs, float)
    try:
        mb.validate()
    except ValueError as e:
        raise ValueError(f"{field}: {e}") from None
    return mb


def read_modes(path: PathLike, *, damping: Optional[Mapping[str, Any]] = None) -> "_core.ModalBridge":
    """Reads a mode set (CSV or JSON by suffix, formats in this module's docstring) into a
    ModalBridge. Modes without a damping ratio take theirs from ``damping`` (a ``"damping"`` object:
    rayleigh / ratio / ratios); a mode set with none and no ``damping`` is an error."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"mode-set file not found: {path}")
    suffix = path.suffix.lower()
    field = str(path)
    if suffix == ".json":
        try:
            d = json.loads(path.read_text())
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not valid JSON: {e}") from None
        _keys(d, field, {"format", "version", "x_m", "modes"}, ("format", "x_m", "modes"))
        if d["format"] != "tblad-modes":
            raise ValueError(f"{field}.format: must be \"tblad-modes\", got {d['format']!r}")
        if d.get("version", 1) != 1:
            raise ValueError(f"{field}.version: only version 1 is known")
        x = np.asarray(d["x_m"], dtype=float)
        ms = d["modes"]
        if not isinstance(ms, list) or not ms:
            raise ValueError(f"{field}.modes: must be a non-empty list")
        f, xi, kinds, cols = [], [], [], {k: [] for k in ("w", "v", "theta", "w_slope", "v_slope")}
        mass = []
        for i, m in enumerate(ms):
            fm = f"{field}.modes[{i}]"
            _keys(m, fm, {"frequency_hz", "damping_ratio", "kind", "w", "v", "theta", "w_slope",
                          "v_slope", "modal_mass"}, ("frequency_hz", "w", "v", "theta"))
            f.append(_num(m, "frequency_hz", fm, positive=True))
            xi.append(m.get("damping_ratio"))
            kinds.append(m.get("kind") or "")
            mass.append(_num(m, "modal_mass", fm, positive=True, default=1.0))
            for k in cols:
                if k in m:
                    a = np.asarray(m[k], dtype=float)
                    if a.shape != x.shape:
                        raise ValueError(f"{fm}.{k}: must have one value per station ({x.size})")
                    cols[k].append(a)
                elif k in ("w_slope", "v_slope"):
                    cols[k].append(None)
        slopes = [c is not None for c in cols["w_slope"] + cols["v_slope"]]
        if any(slopes) and not all(slopes):
            raise ValueError(f"{field}.modes: give w_slope and v_slope for every mode or for none")
        arr = {k: (np.column_stack(v) if v and v[0] is not None else None) for k, v in cols.items()}
    elif suffix == ".csv":
        rows, header = [], None
        with path.open(newline="") as fh:
            for line in csv.reader(fh):
                if not line or line[0].lstrip().startswith("#"):
                    continue
                if header is None:
                    header = [h.strip() for h in line]
                    continue
                rows.append(line)
        need = ["mode", "frequency_hz", "damping_ratio", "kind", "x_m", "w", "v", "theta"]
        if header is None or header[:8] != need:
            raise ValueError(f"{field}: header must start with {','.join(need)}, got {header}")
        extra = header[8:]
        if extra not in ([], ["w_slope", "v_slope"], ["modal_mass"], ["w_slope", "v_slope", "modal_mass"]):
            raise ValueError(f"{field}: optional columns are w_slope,v_slope and modal_mass, got {extra}")
        col = {h: i for i, h in enumerate(header)}
        by_mode: Dict[int, list] = {}
        for r_i, r in enumerate(rows):
            if len(r) != len(header):
                raise ValueError(f"{field}: row {r_i + 1} has {len(r)} columns, the header {len(header)}")
            try:
                n = int(r[col["mode"]])
            except ValueError:
                raise ValueError(f"{field}: row {r_i + 1}: mode must be an integer") from None
            by_mode.setdefault(n, []).append(r)
        if sorted(by_mode) != list(range(1, len(by_mode) + 1)):
            raise ValueError(f"{field}: modes must be numbered 1..N, got {sorted(by_mode)}")

        def flt(r, name, n):
            try:
                return float(r[col[name]])
            except ValueError:
                raise ValueError(f"{field}: mode {n}: {name} must be a number, got {r[col[name]]!r}") from None

        x = None
        f, xi, kinds, mass = [], [], [], []
        arr_l: Dict[str, list] = {k: [] for k in ("w", "v", "theta", "w_slope", "v_slope")}
        for n in range(1, len(by_mode) + 1):
            rs = by_mode[n]
            xs = np.array([flt(r, "x_m", n) for r in rs])
            if x is None:
                x = xs
            elif xs.shape != x.shape or np.any(np.abs(xs - x) > 1e-9 * max(1.0, np.abs(x).max())):
                raise ValueError(f"{field}: mode {n}: x_m must list the same stations as mode 1")
            for name in ("frequency_hz", "damping_ratio", "kind", "modal_mass"):
                if name not in col:
                    continue
                vals = {r[col[name]].strip() for r in rs}
                if len(vals) != 1:
                    raise ValueError(f"{field}: mode {n}: {name} must be the same on every row")
            f.append(flt(rs[0], "frequency_hz", n))
            d = rs[0][col["damping_ratio"]].strip()
            xi.append(float(d) if d else None)
            kinds.append(rs[0][col["kind"]].strip())
            mass.append(flt(rs[0], "modal_mass", n) if "modal_mass" in col else 1.0)
            for k in arr_l:
                if k in col:
                    arr_l[k].append(np.array([flt(r, k, n) for r in rs]))
        arr = {k: (np.column_stack(v) if v else None) for k, v in arr_l.items()}
    else:
        raise ValueError(f"{path}: mode-set files are .csv or .json")
    f = np.asarray(f, float)
    mass = np.asarray(mass, float)
    if np.any(~(mass > 0)):
        raise ValueError(f"{field}: modal_mass must be > 0")
    scale = 1.0 / np.sqrt(mass)
    for k, a in arr.items():
        if a is not None:
            arr[k] = a * scale
    missing = [i for i, v in enumerate(xi) if v is None]
    if missing:
        if damping is None:
            raise ValueError(f"{field}: modes {[i + 1 for i in missing]} have no damping_ratio: give "
                             "them one or a \"damping\" object (rayleigh / ratio / ratios)")
        dx, _ = modal_damping(damping, f)
        xi = [dx[i] if v is None else v for i, v in enumerate(xi)]
    order = np.argsort(f, kind="stable")
    if np.any(order != np.arange(f.size)):
        raise ValueError(f"{field}: modes must be in ascending frequency")
    return _modal_from_arrays(x, f, xi, kinds, arr["w"], arr["v"], arr["theta"], arr["w_slope"],
                              arr["v_slope"], field)


def write_modes(modal: "_core.ModalBridge", path: PathLike) -> Path:
    """Writes a ModalBridge as a mode-set file (CSV or JSON by suffix); :func:`read_modes` reads it
    back to the same numbers (17 significant digits)."""
    path = Path(path)
    modal.validate()
    f, xi, x = modal.frequencies_hz, modal.damping_ratios, modal.x
    w, v, th, ws, vs = modal.w, modal.v, modal.theta, modal.w_slope, modal.v_slope
    slopes = ws.size > 0 and (np.abs(ws).max() > 0 or np.abs(vs).max() > 0)
    kinds = modal.kinds or [""] * modal.modes
    r = repr
    if path.suffix.lower() == ".json":
        modes = []
        for n in range(modal.modes):
            m = {"frequency_hz": float(f[n]), "damping_ratio": float(xi[n]), "kind": kinds[n],
                 "w": w[:, n].tolist(), "v": v[:, n].tolist(), "theta": th[:, n].tolist()}
            if slopes:
                m["w_slope"], m["v_slope"] = ws[:, n].tolist(), vs[:, n].tolist()
            modes.append(m)
        path.write_text(json.dumps({"format": "tblad-modes", "version": 1, "x_m": x.tolist(),
                                    "modes": modes}))
    elif path.suffix.lower() == ".csv":
        with path.open("w", newline="") as fh:
            fh.write("# tblad mode set, version 1: mass-normalised shapes per unit modal coordinate;\n"
                     "# x_m in m; w, v (z up, y left) in m; theta (about +x) in rad; slopes dw/dx, dv/dx\n")
            wr = csv.writer(fh, lineterminator="\n")
            head = ["mode", "frequency_hz", "damping_ratio", "kind", "x_m", "w", "v", "theta"]
            wr.writerow(head + (["w_slope", "v_slope"] if slopes else []))
            for n in range(modal.modes):
                for i in range(x.size):
                    row = [n + 1, r(float(f[n])), r(float(xi[n])), kinds[n], r(float(x[i])),
                           r(float(w[i, n])), r(float(v[i, n])), r(float(th[i, n]))]
                    if slopes:
                        row += [r(float(ws[i, n])), r(float(vs[i, n]))]
                    wr.writerow(row)
    else:
        raise ValueError(f"{path}: mode-set files are .csv or .json")
    return path


def mode_table(model: Union[BridgeModel, "_core.ModalBridge"]) -> List[Dict[str, Any]]:
    """One row per mode: number (from 1), frequency (Hz), kind, damping ratio and, for a frame
    model, the kinetic-energy shares by group."""
    modal = model.modal if isinstance(model, BridgeModel) else model
    shares = model.modes.energy_shares if isinstance(model, BridgeModel) and model.modes is not None else None
    kinds = modal.kinds or [""] * modal.modes
    rows = []
    for n in range(modal.modes):
        row = {"mode": n + 1, "frequency_hz": float(modal.frequencies_hz[n]), "kind": kinds[n],
               "damping_ratio": float(modal.damping_ratios[n])}
        if shares is not None:
            row["energy_shares"] = {k: round(float(shares[n, j]), 4) for j, k in
                                    enumerate(("vertical", "lateral", "torsional", "longitudinal", "pier"))}
        rows.append(row)
    return rows


# ------------------------------------------------------------------------------------------------
# static and moving loads


def static_deflection(frame: "_core.FrameBridge", axle_offsets_m: Sequence[float],
                      axle_loads_n: Sequence[float], *, record_x_m: Optional[Sequence[float]] = None,
                      step_m: float = 0.05, load_y_m: float = 0.0) -> Dict[str, Any]:
    """Largest static deflection (m, down +) at each recording point (default: every mid-span) of
    the train parked anywhere on the bridge: the first axle is placed from x = 0 to x = L + train
    length in steps of ``step_m``; each position's deflection is Σ P_k·influence(x_k) from the
    frame's exact influence lines (Maxwell–Betti). Returns ``{"record_x_m", "max_deflection_m",
    "first_axle_x_m"}`` (the worst position per point)."""
    off = np.asarray(axle_offsets_m, float)
    P = np.asarray(axle_loads_n, float)
    if off.shape != P.shape or off.ndim != 1 or off.size == 0:
        raise ValueError("axle_loads_n: must have one load per axle offset")
    if not step_m > 0:
        raise ValueError(f"step_m: must be > 0, got {step_m}")
    L = frame.length
    if record_x_m is None:
        sx = np.asarray(frame.support_x)
        record_x_m = 0.5 * (sx[:-1] + sx[1:])
    rec = [float(v) for v in record_x_m]
    pos = np.arange(0.0, L + off.max() + step_m, step_m)
    qx = (pos[:, None] - off[None, :])
    on = (qx >= 0) & (qx <= L)
    uq, inv = np.unique(np.where(on, qx, -1.0), return_inverse=True)
    infl = np.asarray(frame.deflection_influence(rec, 0.0, [float(v) for v in uq], float(load_y_m)))
    infl[:, uq < 0] = 0.0
    d = (infl[:, inv.reshape(qx.shape)] * P[None, None, :]).sum(axis=2)  # (records, positions)
    k = d.argmax(axis=1)
    return {"record_x_m": np.asarray(rec), "max_deflection_m": d[np.arange(len(rec)), k],
            "first_axle_x_m": pos[k]}


def _newmark(dt_s: float, gamma: float, beta: float) -> "_core.NewmarkOptions":
    o = _core.NewmarkOptions()
    o.dt, o.gamma, o.beta = float(dt_s), float(gamma), float(beta)
    return o


def _mid_spans(support_x) -> np.ndarray:
    sx = np.asarray(support_x, float)
    return 0.5 * (sx[:-1] + sx[1:])


def moving_load_modal(modal: "_core.ModalBridge", *, axle_offsets_m: Sequence[float],
                      axle_loads_n: Sequence[float], speed_m_s: float, x_start_m: float = 0.0,
                      load_y_m: float = 0.0, record_x_m: Sequence[float], record_y_m: float = 0.0,
                      dt_s: float = 1e-3, t_end_s: Optional[float] = None, gamma: float = 0.5,
                      beta: float = 0.25):
    """Constant axle forces (downward, at lateral position ``load_y_m``) across a ModalBridge, each
    mode integrated by Newmark as its own oscillator (C++). Returns a
    :class:`tblad.moving_load.MovingLoadResult` (deflection and acceleration positive down, m and
    m/s², at ``record_x_m``; ``dofs`` = modes)."""
    from .moving_load import MovingLoadResult

    rec = _core.run_modal_moving_load(modal, [float(v) for v in axle_offsets_m],
                                      [float(v) for v in axle_loads_n], float(speed_m_s),
                                      float(x_start_m), float(load_y_m), _newmark(dt_s, gamma, beta),
                                      -1.0 if t_end_s is None else float(t_end_s),
                                      [float(v) for v in record_x_m], float(record_y_m))
    return MovingLoadResult(time=np.asarray(rec.times), deflection=np.asarray(rec.deflection),
                            acceleration=np.asarray(rec.acceleration),
                            record_x=np.asarray(record_x_m, float), dofs=rec.dofs, steps=rec.steps,
                            wall_s=rec.wall_seconds)


def moving_load_frame(frame: "_core.FrameBridge", *, axle_offsets_m: Sequence[float],
                      axle_loads_n: Sequence[float], speed_m_s: float, rayleigh_alpha: float,
                      rayleigh_beta: float, x_start_m: float = 0.0, load_y_m: float = 0.0,
                      record_x_m: Optional[Sequence[float]] = None, record_y_m: float = 0.0,
                      dt_s: float = 1e-3, t_end_s: Optional[float] = None, gamma: float = 0.5,
                      beta: float = 0.25):
    """The same run on the full frame model with C = αM + βK (C++ Newmark, effective stiffness
    factorised once). ``record_x_m`` defaults to every mid-span."""
    from .moving_load import MovingLoadResult

    if record_x_m is None:
        record_x_m = _mid_spans(frame.support_x)
    rec = _core.run_frame_moving_load(frame, [float(v) for v in axle_offsets_m],
                                      [float(v) for v in axle_loads_n], float(speed_m_s),
                                      float(x_start_m), float(load_y_m), float(rayleigh_alpha),
                                      float(rayleigh_beta), _newmark(dt_s, gamma, beta),
                                      -1.0 if t_end_s is None else float(t_end_s),
                                      [float(v) for v in record_x_m], float(record_y_m))
    return MovingLoadResult(time=np.asarray(rec.times), deflection=np.asarray(rec.deflection),
                            acceleration=np.asarray(rec.acceleration),
                            record_x=np.asarray(record_x_m, float), dofs=rec.dofs, steps=rec.steps,
                            wall_s=rec.wall_seconds)


# ------------------------------------------------------------------------------------------------
# section estimate


def box_girder_section(*, depth_m: float, top_width_m: float, top_thickness_m: float,
                       bottom_width_m: float, bottom_thickness_m: float, web_thickness_m: float,
                       density_kg_per_m3: float) -> Dict[str, float]:
    """Properties of a single-cell box with vertical webs (outer faces at ±bottom_width/2) between
    a top slab over the whole deck width (cantilevers included) and a bottom slab over the whole
    bottom width (under the webs too):
    A, the centroid height above the soffit, Iy (vertical bending, about the horizontal centroidal
    axis), Iz (lateral bending), J (Bredt's 4A₀²/∮ds/t for the cell plus Σb·t³/3 of the two
    cantilevers) and the mass ρA and polar mass ρ(Iy + Iz) per length. Fillets, tapers and the
    reinforcement are ignored (docs/bridge.md)."""
    H, B, tt, b, tb, tw = (float(v) for v in (depth_m, top_width_m, top_thickness_m, bottom_width_m,
                                               bottom_thickness_m, web_thickness_m))
    for name, val in (("depth_m", H), ("top_width_m", B), ("top_thickness_m", tt),
                      ("bottom_width_m", b), ("bottom_thickness_m", tb), ("web_thickness_m", tw)):
        if not val > 0:
            raise ValueError(f"{name}: must be > 0, got {val}")
    if not (b <= B and tt + tb < H and 2 * tw < b):
        raise ValueError("box_girder_section: need bottom_width <= top_width, slabs thinner than the "
                         "depth, webs narrower than half the bottom width")
    hw = H - tt - tb
    parts = [  # (area, z centroid, own Iy, own Iz, y offset): top slab, bottom slab, the two webs
        (B * tt, H - tt / 2, B * tt ** 3 / 12, tt * B ** 3 / 12, 0.0),
        (b * tb, tb / 2, b * tb ** 3 / 12, tb * b ** 3 / 12, 0.0),
        (tw * hw, tb + hw / 2, tw * hw ** 3 / 12, hw * tw ** 3 / 12, (b - tw) / 2),
        (tw * hw, tb + hw / 2, tw * hw ** 3 / 12, hw * tw ** 3 / 12, -(b - tw) / 2),
    ]
    A = sum(p[0] for p in parts)
    zc = sum(p[0] * p[1] for p in parts) / A
    Iy = sum(p[2] + p[0] * (p[1] - zc) ** 2 for p in parts)
    Iz = sum(p[3] + p[0] * p[4] ** 2 for p in parts)
    a0_w, a0_h = b - tw, H - tt / 2 - tb / 2  # cell centre-lines
    J = 4 * (a0_w * a0_h) ** 2 / (2 * a0_h / tw + a0_w / tt + a0_w / tb) + 2 * ((B - b) / 2) * tt ** 3 / 3
    rho = float(density_kg_per_m3)
    return {"A_m2": A, "centroid_above_soffit_m": zc, "Iy_m4": Iy, "Iz_m4": Iz, "J_m4": J,
            "mass_kg_per_m": rho * A, "polar_mass_kgm2_per_m": rho * (Iy + Iz)}


# ------------------------------------------------------------------------------------------------
# plots and the command


def plot_modes(model: BridgeModel, out_dir: PathLike, *, points_per_station: int = 4) -> List[Path]:
    """One PNG per mode: vertical w, lateral v and torsion θ along the deck (per unit modal
    coordinate of the mass-normalised mode), supports marked. Returns the paths."""
    from .plots import _plt

    plt = _plt()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    mb = model.modal
    xs = np.linspace(mb.x_begin, mb.x_end, max(2, points_per_station * (mb.x.size - 1) + 1))
    W = np.array([mb.w_at(x) for x in xs])
    V = np.array([mb.v_at(x) for x in xs])
    T = np.array([mb.theta_at(x) for x in xs])
    supports = list(model.frame.support_x) if model.frame is not None else []
    paths = []
    kinds = mb.kinds or [""] * mb.modes
    for n in range(mb.modes):
        fig, axs = plt.subplots(3, 1, figsize=(8, 6), sharex=True)
        scale = max(np.abs(W[:, n]).max(), np.abs(V[:, n]).max(), np.abs(T[:, n]).max())  # θ × 1 m
        for ax, data, lab in zip(axs, (W[:, n], V[:, n], T[:, n]),
                                 ("vertical w (m/√kg, up +)", "lateral v (m/√kg, left +)",
                                  "torsion θ (rad/√kg)")):
            if np.abs(data).max() < 1e-8 * scale:  # round-off of a decoupled motion: show none
                data = np.zeros_like(data)
                ax.text(0.01, 0.85, "no motion (decoupled)", transform=ax.transAxes, fontsize=8)
            ax.plot(xs, data, lw=1.2)
            ax.axhline(0.0, color="0.6", lw=0.6)
            for s in supports:
                ax.axvline(s, color="0.7", lw=0.6, ls="--")
            ax.set_ylabel(lab, fontsize=8)
            ax.grid(True, alpha=0.3)
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 2))
        axs[-1].set_xlabel("x along the bridge (m)")
        axs[0].set_title(f"mode {n + 1}: {mb.frequencies_hz[n]:.3f} Hz, {kinds[n]}, "
                         f"ξ = {100 * mb.damping_ratios[n]:.2f} %")
        fig.tight_layout()
        p = out / f"mode_{n + 1:02d}.png"
        fig.savefig(p, dpi=110)
        plt.close(fig)
        paths.append(p)
    return paths


def main_modes(argv: Sequence[str]) -> int:
    """tblad modes CASE: the bridge's mode table (number, frequency, kind, damping ratio), with
    mode-shape plots and the mode set (modes.csv) under --out."""
    p = argparse.ArgumentParser(
        prog="tblad modes", description=main_modes.__doc__,
        epilog="writes OUT/mode_NN.png, modes.csv (readable as a mode-set input) and modes.json (last), "
               "the folder whole; an existing one is replaced only with --overwrite, never one that "
               "holds an input")
    p.add_argument("case", type=Path, help="a case file with a \"bridge\" key, or a bridge file")
    p.add_argument("--out", default="out/modes", help="output folder (default out/modes)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing modes folder")
    p.add_argument("--json", action="store_true", help="print the table as JSON")
    a = p.parse_args(list(argv))
    from . import output

    # where the files go is settled before the model is built; a folder that holds one of the
    # inputs (a mode file, the case) is refused
    inputs = output.case_input_files(a.case) if a.case.is_file() else []
    out = output.check_output_folder(a.out, inputs=inputs, overwrite=a.overwrite, kind="modes")
    model = build(a.case)
    rows = mode_table(model)
    summary = {"case": str(a.case), "modes": rows}
    if model.rayleigh is not None:
        summary["rayleigh_alpha_1_s"], summary["rayleigh_beta_s"] = model.rayleigh
    if model.frame is not None:
        summary["dofs"] = model.frame.dofs

    def write(tmp: Path) -> None:
        plot_modes(model, tmp)
        write_modes(model.modal, tmp / "modes.csv")
        output.atomic_write_json(tmp / "modes.json", summary)

    output.replace_folder(out, write, overwrite=a.overwrite, kind="modes", inputs=inputs)
    if a.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"{'mode':>4}  {'f (Hz)':>9}  {'kind':<12}  {'damping (%)':>11}")
        for r in rows:
            print(f"{r['mode']:>4}  {r['frequency_hz']:>9.3f}  {r['kind']:<12}  "
                  f"{100 * r['damping_ratio']:>11.3f}")
        if model.rayleigh is not None:
            print(f"Rayleigh: alpha = {model.rayleigh[0]:.4f} 1/s, beta = {model.rayleigh[1]:.4e} s")
    logging.getLogger("tblad").info("wrote the mode plots, modes.csv and modes.json in %s", out)
    return 0
