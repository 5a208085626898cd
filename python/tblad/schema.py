"""The case file's schema: one set of pydantic models of every section, validated once, at the boundary.

A case (after its ``{"file": ...}`` references are resolved and their overrides merged, see
:func:`tblad.case_study.load_case`) is checked here against :class:`Case`; a standalone section
file (``tblad modes BRIDGE``, ``tblad.track.build_track(path)``) against its section's model
(:data:`SECTIONS`). The readers (``bridge.py``, ``track.py``, ``vehicle.py``,
``irregularity/definition.py``, ``case_study.build_case``) then take the validated data and keep
only the checks that need computation (the cars' overlap from the vehicle's geometry, the step
count, the sample sizes, a band against a spectrum's range, ...).

Rules (docs/case_file.md): strict types (``2.7`` is no integer, ``"3"`` no number, ``true`` no
number), numbers finite, ranges and choices as documented, unknown keys refused with the nearest
valid name, keys starting with ``_`` are comments, a renamed key refused with its new name. Every
error is one ``ValueError`` line naming the field's place in the case file (``train.cars``,
``tracks.ladder.fastener.vertical.k_n_per_m``, ``bridge.spans_m[1]``) and what is allowed.

The key-spelling convention: a key ends with its unit, lower case: a product of symbols written
together (``kgm2``, ``nm``, ``ns``), a quotient with ``_per_`` (``n_per_m``, ``kg_per_m3``,
``m_per_s2``, ``nm_per_rad``), ``pa`` for pascal, ``kmh`` for km/h (the one compound symbol),
no suffix for a dimensionless number. The exported JSON Schemas (:func:`schema_files`) are
``docs/case_file.schema.json`` and ``docs/section_file.schema.json``, written by
``tools/export_schema.py``.
"""
import json
from typing import Annotated, Any, Callable, ClassVar, Dict, List, Literal, Mapping, Optional, Union

from pydantic import (BaseModel, BeforeValidator, ConfigDict, Discriminator, Field, Tag, TypeAdapter,
                      ValidationError, WrapValidator, model_validator)
from pydantic_core import PydanticCustomError

from ._names import did_you_mean
from .irregularity.psd import COMPONENTS
from .irregularity.roughness import ROUGHNESS_SPECTRA

__all__ = ["Case", "Run", "Train", "Track", "LadderTrack", "SlabTrack", "DeckTrack", "TRACK_TYPES",
           "ContactGeometry", "Bridge", "FrameBridge", "ModeSetBridge", "Vehicle", "Irregularity", "SECTIONS",
           "RENAMED", "validate", "json_schema", "section_file_schema", "schema_files", "JSON_SCHEMA_DRAFT"]

JSON_SCHEMA_DRAFT = "https://json-schema.org/draft/2020-12/schema"
#: Keys every object may hold besides its fields: comments (``_...``) and the ``$schema`` an editor reads.
_COMMENT_KEYS = {"patternProperties": {"^_": {"description": "a comment (any value), ignored"},
                                       "^\\$schema$": {"type": "string", "description": "the JSON Schema "
                                                        "this object follows (for editors), ignored"}}}


# ------------------------------------------------------------------------------------------------
# scalar types: each states in its errors what is allowed


def _allowed(phrase: str) -> WrapValidator:
    """Errors of the wrapped type as one ``must be <phrase>, got <value>``."""
    def wrap(value: Any, handler: Callable[[Any], Any]) -> Any:
        try:
            return handler(value)
        except ValidationError:
            raise PydanticCustomError("tblad_value", "must be {allowed}, got {got}",
                                      {"allowed": phrase, "got": repr(value)}) from None
    return WrapValidator(wrap)


def _range_text(gt=None, ge=None, lt=None, le=None) -> str:
    if (gt is not None or ge is not None) and (lt is not None or le is not None):
        lo = f"({gt:g}" if gt is not None else f"[{ge:g}"
        hi = f"{lt:g})" if lt is not None else f"{le:g}]"
        return f" in {lo}, {hi}"
    for op, v in ((">", gt), (">=", ge), ("<", lt), ("<=", le)):
        if v is not None:
            return f" {op} {v:g}"
    return ""


def Num(description: str, *, gt=None, ge=None, lt=None, le=None, auto: bool = False, rigid: bool = False):
    """A finite number (an integer is accepted and read as a float; a boolean or a string is not),
    optionally bounded, optionally also ``"auto"`` (computed, see the description) or ``"rigid"``."""
    base = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=gt, ge=ge, lt=lt, le=le)]
    phrase = "a finite number" + _range_text(gt, ge, lt, le)
    if auto:
        base = Union[base, Literal["auto"], None]
        phrase += " or 'auto'"
    if rigid:
        base = Union[base, Literal["rigid"]]
        phrase = "a number" + _range_text(gt, ge, lt, le) + " or 'rigid'"
    return Annotated[base, _allowed(phrase), Field(description=description)]


def Int(description: str, *, ge=None, le=None):
    """An integer (``2.0``, ``true`` and ``"2"`` are not)."""
    phrase = "an integer" + _range_text(ge=ge, le=le) if le is None or ge is None \
        else f"an integer in {ge}..{le}"
    return Annotated[Annotated[int, Field(strict=True, ge=ge, le=le)], _allowed(phrase),
                     Field(description=description)]


def Choice(description: str, *values: str):
    names = [repr(v) for v in values]
    phrase = " or ".join(names) if len(names) <= 2 else "one of " + ", ".join(names)
    return Annotated[Literal[values], _allowed(phrase), Field(description=description)]


def Bool(description: str):
    return Annotated[Annotated[bool, Field(strict=True)], _allowed("true or false"),
                     Field(description=description)]


def Text(description: str, *, nonempty: bool = False, nullable: bool = False):
    t = Annotated[str, Field(strict=True, min_length=1 if nonempty else None)]
    what = "a non-empty string" if nonempty else "a string"
    if nullable:
        t, what = Optional[t], what + " or null"
    return Annotated[t, _allowed(what), Field(description=description)]


def _list_check(phrase: str, *, length: Optional[int] = None, nonempty: bool = False) -> BeforeValidator:
    def check(v: Any) -> Any:
        if not isinstance(v, list) or (length is not None and len(v) != length) or (nonempty and not v):
            raise PydanticCustomError("tblad_value", "must be {allowed}, got {got}",
                                      {"allowed": phrase, "got": repr(v)})
        return v
    return BeforeValidator(check)


def NumList(description: str, *, gt=None, ge=None, le=None, length: Optional[int] = None,
            nonempty: bool = False):
    """A list of finite numbers (an error in an entry names it: ``spans_m[1]``)."""
    item = Num("", gt=gt, ge=ge, le=le)
    what = (f"{length} " if length else "a non-empty list of " if nonempty else "a list of ") + \
        "finite numbers" + _range_text(gt, ge, None, le)
    n = {"min_length": length, "max_length": length} if length else {"min_length": 1} if nonempty else {}
    return Annotated[List[item], _list_check(what, length=length, nonempty=nonempty),
                     Field(description=description, **n)]


def _pair_check(what: str, positive: bool) -> BeforeValidator:
    def check(v: Any) -> Any:
        ok = isinstance(v, list) and len(v) == 2 and all(
            isinstance(e, (int, float)) and not isinstance(e, bool) and e == e and abs(e) != float("inf")
            for e in v)
        if not ok or not v[1] > v[0] or (positive and not v[0] > 0):
            cond = "0 < first < second" if positive else "first < second"
            raise PydanticCustomError("tblad_value", "must be {allowed}, got {got}",
                                      {"allowed": f"{what} with {cond}", "got": repr(v)})
        return v
    return BeforeValidator(check)


def Pair(description: str, what: str, *, positive: bool):
    """Two finite increasing numbers (``[lambda_min, lambda_max]``, ``[x_start, x_end]``)."""
    item = Annotated[float, Field(strict=True, allow_inf_nan=False)]
    return Annotated[List[item], _pair_check(what, positive),
                     Field(description=description, min_length=2, max_length=2)]


def Table(description: str, columns: str):
    """Rows of two finite numbers (a tabulated spectrum; what it must be beyond that, e.g. monotonic
    or on the standard's band centres, is checked by its reader)."""
    row = Annotated[List[Annotated[float, Field(strict=True, allow_inf_nan=False)]],
                    Field(min_length=2, max_length=2), _allowed(f"two numbers [{columns}], both finite")]
    return Annotated[List[row], _list_check(f"a list of rows [{columns}]"),
                     Field(description=description)]


# ------------------------------------------------------------------------------------------------
# the objects: unknown keys refused (with the nearest valid name), comments allowed


class Section(BaseModel):
    """An object of the case file: only its fields, plus comments (keys starting with ``_``)."""

    model_config = ConfigDict(extra="forbid", strict=True, populate_by_name=False,
                              json_schema_extra=_COMMENT_KEYS)
    #: old key → new key: the old spelling is an error naming the new one, not an alias.
    _renamed: ClassVar[Dict[str, str]] = {}
    #: key → why it is not allowed here (``"only for type 'slab'"``).
    _not_here: ClassVar[Dict[str, str]] = {}
    _noun: ClassVar[str] = "field(s)"

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data: Any) -> Any:
        if not isinstance(data, Mapping):
            raise PydanticCustomError("tblad_value", "must be an object, got {got}",
                                      {"got": type(data).__name__})
        allowed = [f.alias or name for name, f in cls.model_fields.items()]
        out, unknown = {}, []
        for k, v in data.items():
            if not isinstance(k, str):
                raise PydanticCustomError("tblad_value", "keys must be strings, got {got}", {"got": repr(k)})
            if k.startswith("_") or (k == "$schema" and k not in allowed):
                continue
            if k in allowed:
                out[k] = v
            elif k in cls._renamed:
                new = cls._renamed[k]
                raise PydanticCustomError("tblad_at", "was renamed to {new} (the key-spelling convention "
                                          "of docs/case_file.md)", {"field": k, "new": new})
            elif k in cls._not_here:
                raise PydanticCustomError("tblad_at", "{why}", {"field": k, "why": cls._not_here[k]})
            else:
                unknown.append(k)
        if unknown:
            unknown.sort()
            raise PydanticCustomError(
                "tblad_value", "unknown " + cls._noun + " {unknown}{hint}; allowed: {allowed}",
                {"unknown": repr(unknown), "hint": did_you_mean(unknown, allowed), "allowed": repr(sorted(allowed))})
        return out


def _at(field: str, message: str) -> PydanticCustomError:
    """An error of a model-level check, put at ``<model>.<field>``."""
    return PydanticCustomError("tblad_at", "{why}", {"field": field, "why": message})


def _also(**rules: Any) -> ConfigDict:
    """A model's JSON Schema with the rules its model-level checks apply (``oneOf`` of required
    keys, ...), so that an editor refuses what the model refuses."""
    return ConfigDict(json_schema_extra={**_COMMENT_KEYS, **rules})


def _one_of(*keys: str) -> List[Dict[str, Any]]:
    return [{"required": [k]} for k in keys]


def _named_entries(v: Any) -> Any:
    """A table of named entries (``piers``, ``bearing_types``): its comment keys dropped."""
    if not isinstance(v, Mapping):
        raise PydanticCustomError("tblad_value", "must be an object of named entries, got {got}",
                                  {"got": type(v).__name__})
    return {k: x for k, x in v.items() if not str(k).startswith("_")}


def Named(item, description: str):
    return Annotated[Dict[str, item], BeforeValidator(_named_entries),
                     Field(description=description, json_schema_extra=_COMMENT_KEYS)]


_TAG = "\u00a7"  # marks a union's tag in an error's location (it is no key of the file)


def _tagged(tag_of: Callable[[Any], Optional[str]], field: str, allowed: str, *variants):
    """A union told apart by ``tag_of(data)`` (a discriminated union: a new variant is one more
    model and one more tag). An unknown tag is an error at ``<place>.<field>``."""
    members = tuple(Annotated[m, Tag(_TAG + t)] for t, m in variants)

    by_class = {m: t for t, m in variants if isinstance(m, type) and issubclass(m, BaseModel)}

    def tag(v: Any) -> Optional[str]:
        t = by_class.get(type(v)) if isinstance(v, BaseModel) else tag_of(v)
        return None if t is None else _TAG + t
    return Annotated[Union[members], Discriminator(
        tag, custom_error_type="tblad_tag", custom_error_message="tag",
        custom_error_context={"field": field, "allowed": allowed})]


# ------------------------------------------------------------------------------------------------
# run and train


class HertzCreep(Section):
    """The hertz-creep contact's parameters (``run.hertz``), defaults in ``tblad._core.HertzCreepParams``."""

    conicity: Num("equivalent conicity lambda of the conical tread (-), default 0.05", gt=0) = None
    friction: Num("wheel-rail friction coefficient mu (-), default 0.3", gt=0) = None
    wheel_radius_m: Num("nominal wheel rolling radius r0 (m), default 0.42", gt=0) = None
    young_pa: Num("Young's modulus of wheel and rail E (Pa), default 2.06e11", gt=0) = None
    poisson: Num("Poisson's ratio of wheel and rail (-), in [0, 0.5] (Kalker's table), default 0.3",
                 ge=0, le=0.5) = None
    rail_profile_radius_m: Num("rail head's transverse profile radius (m), default 0.3", gt=0) = None
    flange_clearance_m: Num("lateral wheelset play before the flange touches (m), default 0.01", ge=0) = None
    flange_stiffness_n_per_m: Num("lateral stiffness of the flange contact (N/m), default 1e8", ge=0) = None
    gravitational_stiffness: Bool("include the gravitational stiffness of the conical tread, default true") = None
    spin: Bool("include the spin creepage (Kalker's f23, f33: its lateral creep force and spin moment), "
               "default false") = None
    _renamed = {"wheel_radius": "wheel_radius_m", "young": "young_pa",
                "rail_profile_radius": "rail_profile_radius_m", "flange_clearance": "flange_clearance_m",
                "flange_stiffness": "flange_stiffness_n_per_m"}
    _noun = "parameter(s)"

    #: JSON key → HertzCreepParams attribute
    CORE: ClassVar[Dict[str, str]] = {"conicity": "conicity", "friction": "friction",
                                      "wheel_radius_m": "wheel_radius", "young_pa": "young",
                                      "poisson": "poisson", "rail_profile_radius_m": "rail_profile_radius",
                                      "flange_clearance_m": "flange_clearance",
                                      "flange_stiffness_n_per_m": "flange_stiffness",
                                      "gravitational_stiffness": "gravitational_stiffness",
                                      "spin": "spin"}


class ContactGeometry(Section):
    """Wheel and rail profiles for the hertz-creep law (``run.contact_geometry``; docs/contact_geometry.md):
    a rigid contact search gives the table of rolling radii, contact angles and curvatures the law reads."""

    wheel: Choice("wheel profile: 's1002' (EN 13715)", "s1002")
    rail: Choice("rail profile: 'uic60' (60E1, EN 13674-1)", "uic60")
    rail_inclination: Num("rail inclination (-, tan of the cant angle; 0.025 = 1:40, 0.05 = 1:20), in "
                          "[0, 0.1], default 1/40", ge=0, le=0.1) = None
    gauge_m: Num("track gauge (m), measured gauge_depth_m below the top of rail, default 1.435", gt=0) = None
    gauge_depth_m: Num("depth below the top of rail at which the gauge is measured (m, down +), "
                       "default 0.014") = None
    flange_back_spacing_m: Num("distance between the wheels' inner faces (m), default 1.360", gt=0) = None
    rolling_circle_offset_m: Num("nominal rolling circle from the wheel's inner face (m, outwards +), "
                                 "default 0.070") = None
    y_max_m: Num("the table covers the wheelset's lateral displacement +-y_max_m (m), default 0.012",
                 gt=0) = None
    y_step_m: Num("the table's step in y (m), dividing y_max_m into 2 .. 2000 steps, default 1e-4", gt=0) = None
    flange_clearance_m: Num("the flange spring acts beyond this lateral displacement (m), >= 0, default "
                            "y_max_m", ge=0) = None


class Run(Section):
    """The run's options (docs/case_file.md, ``run`` fields)."""

    speed_kmh: Num("train speed (km/h), > 0, default 80; --speed overrides", gt=0) = None
    dt_s: Num("Newmark time step (s), > 0, default 0.001", gt=0) = None
    contact: Choice("wheel-rail contact law, default 'corresponding'", "corresponding", "hertz-creep") = None
    hertz: Optional[HertzCreep] = Field(None, description="hertz-creep contact parameters")
    contact_geometry: Optional[ContactGeometry] = Field(
        None, description="hertz-creep: wheel/rail profiles for the contact geometry instead of the "
        "conical tread, e.g. {'wheel': 's1002', 'rail': 'uic60', 'rail_inclination': 0.025} "
        "(docs/contact_geometry.md)")
    start_gap_m: Num("the front wheelset starts this far before the bridge (m), > 0, default 1", gt=0) = None
    end_gap_m: Num("the run ends when the last wheelset is this far past the bridge (m), > 0, default 1",
                   gt=0) = None
    force_tolerance_n: Num("hertz-creep: per-step Newton tolerance on the wheel forces (N), > 0, "
                           "default 0.1", gt=0) = None
    gap_tolerance_m: Num("corresponding: per-step tolerance on the wheel-rail gap (m), > 0, default 1e-11",
                         gt=0) = None
    flexibility_window_m: Num("reach of the precomputed track flexibility between wheels (m), > 0, "
                              "default 10", gt=0) = None
    max_iterations: Int("per-step solves of the contact iteration before the step counts as not "
                        "converged, default 50", ge=1) = None
    substep_levels: Int("a step whose contact iteration does not converge is retried as two steps of "
                        "dt/2, each retried likewise, down to dt/2^levels; only a step that fails at "
                        "every level counts as unconverged; 0 .. 8, default 2 (0: no retry)", ge=0, le=8) = None
    gravity_m_per_s2: Num("gravitational acceleration g (m/s^2, acting downwards), > 0, default 9.81: "
                          "the one g of the run (vehicles and track)", gt=0) = None
    record_every: Int("record every n-th step, default 1", ge=1) = None
    on_nonconvergence: Choice("'stop': an unconverged step stops the run; 'continue': it is recorded, "
                              "default 'stop'", "stop", "continue") = None
    contact_rate: Choice("the contact channels' rates: backward difference or Newmark's, default "
                         "'backward'", "backward", "newmark") = None
    max_steps: Int("the most time steps the run may take, default 5000000", ge=1) = None
    newmark_gamma: Num("Newmark's gamma (-), 0.5 .. 1, with beta = (gamma + 1/2)^2/4 (the unconditionally "
                       "stable member of the family that damps the highest frequencies most); default "
                       "0.5 (trapezoidal) for hertz-creep, 0.51 for corresponding, whose rigid contact "
                       "otherwise lets a ringing at half the sampling rate grow (docs/model.md)",
                       ge=0.5, le=1.0) = None
    comment: Text("free text, ignored", nullable=True) = None
    description: Text("free text, ignored", nullable=True) = None
    _renamed = {"gravity_ms2": "gravity_m_per_s2"}


class Train(Section):
    """Identical cars in a row."""

    cars: Int("number of cars, default 6", ge=1) = None
    car_length_m: Num("distance between the reference points (centres) of consecutive cars (m), > 0, "
                      "default 22.5", gt=0) = None


# ------------------------------------------------------------------------------------------------
# irregularity (docs/irregularity.md)


class Roughness(Section):
    model_config = _also(**{"if": {"properties": {"spectrum": {"const": "table"}}},
                            "then": {"required": ["table"]}, "else": {"not": {"required": ["table"]}}})
    spectrum: Choice("roughness level spectrum", *sorted(ROUGHNESS_SPECTRA), "table")
    table: Table("with spectrum 'table': consecutive 1/3-octave bands, rows [wavelength (m), level "
                 "(dB re 1 um)]", "lambda_m, level_db") = None
    band_m: Pair("[lambda_min, lambda_max] of the roughness (m), default [0.05, 1.0] clipped to the "
                 "spectrum", "[lambda_min, lambda_max] in m", positive=True) = None
    dx_m: Num("roughness sample spacing (m), default 0.005; <= lambda_min/4", gt=0) = None
    offset_db: Num("level offset added to the spectrum (dB), default 0") = None
    seed: Int("seed of the per-rail streams, default the irregularity's seed", ge=0) = None

    @model_validator(mode="after")
    def _table(self):
        if self.spectrum == "table" and self.table is None:
            raise _at("table", "required with \"spectrum\": \"table\" (rows [wavelength_m, level_db] of "
                      "consecutive one-third-octave bands, dB re 1 um)")
        if self.spectrum != "table" and self.table is not None:
            raise _at("table", f"only with \"spectrum\": \"table\" (the spectrum is {self.spectrum!r})")
        return self


_COMPONENT_NAMES = tuple(COMPONENTS)


def _components_check(v: Any) -> Any:
    if not isinstance(v, list) or not v or len(set(map(str, v))) != len(v) or \
            any(c not in _COMPONENT_NAMES for c in v):
        raise PydanticCustomError("tblad_value", "must be {allowed}, got {got}",
                                  {"allowed": f"a non-empty list of distinct names from {list(_COMPONENT_NAMES)}",
                                   "got": repr(v)})
    return v


class _Geometry(Section):
    dx_m: Num("sample spacing (m), > 0, default 0.05", gt=0) = None
    x_range_m: Pair("[x_start, x_end] (m), used only when the caller passes no range",
                    "[x_start, x_end] in m", positive=False) = None
    roughness: Optional[Roughness] = Field(None, description="short-wave rail roughness, one sample per rail")
    comment: Text("free text, ignored", nullable=True) = None
    description: Text("free text, ignored", nullable=True) = None


class _Random(_Geometry):
    seed: Int("seed of the random phases", ge=0)
    band_m: Pair("[lambda_min, lambda_max] sampled (m), default [1, 80] ([2, 80] for china_ballastless)",
                 "[lambda_min, lambda_max] in m", positive=True) = None
    components: Annotated[List[Literal[_COMPONENT_NAMES]], BeforeValidator(_components_check),
                          Field(description="components kept (default all; sato: ['vertical'])")] = None
    min_period_factor: Num("the sample's period is this times lambda_max, >= 2, default 32", ge=2) = None


class FraPsd(_Random):
    psd: Literal["fra"] = Field(description="FRA track classes")
    class_: Int("FRA track class", ge=1, le=6) = Field(alias="class")
    k: Num("FRA's safety factor k (-), default 0.25", gt=0) = None


class GermanPsd(_Random):
    psd: Literal["german"] = Field(description="the German high-speed spectra")
    level: Choice("irregularity level", "low", "high")


class ChinaBallastlessPsd(_Random):
    psd: Literal["china_ballastless"] = Field(description="TB/T 3352-2014 ballastless track")
    extrapolate: Bool("allow band_m beyond the standard's 2-200 m, default false") = None


class SatoPsd(_Random):
    psd: Literal["sato"] = Field(description="Sato's spectrum")
    A: Num("Sato's roughness coefficient A (m rad), default 4.15e-8", gt=0) = None


class TablePsd(_Geometry):
    model_config = _also(anyOf=_one_of(*COMPONENTS))
    psd: Literal["table"] = Field(description="tabulated PSDs")
    seed: Int("seed of the random phases", ge=0)
    band_m: Pair("[lambda_min, lambda_max] sampled (m), default [1, 80]", "[lambda_min, lambda_max] in m",
                 positive=True) = None
    min_period_factor: Num("the sample's period is this times lambda_max, >= 2, default 32", ge=2) = None
    freq_unit: Choice("the tables' spatial frequency unit", "1/m", "rad/m")
    units: Choice("the PSD's length unit (S in m^2 or mm^2 per frequency unit), default 'm'", "m", "mm") = None
    outside: Choice("outside the table: 'raise' or 'zero', default 'raise'", "raise", "zero") = None
    vertical: Table("vertical profile PSD, rows [frequency, S]", "frequency, S") = None
    alignment: Table("alignment PSD, rows [frequency, S]", "frequency, S") = None
    cross_level: Table("cross-level PSD, rows [frequency, S]", "frequency, S") = None
    gauge: Table("gauge PSD, rows [frequency, S]", "frequency, S") = None

    @model_validator(mode="after")
    def _one_table(self):
        if not any(getattr(self, c) is not None for c in _COMPONENT_NAMES):
            raise PydanticCustomError("tblad_value", "psd 'table' needs at least one of {names} as "
                                      "[[frequency, PSD], ...]", {"names": repr(list(_COMPONENT_NAMES))})
        return self


class Smooth(_Geometry):
    model_config = _also(anyOf=_one_of("psd", "none"))
    psd: Literal["none"] = Field(None, description="'none': a smooth track")
    none: Annotated[Literal[True], _allowed("true (a smooth track)")] = Field(None, description="true: a smooth track")


class Measured(_Geometry):
    measured_csv: Text("path of the measured profile CSV, relative to the case file's folder", nonempty=True)
    units: Choice("the CSV's length unit", "m", "mm") = None
    band_m: Pair("[lambda_min, lambda_max] of the band-pass filter (m); absent: no filtering",
                 "[lambda_min, lambda_max] in m", positive=True) = None
    filter_order: Int("order of the band-pass filter, default 4", ge=1, le=10) = None


IRREGULARITY_PSDS: Dict[str, type] = {"fra": FraPsd, "german": GermanPsd, "china_ballastless": ChinaBallastlessPsd,
                                      "sato": SatoPsd, "table": TablePsd}


def _irregularity_tag(v: Any) -> Optional[str]:
    if not isinstance(v, Mapping):
        return None
    if "measured_csv" in v:
        return "measured"
    if "none" in v or v.get("psd") == "none":
        return "none"
    p = v.get("psd")
    return p if isinstance(p, str) and p in IRREGULARITY_PSDS else None


def _one_head(v: Any) -> Any:
    if isinstance(v, Mapping):
        heads = [k for k in ("psd", "measured_csv", "none") if k in v]
        if len(heads) != 1 and not (set(heads) == {"psd", "none"} and v.get("psd") == "none"):
            raise PydanticCustomError("tblad_value", "expected exactly one of 'psd', 'measured_csv' or "
                                      "'none', got {got}", {"got": repr(heads or "none of them")})
    return v


Irregularity = Annotated[
    _tagged(_irregularity_tag, "psd", "one of " + ", ".join(repr(k) for k in (*IRREGULARITY_PSDS, "none")),
            *IRREGULARITY_PSDS.items(), ("none", Smooth), ("measured", Measured)),
    BeforeValidator(_one_head)]


# ------------------------------------------------------------------------------------------------
# track (docs/track.md): a discriminated union on "type"


class SpringDamper(Section):
    k_n_per_m: Num("stiffness (N/m), > 0", gt=0) = None
    c_ns_per_m: Num("viscous damping (N s/m), >= 0", ge=0) = None


class SoftSpringDamper(Section):
    k_n_per_m: Num("stiffness (N/m), >= 0", ge=0) = None
    c_ns_per_m: Num("viscous damping (N s/m), >= 0", ge=0) = None


_TIMOSHENKO_KEYS = ("area_m2", "shear_modulus_pa", "shear_coefficient_vertical", "shear_coefficient_lateral")


class Rail(Section):
    E_pa: Num("rail's Young's modulus (Pa), default 2.06e11", gt=0) = None
    I_vertical_m4: Num("second moment of area for vertical bending (m^4), default 3.217e-5", gt=0) = None
    I_lateral_m4: Num("second moment of area for lateral bending (m^4), default 5.24e-6", gt=0) = None
    mass_kg_per_m: Num("rail's mass per length (kg/m), default 60.64", gt=0) = None
    element_length_m: Num("rail element length (m), > 0 and <= fastener spacing / 2, default 0.15625",
                          gt=0) = None
    mass_kind: Choice("mass matrix, default 'consistent' ('lumped': HRZ)", "consistent", "lumped") = None
    beam: Choice("beam theory, default 'euler'", "euler", "timoshenko") = None
    area_m2: Num("Timoshenko only: cross-section area (m^2), default 7.67e-3", gt=0) = None
    shear_modulus_pa: Num("Timoshenko only: shear modulus G (Pa); 'auto' = E/(2(1 + 0.3))", gt=0,
                          auto=True) = None
    shear_coefficient_vertical: Num("Timoshenko only: shear coefficient kappa, vertical (-), default 0.4",
                                    gt=0, le=1) = None
    shear_coefficient_lateral: Num("Timoshenko only: shear coefficient kappa, lateral (-), default 0.6",
                                   gt=0, le=1) = None

    @model_validator(mode="after")
    def _timoshenko_only(self):
        if self.beam != "timoshenko":
            for key in sorted(_TIMOSHENKO_KEYS):
                if key in self.model_fields_set:
                    raise _at(key, f"only for beam 'timoshenko' (this rail is '{self.beam or 'euler'}')")
        return self


class Fastener(Section):
    spacing_m: Num("fastener (pad) spacing along the rail (m), default 0.625", gt=0) = None
    vertical: Optional[SpringDamper] = Field(None, description="vertical pad, per fastener and rail; "
                                             "default k 60e6 N/m, c 50e3 N s/m")
    lateral: Optional[SpringDamper] = Field(None, description="lateral pad, per fastener and rail; "
                                            "default k 30e6 N/m, c 50e3 N s/m")


class SlabPart(Section):
    first_fastener_m: Num("x of one fastener after the deck's start (m); 'auto' = spacing/2", auto=True) = None
    fastener_height_m: Num("height of the lateral pad forces above the shear centre (m, up +), "
                           "default 1.25") = None


class LadderBeam(Section):
    E_pa: Num("ladder beam's Young's modulus (Pa), default 3.6e10", gt=0) = None
    width_m: Num("beam width (m), default 0.58", gt=0) = None
    height_m: Num("beam height (m), default 0.165; I = width height^3 / 12", gt=0) = None
    element_length_m: Num("beam element length (m), default 0.3125", gt=0) = None
    mass_kg_per_m: Num("beam mass per length (kg/m); 'auto' = unit_mass / (2 unit_length)", gt=0,
                       auto=True) = None
    mass_kind: Choice("mass matrix, default 'consistent'", "consistent", "lumped") = None


class LadderFrame(Section):
    mass_kg: Num("mass of the unit's rigid frame (kg); 'auto' = unit_mass", gt=0, auto=True) = None
    yaw_inertia_kgm2: Num("yaw inertia of the frame (kg m^2); 'auto' = unit_mass (L^2/12 + b_r^2)", gt=0,
                          auto=True) = None
    _renamed = {"yaw_inertia_kg_m2": "yaw_inertia_kgm2"}


class Isolator(Section):
    per_beam: Int("isolators under each beam of a unit, default 5", ge=2) = None
    first_m: Num("x of the first isolator from the unit's start (m), >= 0, default 0.625", ge=0) = None
    pitch_m: Num("isolator pitch (m), default 1.25", gt=0) = None
    vertical: Optional[SpringDamper] = Field(None, description="per isolator, vertical; default k 17.8e6 "
                                             "N/m, c 60e3 N s/m")
    shear: Optional[SoftSpringDamper] = Field(None, description="per isolator, lateral shear; default k "
                                              "2e6 N/m, c 20e3 N s/m")


class TransverseBuffer(SoftSpringDamper):
    positions: NumList("buffer positions as fractions of the unit length, in [0, 1]; default [0.25, 0.75]",
                       ge=0, le=1) = None


class LadderPart(Section):
    unit_length_m: Num("length of one ladder unit (m), default 6.25", gt=0) = None
    unit_mass_kg: Num("mass of one ladder unit (kg), default 2800", gt=0) = None
    unit_gap_m: Num("nominal gap between units of the auto layout (m), >= 0, default 0.5", ge=0) = None
    unit_starts_m: Annotated[Union[Annotated[List[Annotated[float, Field(strict=True, allow_inf_nan=False)]],
                                             Field(min_length=1)], Literal["auto"]],
                             _allowed("'auto' or a non-empty list of finite numbers (the units' start x, m)"),
                             Field(description="'auto' (default) or the start x of every unit (m), increasing")] = None
    fasteners_per_unit: Int("fasteners on one unit, default 10", ge=2) = None
    first_fastener_m: Num("x of the first fastener from the unit's start (m), >= 0, default 0.3125", ge=0) = None
    beam: Optional[LadderBeam] = Field(None, description="the two longitudinal beams of a unit")
    frame: Optional[LadderFrame] = Field(None, description="the unit as a rigid frame")
    isolator: Optional[Isolator] = Field(None, description="the isolators under the beams")
    transverse_buffer: Optional[TransverseBuffer] = Field(None, description="lateral buffer pads per unit; "
                                                          "default k 42.5e6 N/m, c 80e3 N s/m")
    longitudinal_buffer: Optional[SoftSpringDamper] = Field(None, description="recorded, not assembled")


class TrackBase(Section):
    approach_m: Num("track on rigid ground beyond each deck end (m), >= 0, default 30", ge=0) = None
    spans_m: NumList("span lengths (m), each > 0; with a bridge their sum is the deck's length", gt=0,
                     nonempty=True) = None
    eccentricity_m: Num("track centre's y from the girder's shear centre (m, left +), default 2.05") = None
    rail_half_spacing_m: Num("half the rail spacing b_r (m), default 0.7465", gt=0) = None
    connection_height_m: Num("height of the isolator plane above the shear centre (m, up +), "
                             "default 1.25") = None
    gravity_m_per_s2: Num("g for the track's self-weight (m/s^2), >= 0, default 9.81; a standalone track "
                          "only (in a case the run's gravity_m_per_s2 is the one g)", ge=0) = None
    rail: Optional[Rail] = Field(None, description="the rails (UIC60 by default)")
    fastener: Optional[Fastener] = Field(None, description="the rail pads")
    irregularity: Irregularity = Field(None, description="this track's own irregularity "
                                                   "(default: the case's)")
    comment: Text("free text, ignored", nullable=True) = None
    description: Text("free text, ignored", nullable=True) = None
    _renamed = {"gravity_m_s2": "gravity_m_per_s2"}


class LadderTrack(TrackBase):
    """Rails on pads on ladder units (two beams and cross ties) on isolators (paper Table 1)."""

    type: Literal["ladder"] = Field(description="the track type")
    ladder: Optional[LadderPart] = Field(None, description="the ladder units")
    _not_here = {"slab": "only for type 'slab' (this track is 'ladder')"}


class SlabTrack(TrackBase):
    """Rails on pads directly on the deck (or the ground)."""

    type: Literal["slab"] = Field(description="the track type")
    slab: Optional[SlabPart] = Field(None, description="the slab's fastener layout")
    _not_here = {"ladder": "only for type 'ladder' (this track is 'slab')"}


class DeckTrack(Section):
    """No rails: the wheels directly on the bridge's deck (the classic vehicle-bridge benchmarks;
    docs/track.md)."""

    type: Literal["deck"] = Field(description="the track type")
    approach_m: Num("rigid ground before and after the deck (m), >= 0, default 30", ge=0) = None
    spans_m: NumList("span lengths (m), each > 0, adding up to the deck's length; default one span", gt=0,
                     nonempty=True) = None
    eccentricity_m: Num("the wheels' centre line y from the girder's shear centre (m, left +), "
                        "default 2.05") = None
    rail_half_spacing_m: Num("half the distance between the two wheel paths (m), default 0.7465", gt=0) = None
    connection_height_m: Num("height above the shear centre where the lateral is read (m, up +), "
                             "default 1.25") = None
    irregularity: Irregularity = Field(None, description="this track's own irregularity (default: the case's)")
    _not_here = {k: "not a key of a 'deck' track (no rails, pads or sleepers)"
                 for k in ("rail", "fastener", "ladder", "slab", "gravity_m_per_s2")}


#: The track types: a new one is one more model here and one more entry in TRACK_TYPES.
TRACK_TYPES: Dict[str, type] = {"ladder": LadderTrack, "slab": SlabTrack, "deck": DeckTrack}


def _track_tag(v: Any) -> Optional[str]:
    t = v.get("type") if isinstance(v, Mapping) else None
    return t if isinstance(t, str) and t in TRACK_TYPES else None


def _track_union():
    allowed = " or ".join(repr(t) for t in TRACK_TYPES) if len(TRACK_TYPES) <= 2 else \
        "one of " + ", ".join(repr(t) for t in TRACK_TYPES)
    return _tagged(_track_tag, "type", allowed, *TRACK_TYPES.items())


# ------------------------------------------------------------------------------------------------
# bridge (docs/bridge.md)


def _shear(model: BaseModel) -> None:
    s = model.model_fields_set
    if "G_pa" in s and "poisson" in s:
        raise PydanticCustomError("tblad_value", "give G_pa or poisson, not both", {})
    if "G_pa" not in s and "poisson" not in s:
        raise _at("poisson", "required (or G_pa)")


class Girder(Section):
    model_config = _also(allOf=[{"oneOf": _one_of("G_pa", "poisson")},
                                {"oneOf": _one_of("mass_kg_per_m", "density_kg_per_m3")},
                                {"anyOf": _one_of("polar_mass_kgm2_per_m", "density_kg_per_m3")}])
    E_pa: Num("Young's modulus (Pa)", gt=0)
    G_pa: Num("shear modulus (Pa); or poisson", gt=0) = None
    poisson: Num("Poisson's ratio (-), in (-1, 0.5); G = E/(2(1 + nu))", gt=-1, lt=0.5) = None
    A_m2: Num("cross-section area (m^2)", gt=0)
    Iy_m4: Num("second moment of area for vertical bending (m^4)", gt=0)
    Iz_m4: Num("second moment of area for lateral bending (m^4)", gt=0)
    J_m4: Num("torsion constant (m^4)", gt=0)
    mass_kg_per_m: Num("mass per length (kg/m); or density_kg_per_m3", gt=0) = None
    density_kg_per_m3: Num("density rho (kg/m^3): mass = rho A", gt=0) = None
    polar_mass_kgm2_per_m: Num("polar mass moment per length (kg m^2/m), >= 0; default rho (Iy + Iz)",
                               ge=0) = None
    added_mass_kg_per_m: Num("secondary dead load per length (kg/m), >= 0, default 0", ge=0) = None
    added_polar_mass_kgm2_per_m: Num("its polar mass moment per length (kg m^2/m), >= 0, default 0",
                                     ge=0) = None

    _renamed = {"density_kg_m3": "density_kg_per_m3"}

    @model_validator(mode="after")
    def _mass(self):
        _shear(self)
        s = self.model_fields_set
        if "mass_kg_per_m" in s and "density_kg_per_m3" in s:
            raise PydanticCustomError("tblad_value", "give mass_kg_per_m or density_kg_per_m3, not both", {})
        if "mass_kg_per_m" not in s and "density_kg_per_m3" not in s:
            raise _at("mass_kg_per_m", "required (or density_kg_per_m3)")
        if "polar_mass_kgm2_per_m" not in s and "density_kg_per_m3" not in s:
            raise _at("polar_mass_kgm2_per_m", "required when the mass is given per length")
        return self


class Pier(Section):
    model_config = _also(oneOf=_one_of("G_pa", "poisson"))
    height_m: Num("pier height (m)", gt=0)
    width_x_m: Num("section width along the bridge (m)", gt=0)
    width_y_m: Num("section width across the bridge (m)", gt=0)
    E_pa: Num("Young's modulus (Pa)", gt=0)
    G_pa: Num("shear modulus (Pa); or poisson", gt=0) = None
    poisson: Num("Poisson's ratio (-), in (-1, 0.5)", gt=-1, lt=0.5) = None
    density_kg_per_m3: Num("density (kg/m^3)", gt=0)
    top_mass_kg: Num("lumped mass at the pier top (kg), >= 0, default 0", ge=0) = None
    _renamed = {"density_kg_m3": "density_kg_per_m3"}

    @model_validator(mode="after")
    def _g(self):
        _shear(self)
        return self


class Springs6(Section):
    """Six springs in global axes (x along the bridge, y left, z up), all required."""

    kx_n_per_m: Num("x stiffness (N/m), >= 0 (0 = free) or 'rigid'", ge=0, rigid=True)
    ky_n_per_m: Num("y stiffness (N/m), >= 0 or 'rigid'", ge=0, rigid=True)
    kz_n_per_m: Num("z stiffness (N/m), >= 0 or 'rigid'", ge=0, rigid=True)
    krx_nm_per_rad: Num("rotational stiffness about x (N m/rad), >= 0 or 'rigid'", ge=0, rigid=True)
    kry_nm_per_rad: Num("rotational stiffness about y (N m/rad), >= 0 or 'rigid'", ge=0, rigid=True)
    krz_nm_per_rad: Num("rotational stiffness about z (N m/rad), >= 0 or 'rigid'", ge=0, rigid=True)


Foundation = _tagged(lambda v: "fixed" if isinstance(v, str) else "springs" if isinstance(v, Mapping) else None,
                     "", "'fixed' or an object of six springs",
                     ("fixed", Annotated[Literal["fixed"], _allowed("'fixed' or an object of six springs")]),
                     ("springs", Springs6))


class Bearing(Section):
    type: Text("a name in bridge.bearing_types")
    y_m: Num("bearing's y from the girder's centre line (m, left +)")


class Support(Section):
    bearings: Annotated[List[Bearing], _list_check("a non-empty list", nonempty=True),
                        Field(description="the support line's bearings", min_length=1)]
    pier: Text("a name in bridge.piers; absent or null: a rigid abutment", nullable=True) = None
    foundation: Text("with a pier: a name in bridge.foundations or 'fixed'") = None


class ModeSelection(Section):
    model_config = _also(anyOf=_one_of("count", "max_frequency_hz"))
    count: Int("the lowest modes kept", ge=1) = None
    max_frequency_hz: Num("modes up to this frequency kept (Hz)", gt=0) = None

    @model_validator(mode="after")
    def _some(self):
        if not self.model_fields_set:
            raise PydanticCustomError("tblad_value", "give count and/or max_frequency_hz", {})
        return self


class Rayleigh(Section):
    model_config = _also(oneOf=[{"required": ["modes", "xi"]}, {"required": ["f1_hz", "f2_hz", "xi1"]}])
    f1_hz: Num("first frequency (Hz)", gt=0) = None
    f2_hz: Num("second frequency (Hz)", gt=0) = None
    xi1: Num("damping ratio at f1 (-), >= 0", ge=0) = None
    xi2: Num("damping ratio at f2 (-), >= 0, default xi1", ge=0) = None
    modes: Annotated[List[Annotated[int, Field(strict=True, ge=1)]],
                     _allowed("two mode numbers (integers >= 1)"),
                     Field(min_length=2, max_length=2, description="two mode numbers n1, n2 (1-based) of "
                           "the model's own modes")] = None
    xi: Num("with modes: the damping ratio at both (-), >= 0", ge=0) = None

    @model_validator(mode="after")
    def _form(self):
        s = self.model_fields_set
        if "modes" in s:
            for k in ("f1_hz", "f2_hz", "xi1", "xi2"):
                if k in s:
                    raise _at(k, "not with modes (give modes and xi, or f1_hz, f2_hz, xi1 and xi2)")
            if "xi" not in s:
                raise _at("xi", "required with modes")
        else:
            if "xi" in s:
                raise _at("xi", "only with modes (give f1_hz, f2_hz, xi1 and xi2)")
            for k in ("f1_hz", "f2_hz", "xi1"):
                if k not in s:
                    raise _at(k, "required")
        return self


class Damping(Section):
    model_config = _also(oneOf=_one_of("rayleigh", "ratio", "ratios"))
    rayleigh: Optional[Rayleigh] = Field(None, description="Rayleigh damping xi_n = alpha/(2 w_n) + beta w_n/2")
    ratio: Num("one damping ratio for every mode (-), in [0, 1)", ge=0, lt=1) = None
    ratios: Annotated[List[Num("", ge=0, lt=1)], _list_check("a list of damping ratios in [0, 1)"),
                      Field(description="one damping ratio per mode (-), each in [0, 1)")] = None

    @model_validator(mode="after")
    def _one(self):
        if len(self.model_fields_set) != 1:
            raise PydanticCustomError("tblad_value", "give exactly one of rayleigh, ratio, ratios", {})
        return self


class FrameBridge(Section):
    """The 3-D frame model built by tblad (``"model": "frame"``, the default)."""

    model: Literal["frame"] = Field(None, description="'frame' (default)")
    spans_m: NumList("span lengths (m), left to right", gt=0, nonempty=True)
    continuous: Bool("one continuous girder (true, default) or simply supported spans") = None
    joint_gap_m: Num("gap between simply supported girders (m), default 0.1", gt=0) = None
    element_length_m: Num("girder element length (m), default 1", gt=0) = None
    mass_matrix: Choice("mass matrix, default 'consistent'", "consistent", "lumped") = None
    bearing_depth_m: Num("depth of the bearings below the girder's shear centre (m), >= 0, default 0",
                         ge=0) = None
    girder: Girder = Field(description="the girder's section")
    piers: Named(Pier, "named pier types") = None
    bearing_types: Named(Springs6, "named bearing types (six springs each)")
    foundations: Named(Foundation, "named foundations: six springs, or 'fixed'") = None
    supports: Annotated[List[Support], _list_check("a list of support lines (one per span end)"),
                        Field(description="one support line per span end, left to right")]
    modes: Optional[ModeSelection] = Field(None, description="modes kept, default max_frequency_hz 30")
    damping: Damping = Field(description="modal damping")
    description: Text("free text, ignored", nullable=True) = None


class ModeSetBridge(Section):
    """A mode set computed elsewhere (``"model": "modes"``)."""

    model: Literal["modes"] = Field(description="'modes'")
    file: Text("the mode-set file (CSV or JSON), relative to the file holding the bridge", nonempty=True)
    damping: Optional[Damping] = Field(None, description="damping of the modes without a ratio")
    modes: Optional[ModeSelection] = Field(None, description="modes kept (default all)")
    description: Text("free text, ignored", nullable=True) = None


def _bridge_tag(v: Any) -> Optional[str]:
    if not isinstance(v, Mapping):
        return None
    m = v.get("model", "frame")
    return m if m in ("frame", "modes") else None


Bridge = _tagged(_bridge_tag, "model", "'frame' or 'modes'", ("frame", FrameBridge), ("modes", ModeSetBridge))


# ------------------------------------------------------------------------------------------------
# vehicle (docs/vehicle.md)


_CAR_MEANING = {
    "h1": "car-body CG above the secondary suspension", "h2": "secondary suspension above the bogie CG",
    "h3": "bogie CG above the wheelset centre", "half_bogie_spacing": "half the bogie-centre distance s",
    "half_wheelbase": "half the bogie wheelbase d", "car_length": "the car's length",
    "primary_half_spacing": "half the lateral spacing of the primary springs",
    "secondary_half_spacing": "half the lateral spacing of the secondary springs",
    "wheel_radius": "nominal wheel radius", "contact_half_distance": "half the contact-point distance b0"}
_UNIT_TEXT = {"kg": "kg", "kgm2": "kg m^2", "n_per_m": "N/m", "ns_per_m": "N s/m", "m": "m"}
#: CarParams fields that may be zero (springs, dampers, heights); the others are > 0 (the core's checks).
_CAR_NON_NEGATIVE = ("stiffness", "damping", "h1", "h2", "h3")


def _car_fields() -> Dict[str, Any]:
    from .vehicle import CAR_PARAMETER_KEYS
    out = {}
    for key, field in CAR_PARAMETER_KEYS.items():
        unit = key[len(field) + 1:]
        zero = any(field.endswith(n) for n in _CAR_NON_NEGATIVE)
        meaning = _CAR_MEANING.get(field, field.replace("_", " "))
        out[key] = (Num(f"{meaning} ({_UNIT_TEXT[unit]}), {'>= 0' if zero else '> 0'}; default the "
                        "B-type car's", **({"ge": 0} if zero else {"gt": 0})), None)
    return out


def _make_car_parameters() -> type:
    from pydantic import create_model
    return create_model("CarParameters", __base__=Section, __doc__="The 27-DOF car's parameters "
                        "(missing keys: the B-type car, paper Table 2)", **_car_fields())


CarParameters = _make_car_parameters()


def Vec3(description: str, *, ge=None):
    item = Num("", ge=ge)
    return Annotated[List[item], _list_check("3 finite numbers" + _range_text(ge=ge), length=3),
                     Field(description=description, min_length=3, max_length=3)]


class Body(Section):
    name: Text("the body's name") = None
    mass_kg: Num("mass (kg), >= 0 (> 0 with a translational DOF), default 0", ge=0) = None
    inertia_kgm2: Vec3("[roll, pitch, yaw] moments of inertia about the CG (kg m^2), each >= 0", ge=0) = None
    cg_m: Vec3("[x, y, z] of the CG (m): x forward from the vehicle reference, y left, z up from the rail top")
    dofs: Annotated[List[Literal["x", "y", "z", "roll", "pitch", "yaw"]],
                    _allowed("a list of 'x', 'y', 'z', 'roll', 'pitch', 'yaw'"),
                    Field(description="the body's DOFs")] = None


class Spring(Section):
    model_config = _also(oneOf=[{"required": ["at_m"]}, {"required": ["point_a_m", "point_b_m"]}])
    name: Text("the spring's name") = None
    body_a: Text("the first body") = None
    body_b: Text("the second body; 'ground', null or absent: the fixed frame", nullable=True) = None
    at_m: Vec3("attachment point on both bodies [x, y, z] (m)") = None
    point_a_m: Vec3("attachment point on body_a [x, y, z] (m)") = None
    point_b_m: Vec3("attachment point on body_b [x, y, z] (m)") = None
    stiffness_n_per_m: Vec3("[kx, ky, kz] (N/m), each >= 0, default 0", ge=0) = None
    damping_ns_per_m: Vec3("[cx, cy, cz] (N s/m), each >= 0, default 0", ge=0) = None

    @model_validator(mode="after")
    def _points(self):
        s = self.model_fields_set
        if "at_m" in s and ("point_a_m" in s or "point_b_m" in s):
            raise PydanticCustomError("tblad_value", "give either at_m or point_a_m/point_b_m", {})
        if "at_m" not in s:
            for k in ("point_a_m", "point_b_m"):
                if k not in s:
                    raise _at(k, "missing (or give at_m)")
        return self


class Wheelset(Section):
    body: Text("the wheelset's body")
    yaw_body: Text("the bogie whose yaw is the wheelset's when it has none", nullable=True) = None
    b0_m: Num("half the contact-point distance (m), default 0.7465", gt=0) = None
    r0_m: Num("nominal rolling radius (m), default 0.42", gt=0) = None


class ParametricVehicle(Section):
    """The paper's 27-DOF two-bogie car from parameters."""
    model_config = _also(anyOf=_one_of("model", "parameters"))

    model: Literal["two_bogie_car"] = Field(None, description="'two_bogie_car' (default with parameters)")
    parameters: Optional[CarParameters] = Field(None, description="the car's parameters")
    name: Text("the vehicle's name") = None
    description: Text("free text, ignored", nullable=True) = None
    car_length_m: Num("the car's length (m); the train's spacing is train.car_length_m", gt=0) = None


class BodiesVehicle(Section):
    """Any topology: bodies, springs and wheelsets."""

    name: Text("the vehicle's name") = None
    description: Text("free text, ignored", nullable=True) = None
    bodies: Annotated[List[Body], _list_check("a list of bodies"), Field(description="the rigid bodies")]
    springs: Annotated[List[Spring], _list_check("a list of springs"),
                       Field(description="spring-dampers between bodies or to ground")] = None
    wheelsets: Annotated[List[Wheelset], _list_check("a list of wheelsets"),
                         Field(description="the wheelsets")] = None
    carbody: Text("the body whose accelerations are the car body's") = None
    car_length_m: Num("the car's length (m); the train's spacing is train.car_length_m", gt=0) = None


def _vehicle_tag(v: Any) -> Optional[str]:
    if not isinstance(v, Mapping):
        return None
    if "model" in v or "parameters" in v:
        return "two_bogie_car" if v.get("model", "two_bogie_car") == "two_bogie_car" else None
    return "bodies" if "bodies" in v else "no_bodies"


def _no_bodies(v: Any) -> Any:
    raise PydanticCustomError("tblad_value", "needs 'model'/'parameters' (the 27-DOF car) or 'bodies'", {})


Vehicle = _tagged(_vehicle_tag, "model", "'two_bogie_car' (or give 'bodies')",
                  ("two_bogie_car", ParametricVehicle), ("bodies", BodiesVehicle),
                  ("no_bodies", Annotated[Any, BeforeValidator(_no_bodies), Field(json_schema_extra={"not": {}})]))


# ------------------------------------------------------------------------------------------------
# the case


def _tracks_check(v: Any) -> Any:
    if not isinstance(v, Mapping) or not [k for k in v if not str(k).startswith("_")]:
        raise PydanticCustomError("tblad_value", "must map track names (e.g. 'ladder', 'slab') to "
                                  "definitions, got {got}", {"got": repr(v)})
    return _named_entries(v)


class Case(Section):
    """A whole case, its file references resolved."""

    schema_: Text("the JSON Schema this file follows (for editors), e.g. ../docs/case_file.schema.json") = \
        Field(None, alias="$schema")
    name: Text("the case's name", nullable=True) = None
    description: Text("free text, ignored", nullable=True) = None
    bridge: Bridge = Field(description="the bridge: a frame model or a mode set")
    tracks: Annotated[Dict[str, _track_union()], BeforeValidator(_tracks_check),
                      Field(description="named track definitions, e.g. ladder and slab",
                            json_schema_extra=_COMMENT_KEYS)]
    track: Text("the name (a key of tracks) used by default")
    vehicle: Vehicle = Field(description="one vehicle definition, for every car")
    train: Train = Field(description="the train")
    irregularity: Irregularity = Field(description="the case-wide irregularity (a track may carry its own)")
    run: Run = Field(description="the run's options")
    _noun = "section(s)"

    @model_validator(mode="after")
    def _track_named(self):
        if self.track not in self.tracks:
            raise _at("track", f"{self.track!r} is not one of {sorted(self.tracks)}")
        return self


Track = _track_union()

#: The section models by name, for a standalone section file.
SECTIONS: Dict[str, Any] = {"case": Case, "bridge": Bridge, "track": Track, "vehicle": Vehicle,
                            "train": Train, "irregularity": Irregularity, "run": Run}
_ADAPTERS = {name: TypeAdapter(t) for name, t in SECTIONS.items()}

#: Every renamed key of the case file: old → new (the old spelling is an error naming the new).
RENAMED: Dict[str, str] = {"run.gravity_ms2": "run.gravity_m_per_s2",
                           "tracks.<name>.gravity_m_s2": "tracks.<name>.gravity_m_per_s2",
                           "tracks.<name>.ladder.frame.yaw_inertia_kg_m2": "tracks.<name>.ladder.frame.yaw_inertia_kgm2",
                           "bridge.girder.density_kg_m3": "bridge.girder.density_kg_per_m3",
                           "bridge.piers.<name>.density_kg_m3": "bridge.piers.<name>.density_kg_per_m3",
                           **{f"run.hertz.{o}": f"run.hertz.{n}" for o, n in HertzCreep._renamed.items()}}


# ------------------------------------------------------------------------------------------------
# validation and errors


def _message(err: Mapping[str, Any], where: str) -> str:
    """One line: the field's place in the file (``where`` + the error's location, the unions' tags
    left out) and what is wrong."""
    path = where
    for part in err.get("loc", ()):
        if isinstance(part, int):
            path += f"[{part}]"
        elif not str(part).startswith(_TAG):
            path = f"{path}.{part}" if path else str(part)
    t = err.get("type")
    ctx = err.get("ctx") or {}
    if t == "tblad_tag":
        field = ctx.get("field", "")
        got = err.get("input")
        full = f"{path}.{field}" if field and path else (field or path)
        if isinstance(got, Mapping) and field:
            if field not in got:
                return f"{full}: required, {ctx.get('allowed')}"
            return f"{full}: must be {ctx.get('allowed')}, got {got[field]!r}"
        return f"{path or 'case'}: must be an object, got {type(got).__name__}"
    if t == "tblad_at":
        path = f"{path}.{ctx['field']}" if path else ctx["field"]
        return f"{path}: {err['msg']}"
    if t == "missing":
        return f"{path}: required"
    if t in ("model_type", "dict_type", "model_attributes_type"):
        return f"{path or 'case'}: must be an object, got {type(err.get('input')).__name__}"
    return f"{path or 'case'}: {err['msg']}"


def validate(section: Union[str, type], data: Any, where: Optional[str] = None) -> Any:
    """Validates ``data`` as ``section`` (a key of :data:`SECTIONS`, or one of the models) and returns it normalised: the
    keys given (defaults are the readers'), comments dropped, integers in number fields as floats.

    :param where: the data's place in its file, prefixed to every error (``tracks.ladder``);
        default the section's own name (none for ``case``).
    :raises ValueError: one line naming the first bad field and what is allowed.
    """
    if isinstance(section, str):
        adapter = _ADAPTERS[section]
        where = ("" if section == "case" else section) if where is None else where
    else:  # one of the models, e.g. Damping
        adapter = _ADAPTERS.setdefault(section, TypeAdapter(section))
        where = where or ""
    try:
        value = adapter.validate_python(data)
    except ValidationError as e:
        raise ValueError(_message(e.errors(include_url=False)[0], where)) from None
    return adapter.dump_python(value, exclude_unset=True, by_alias=True)


# ------------------------------------------------------------------------------------------------
# the JSON Schema


def _file_reference(section: str) -> Dict[str, Any]:
    return {"type": "object", "required": ["file"],
            "properties": {"file": {"type": "string", "minLength": 1,
                                    "description": f"a JSON file holding the {section} (or an object with "
                                                   f"it under '{section}'), relative to the case file; the "
                                                   "other keys are laid on top of what it holds (checked "
                                                   "when the case is loaded)"}},
            "description": f"a reference to a file holding the {section}"}


def _drop_null_defaults(node: Any) -> Any:
    if isinstance(node, dict):
        return {k: _drop_null_defaults(v) for k, v in node.items()
                if not (k == "default" and v is None) and k != "title"
                or (k == "title" and not isinstance(v, str))}
    if isinstance(node, list):
        return [_drop_null_defaults(v) for v in node]
    return node


def json_schema() -> Dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a case file: :class:`Case`, where a section (and a track)
    may also be a ``{"file": ...}`` reference; every section's own schema is under ``$defs``
    (``#/$defs/LadderTrack``, ...) for the standalone section files."""
    s = TypeAdapter(Case).json_schema(by_alias=True, ref_template="#/$defs/{model}")
    s = _drop_null_defaults(s)
    props = s["properties"]
    # a section file: the section under its name (as the files beside the examples hold it)
    sections = {"bridge": props["bridge"], "track": props["tracks"]["additionalProperties"],
                "vehicle": props["vehicle"], "irregularity": props["irregularity"]}
    s["$defs"]["SectionFile"] = {
        "description": "a file holding one section under its name ({\"track\": {...}}), as the case's "
                       "{\"file\": ...} references and the section commands (tblad modes) read it",
        "oneOf": [{"type": "object", "required": [name], "properties": {name: {**sub, "description": f"the {name}"}},
                   "additionalProperties": False, **_COMMENT_KEYS} for name, sub in sections.items()]}
    for name in ("bridge", "vehicle", "irregularity"):
        props[name] = {"anyOf": [props[name], _file_reference(name)], "description": props[name].get(
            "description", "")}
    tracks = props["tracks"]
    tracks["additionalProperties"] = {"anyOf": [tracks["additionalProperties"], _file_reference("track")]}
    out = {"$schema": JSON_SCHEMA_DRAFT, "title": "tblad case file",
           "description": "A tblad case (SI units, the unit in every key's name; docs/case_file.md). "
                          "Keys starting with '_' are comments."}
    out.update(s)
    return out


def section_file_schema() -> Dict[str, Any]:
    """The JSON Schema of a section file (``docs/section_file.schema.json``): a reference to
    ``case_file.schema.json#/$defs/SectionFile`` beside it."""
    return {"$schema": JSON_SCHEMA_DRAFT, "title": "tblad section file",
            "description": "a file holding one section of a tblad case under its name: bridge, track, "
                           "vehicle or irregularity (docs/case_file.md)",
            "$ref": "case_file.schema.json#/$defs/SectionFile"}


def schema_files() -> Dict[str, str]:
    """The exported files' names (in docs/) and texts: sorted keys, 2-space indent, final newline."""
    def text(d: Dict[str, Any]) -> str:
        return json.dumps(d, indent=2, sort_keys=True, ensure_ascii=False) + "\n"
    return {"case_file.schema.json": text(json_schema()), "section_file.schema.json": text(section_file_schema())}
