"""Every bound C++ class and function of tblad._core refuses bad input with a clean ValueError or
TypeError whose message starts with the argument or field to change: default-constructed objects
passed to the runs, arrays of the wrong size or shape, NaN and inf, out-of-range indices, modes of
another bridge, meshes and trains too large for the memory. Before these checks some of them
crashed the interpreter (a read past a buffer, or the process killed for memory) and others were
silently accepted (a NaN end time taken as "until the train has left", an element length of
1e-12 m meshed as one element).

Each probe runs in a child interpreter, so that a crash is a failed probe and not a dead pytest:
the probes of one area share one child (the import is the cost), which reports each probe's outcome
before the next starts; a child that dies (a signal, a timeout) fails the probe it was running and
a new child goes on with the rest (test_a_crash_fails_only_its_probe shows this). The children run
under a 4 GiB address-space limit, so a regression that allocates without bound fails its probe
with a MemoryError instead of exhausting the machine. About 6 s in all, mostly the children's imports.
"""
import json
import re
import subprocess
import sys
import textwrap

import pytest

# The children's shared set-up: small valid objects to spoil one field at a time. The immutable
# ones (assembled models, trains) are built once per child.
PRELUDE = textwrap.dedent('''
    import functools, resource
    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
    import numpy as np
    import tblad._core as c
    nan, inf = float("nan"), float("inf")

    def slab_spec(approach=5.0):
        s = c.TrackSpec(); s.type = c.TrackType.slab; s.spans = [10.0]; s.approach = approach
        return s

    def ladder_spec():
        s = slab_spec(); s.type = c.TrackType.ladder; s.spans = [27.0]
        return s

    @functools.lru_cache(None)
    def slab_track(approach=5.0):
        return c.build_track(slab_spec(approach))

    @functools.lru_cache(None)
    def ladder_track():
        return c.build_track(ladder_spec())

    @functools.lru_cache(None)
    def car():
        return c.metro_b_car()

    @functools.lru_cache(None)
    def train1():
        return c.uniform_train(car(), 1, 22.5)

    def opts():
        # a valid run of 3 steps: the car's front wheelset at -4 m on a slab track of -5 .. 15 m
        o = c.CoupledOptions(); o.speed = 20.0; o.dt = 1e-3; o.x_front_start = -4.0
        o.x_last_end = 14.5; o.max_steps = 3
        return o

    def ida_case():
        # IDA needs every wheel on the modelled track from the start: a longer track
        o = opts(); o.x_front_start = 5.0; o.x_last_end = 10.0; o.contact = c.ContactModel.hertz_creep
        return slab_track(20.0), o

    def frame_spec(span=10.0, h=2.0):
        s = c.FrameBridgeSpec(); s.spans = [span]; s.element_length = h; s.bearing_depth = 1.0
        g = c.GirderSpec(); g.E = 3.5e10; g.G = 1.5e10; g.A = 5.0; g.Iy = 3.0; g.Iz = 20.0; g.J = 8.0
        g.mass = 12000.0; g.polar_mass = 50000.0; s.girder = g
        sups = []
        for fixed in (True, False):
            sp = c.SupportSpec(); b1 = c.BearingSpec(); b2 = c.BearingSpec()
            b1.y, b2.y = 1.5, -1.5
            b1.stiffness = [c.RIGID if fixed else 0.0, c.RIGID, c.RIGID, 0, 0, 0]
            b2.stiffness = [0, c.RIGID, c.RIGID, 0, 0, 0]
            sp.bearings = [b1, b2]; sups.append(sp)
        s.supports = sups
        return s

    @functools.lru_cache(None)
    def frame(h=2.0):
        return c.FrameBridge(frame_spec(h=h))

    def modal():
        # one sine mode over 10 m, 11 stations
        b = c.ModalBridge(); x = np.linspace(0.0, 10.0, 11)
        b.frequencies_hz = [5.0]; b.damping_ratios = [0.02]; b.kinds = ["vertical"]; b.x = x
        sh = 0.01 * np.sin(np.pi * x / 10)[:, None]
        b.w = sh; b.v = 0 * sh; b.theta = 0 * sh
        return b

    def beam_run(**kw):
        a = dict(spans=[10.0], EI=1e9, mass=1e4, element_length=0.5, mass_kind=c.MassKind.consistent,
                 offsets=[0.0], loads=[1e5], speed=20.0, x_start=0.0, alpha=0.0, beta=0.0,
                 options=c.NewmarkOptions(), t_end=0.0, record_x=[5.0])
        a.update(kw)
        return c.run_moving_load(**a)

    def fryba(**kw):
        a = dict(L=10.0, EI=1e9, mass=1e4, alpha=0.0, beta=0.0, modes=10, loads=[1e5], offsets=[0.0],
                 speed=20.0, x_start=0.0, x=5.0, times=[0.1])
        a.update(kw)
        return c.fryba_moving_forces(**a)

    def newmark(**kw):
        o = c.NewmarkOptions()
        for k, v in kw.items():
            setattr(o, k, v)
        return o

    def modal_run(bridge=None, **kw):
        a = dict(offsets=[0.0], loads=[1e5], speed=20.0, x_start=0.0, load_y=0.0,
                 options=c.NewmarkOptions(), t_end=0.0, record_x=[5.0], record_y=0.0)
        a.update(kw)
        return c.run_modal_moving_load(modal() if bridge is None else bridge, **a)

    def frame_run(**kw):
        a = dict(offsets=[0.0], loads=[1e5], speed=20.0, x_start=0.0, load_y=0.0, alpha=0.0,
                 beta=0.0, options=c.NewmarkOptions(), t_end=0.0, record_x=[5.0], record_y=0.0)
        a.update(kw)
        return c.run_frame_moving_load(frame(), **a)

    def contact_state(**kw):
        s = c.WheelsetContactState(); s.speed = 10.0; s.dz = [-1e-4, -1e-4]
        for k, v in kw.items():
            setattr(s, k, v)
        return s

    def irregularity(n=4000, x0=-40.0, **arrays):
        i = c.RailIrregularity(); i.x0 = x0
        for k in ("z_left", "z_right", "y_left", "y_right"):
            setattr(i, k, arrays.get(k, np.zeros(n)))
        return i

    def run(track=None, train=None, irr=None, **kw):
        o = opts()
        for k, v in kw.items():
            setattr(o, k, v)
        return c.simulate_coupled(slab_track() if track is None else track,
                                  train1() if train is None else train,
                                  c.RailIrregularity() if irr is None else irr, o)
''')

# The child: runs the probes it is given, one JSON line per outcome, "START" before each.
CHILD = PRELUDE + textwrap.dedent('''
    import json, sys
    for name, code in json.loads(sys.stdin.read()):
        print("START " + name, flush=True)
        out = {"name": name, "raised": None}
        try:
            exec(code, dict(globals()))
        except BaseException as e:  # noqa: B036 - the probe's outcome, whatever it is
            out.update(raised=type(e).__name__, value_error=isinstance(e, ValueError),
                       type_error=isinstance(e, TypeError), message=str(e))
        print("RESULT " + json.dumps(out), flush=True)
''')

V, T = ValueError, TypeError

# name: (group, code, exception type, the start of the message: the argument or field to change).
# Comments give the behaviour before these checks where it was not a clean error.
PROBES = {
    # ---- foundation: Newmark options, the plane-beam moving load, Frýba's series, Rayleigh
    "newmark.dt_nan": ("core", "beam_run(options=newmark(dt=nan))", V, r"dt"),
    # gamma = beta = inf: a SimulationError at the first step (not the input named)
    "newmark.gamma_inf": ("core", "beam_run(options=newmark(gamma=inf, beta=inf))", V, r"gamma"),
    # beta = inf alone: silently accepted, a meaningless history returned
    "newmark.beta_inf": ("core", "beam_run(options=newmark(beta=inf))", V, r"beta"),
    "newmark.gamma_low": ("core", "beam_run(options=newmark(gamma=0.3))", V, r"gamma"),
    "newmark.max_iterations_0": ("core", "beam_run(options=newmark(max_iterations=0))", V, r"max_iterations"),
    # ratio_at(0) was inf, ratio_at(nan) nan, a negative omega a negative ratio
    "rayleigh.ratio_at_zero": ("core", "c.rayleigh_from_frequencies(1.0, 2.0, 0.02, 0.02).ratio_at(0.0)", V,
                               r"omega"),
    "rayleigh.ratio_at_nan": ("core", "c.rayleigh_from_frequencies(1.0, 2.0, 0.02, 0.02).ratio_at(nan)", V,
                              r"omega"),
    "rayleigh_from_frequencies.f1_nan": ("core", "c.rayleigh_from_frequencies(nan, 2.0, 0.02, 0.02)", V, r"f1"),
    "rayleigh_from_frequencies.order": ("core", "c.rayleigh_from_frequencies(3.0, 2.0, 0.02, 0.02)", V, r"f2"),
    "run_moving_load.no_spans": ("core", "beam_run(spans=[])", V, r"spans"),
    # 1e13 elements: the int element count overflowed and the beam was meshed as one element
    "run_moving_load.element_tiny": ("core", "beam_run(element_length=1e-12)", V, r"element_length"),
    "run_moving_load.loads_short": ("core", "beam_run(offsets=[0.0, 3.0])", V, r"loads"),
    "run_moving_load.no_axles": ("core", "beam_run(offsets=[], loads=[], t_end=1.0)", V, r"offsets"),
    "run_moving_load.speed_nan": ("core", "beam_run(speed=nan)", V, r"speed"),
    "run_moving_load.record_off": ("core", "beam_run(record_x=[15.0])", V, r"record_x\[0\]"),
    "run_moving_load.record_nan": ("core", "beam_run(record_x=[nan])", V, r"record_x\[0\]"),
    # t_end = nan was taken as "until the last axle has left" (t_end <= 0)
    "run_moving_load.t_end_nan": ("core", "beam_run(t_end=nan)", V, r"t_end"),
    "run_moving_load.t_end_inf": ("core", "beam_run(t_end=inf)", V, r"t_end"),
    "run_moving_load.alpha_neg": ("core", "beam_run(alpha=-1.0)", V, r"rayleigh_alpha"),
    "run_moving_load.x_start_nan": ("core", "beam_run(x_start=nan)", V, r"x_start"),
    "fryba.L_zero": ("core", "fryba(L=0.0)", V, r"L"),
    "fryba.modes_zero": ("core", "fryba(modes=0)", V, r"modes"),
    # 2^31 - 1 modes: ran for hours (the series' terms beyond 1e4 modes add nothing)
    "fryba.modes_huge": ("core", "fryba(modes=2**31 - 1)", V, r"modes"),
    # the rest of Frýba's probes returned NaN or a number off the beam, silently
    "fryba.times_nan": ("core", "fryba(times=[0.1, nan])", V, r"times\[1\]"),
    "fryba.x_nan": ("core", "fryba(x=nan)", V, r"x"),
    "fryba.x_off_the_beam": ("core", "fryba(x=15.0)", V, r"x"),
    "fryba.loads_nan": ("core", "fryba(loads=[nan])", V, r"loads\[0\]"),
    "fryba.offsets_negative": ("core", "fryba(offsets=[-1.0])", V, r"offsets\[0\]"),
    "fryba.alpha_negative": ("core", "fryba(alpha=-5.0)", V, r"alpha"),
    "fryba.x_start_nan": ("core", "fryba(x_start=nan)", V, r"x_start"),
    "fryba.loads_offsets_mismatch": ("core", "fryba(loads=[1e5, 1e5])", V, r"loads"),
    # ---- the ModalBridge
    "modal.default_validate": ("modal", "c.ModalBridge().validate()", V, r"frequencies_hz"),
    "modal.default_x_begin": ("modal", "c.ModalBridge().x_begin", V, r"x"),
    "modal.default_w_at": ("modal", "c.ModalBridge().w_at(0.0)", V, r"x"),
    "modal.w_3d": ("modal", "modal().w = np.zeros((2, 2, 2))", V, r"w"),
    "modal.w_not_numbers": ("modal", "modal().w = 'abc'", V, r"w"),
    "modal.x_2d": ("modal", "modal().x = np.zeros((2, 2))", V, r"x"),
    # a theta of 3 columns with a w of 1: read past theta's buffer (garbage such as 6.9e-310)
    "modal.theta_columns_mismatch": ("modal", "b = modal(); b.theta = np.zeros((11, 3)); b.vertical_at(5.0, 1.0)",
                                     V, r"theta"),
    "modal.y_nan": ("modal", "modal().vertical_at(5.0, nan)", V, r"y"),
    "modal.z_nan": ("modal", "modal().lateral_at(5.0, nan)", V, r"z"),
    "modal.x_query_nan": ("modal", "modal().w_at(nan)", V, r"x"),
    # stations assigned out of order, duplicated or NaN: interpolated silently
    "modal.stations_decreasing": ("modal", "b = modal(); b.x = np.linspace(10, 0, 11); b.w_at(5.0)", V, r"x"),
    "modal.stations_nan": ("modal", "b = modal(); x = b.x.copy(); x[3] = nan; b.x = x; b.w_at(5.0)", V, r"x"),
    "modal.stations_duplicate": ("modal", "b = modal(); x = b.x.copy(); x[3] = x[2]; b.x = x; b.theta_at(2.0)",
                                 V, r"x"),
    "modal.shape_nan": ("modal", "b = modal(); w = b.w.copy(); w[5, 0] = nan; b.w = w; b.w_at(5.0)", V, r"w"),
    "modal.kinds_count": ("modal", "b = modal(); b.kinds = ['vertical', 'lateral']; b.validate()", V, r"kinds"),
    "modal.damping_ratio_one": ("modal", "b = modal(); b.damping_ratios = [1.0]; b.validate()", V,
                                r"damping_ratios\[0\]"),
    "run_modal.default_bridge": ("modal", "modal_run(c.ModalBridge())", V, r"frequencies_hz"),
    "run_modal.t_end_nan": ("modal", "modal_run(t_end=nan)", V, r"t_end"),
    "run_modal.record_nan": ("modal", "modal_run(record_x=[nan])", V, r"record_x\[0\]"),
    "run_modal.load_y_nan": ("modal", "modal_run(load_y=nan)", V, r"load_y"),
    "run_modal.speed_negative": ("modal", "modal_run(speed=-20.0)", V, r"speed"),
    # ---- the 3-D frame bridge, its modes and its moving-force runs
    "bearing.stiffness_count": ("frame", "c.BearingSpec().stiffness = [1.0, 2.0]", V, r"stiffness"),
    "support.foundation_2d": ("frame", "c.SupportSpec().foundation = np.ones((2, 3))", V, r"foundation"),
    "frame.default_spec": ("frame", "c.FrameBridge(c.FrameBridgeSpec())", V, r"spans"),
    # 1e13 elements: the count overflowed (a 5-DOF bridge built); 1e7: memory exhausted
    "frame.element_tiny": ("frame", "c.FrameBridge(frame_spec(h=1e-12))", V, r"element_length"),
    "frame.element_small": ("frame", "c.FrameBridge(frame_spec(h=1e-6))", V, r"element_length"),
    "frame.default_pier": ("frame", "s = frame_spec(); sp = s.supports; sp[0].has_pier = True; s.supports = sp; "
                                    "c.FrameBridge(s)", V, r"supports\[0\]\.pier\.width_x"),
    "frame.bearing_nan": ("frame", "s = frame_spec(); sp = s.supports; sp[0].bearings[0].stiffness = [nan] * 6; "
                                   "s.supports = sp; c.FrameBridge(s)", V, r"supports\[0\]\.bearings\[0\]\.stiffness\.kx"),
    "frame.supports_count": ("frame", "s = frame_spec(); s.supports = s.supports[:1]; c.FrameBridge(s)", V,
                             r"supports"),
    "frame.deflection_query_nan": ("frame", "frame().deflection_influence([5.0], 0.0, [nan], 0.0)", V,
                                   r"query_x\[0\]"),
    "frame.deflection_record_off": ("frame", "frame().deflection_influence([15.0], 0.0, [5.0], 0.0)", V,
                                    r"record_x\[0\]"),
    "frame.deflection_y_nan": ("frame", "frame().deflection_influence([5.0], nan, [5.0], 0.0)", V, r"record_y"),
    # 30000 x 30000 points: a 6.7 GiB matrix
    "frame.deflection_too_large": ("frame", "frame().deflection_influence([5.0] * 30000, 0.0, [5.0] * 30000, 0.0)",
                                   V, r"query_x"),
    # modes of a 29-DOF bridge used with a 119-DOF one (and back): read past the shapes' buffer
    "modes.full_shapes_other_bridge": ("frame", "m = c.solve_modes(frame(), 3); m.full_shapes(frame(0.5))", V,
                                       r"modes"),
    "make_modal_bridge.other_bridge": ("frame", "m = c.solve_modes(frame(0.5), 3); "
                                               "c.make_modal_bridge(frame(), m, [0.02] * 3)", V, r"modes"),
    "make_modal_bridge.ratios_short": ("frame", "c.make_modal_bridge(frame(), c.solve_modes(frame(), 3), [0.02])",
                                       V, r"damping_ratios"),
    "solve_modes.no_limit": ("frame", "c.solve_modes(frame(), 0, 0.0)", V, r"count"),
    "solve_modes.max_frequency_nan": ("frame", "c.solve_modes(frame(), 3, nan)", V, r"max_frequency_hz"),
    # 9000 DOFs: a dense eigen-solution of 4.2 GiB
    "solve_modes.too_many_dofs": ("frame", "s = frame_spec(span=1500.0, h=1.0); c.solve_modes(c.FrameBridge(s), 3)",
                                  V, r"element_length"),
    "rayleigh_modal_ratios.alpha_nan": ("frame", "c.rayleigh_modal_ratios(nan, 0.0, [1.0])", V, r"alpha"),
    "rayleigh_modal_ratios.2d": ("frame", "c.rayleigh_modal_ratios(1.0, 0.0, np.ones((2, 2)))", V,
                                 r"frequencies_hz"),
    "run_frame.t_end_nan": ("frame", "frame_run(t_end=nan)", V, r"t_end"),
    "run_frame.beta_nan": ("frame", "frame_run(beta=nan)", V, r"beta"),
    "run_frame.record_off": ("frame", "frame_run(record_x=[50.0])", V, r"record_x\[0\]"),
    # ---- the track: its spec and build_track
    "track.default_spec": ("track", "c.build_track(c.TrackSpec())", V, r"track\.spans_m"),
    "track.default_spec_and_bridge": ("track", "c.build_track(c.TrackSpec(), c.ModalBridge())", V,
                                      r"frequencies_hz"),
    # 2e301 elements: meshed as 272 DOFs (the element count overflowed)
    "track.rail_element_tiny": ("track", "s = slab_spec(); s.rail.element_length = 1e-300; c.build_track(s)", V,
                                r"track\.rail\.element_length_m"),
    # this and the next three exhausted the memory: the process was killed (SIGKILL)
    "track.rail_element_small": ("track", "s = slab_spec(); s.rail.element_length = 1e-9; c.build_track(s)", V,
                                 r"track\.rail\.element_length_m"),
    "track.approach_huge": ("track", "s = slab_spec(); s.approach = 1e12; c.build_track(s)", V,
                            r"track\.rail\.element_length_m"),
    "track.spans_huge": ("track", "s = slab_spec(); s.spans = [1e15]; c.build_track(s)", V,
                         r"track\.rail\.element_length_m"),
    "track.fastener_spacing_tiny": ("track", "s = slab_spec(); f = s.fastener; f.spacing = 1e-9; s.fastener = f; "
                                             "r = s.rail; r.element_length = 5e-10; s.rail = r; c.build_track(s)", V,
                                    r"track\.rail\.element_length_m"),
    # 1e8 isolators per beam 1e-8 m apart: hung, allocating
    "track.ladder_isolators_huge": ("track", "s = ladder_spec(); l = s.ladder; l.isolators_per_beam = 10**8; "
                                             "l.isolator_pitch = 1e-8; l.first_isolator = 0.1; s.ladder = l; "
                                             "c.build_track(s)", V, r"track\.ladder\.isolator\.per_beam"),
    "track.ladder_beam_element_tiny": ("track", "s = ladder_spec(); l = s.ladder; b = l.beam; "
                                                "b.element_length = 1e-300; l.beam = b; s.ladder = l; "
                                                "c.build_track(s)", V, r"track\.ladder\.beam\.element_length_m"),
    "track.ladder_fasteners_beyond_unit": ("track", "s = ladder_spec(); l = s.ladder; l.fasteners_per_unit = 10**9; "
                                                    "s.ladder = l; c.build_track(s)", V,
                                           r"track\.ladder\.fasteners_per_unit"),
    "track.spans_not_the_deck": ("track", "s = slab_spec(); s.spans = [3.0]; c.build_track(s, modal())", V,
                                 r"track\.spans_m"),
    "track.bridge_theta_shape": ("track", "b = modal(); b.theta = np.zeros((11, 3)); s = slab_spec(); s.spans = []; "
                                          "c.build_track(s, b)", V, r"theta"),
    "track.type_from_string": ("track", "c.track_type_from_string('rail')", V, r"track\.type"),
    "track.beam_theory_from_string": ("track", "c.beam_theory_from_string('bernoulli')", V, r"track\.rail\.beam"),
    # ---- the assembled TrackBridgeModel's queries and the plane element functions
    "tbm.no_constructor": ("track_model", "c.TrackBridgeModel()", T, r"tblad\._core\.TrackBridgeModel"),
    "tbm.rail_dofs_rail": ("track_model", "slab_track().rail_dofs(2, 'vertical')", V, r"rail"),
    "tbm.rail_dofs_direction": ("track_model", "slab_track().rail_dofs(0, 'up')", V, r"direction"),
    # an int direction: a RuntimeError "Unable to cast Python instance of type <class 'int'>"
    "tbm.rail_dofs_direction_int": ("track_model", "slab_track().rail_dofs(0, 7)", T, r"direction"),
    # x = nan answered "outside the track" (no DOFs, zero flexibility), silently
    "tbm.rail_at_nan": ("track_model", "slab_track().rail_at(0, 'vertical', nan)", V, r"x"),
    "tbm.rail_at_rail": ("track_model", "slab_track().rail_at(-1, 'vertical', 1.0)", V, r"rail"),
    "tbm.rail_operator_nan": ("track_model", "slab_track().rail_operator(0, 'vertical', np.array([0.0, nan]))", V,
                              r"xs\[1\]"),
    "tbm.rail_operator_order": ("track_model", "slab_track().rail_operator(0, 'vertical', np.array([1.0]), 3)", V,
                                r"order"),
    "tbm.rail_derivative_nan": ("track_model", "slab_track().rail_derivative(0, 'lateral', nan, 1)", V, r"x"),
    "tbm.rail_derivative_order": ("track_model", "slab_track().rail_derivative(0, 'lateral', 1.0, -1)", V,
                                  r"order"),
    "tbm.rail_local_flexibility_nan": ("track_model", "slab_track().rail_local_flexibility('vertical', nan)", V,
                                       r"x"),
    "tbm.sleeper_on_slab_track": ("track_model", "slab_track().sleeper_vertical_at(0, 0, 1.0)", V, r"unit"),
    "tbm.sleeper_beam": ("track_model", "m = ladder_track(); m.sleeper_vertical_at(0, 2, m.sleepers[0].x_centre)",
                         V, r"beam"),
    # the frame's lateral at nan (a NaN weight) or 1e6 m off its unit (extrapolated): silently
    "tbm.sleeper_lateral_nan": ("track_model", "ladder_track().sleeper_lateral_at(0, nan)", V, r"x"),
    "tbm.sleeper_lateral_off_unit": ("track_model", "ladder_track().sleeper_lateral_at(0, 1e6)", V, r"x"),
    "tbm.probe_unknown": ("track_model", "slab_track().probe('nope')", V, r"probe"),
    "tbm.probe_value_short": ("track_model", "slab_track().probes[0].value(np.zeros(2))", V, r"u"),
    # the element functions returned inf, NaN or a negative mass, silently
    "beam.plane_stiffness_L0": ("track_model", "c.plane_beam_stiffness(1e6, 0.0)", V, r"L"),
    "beam.plane_stiffness_EI_nan": ("track_model", "c.plane_beam_stiffness(nan, 1.0)", V, r"EI"),
    "beam.plane_mass_negative": ("track_model", "c.plane_beam_mass(-60.0, 1.0, c.MassKind.lumped)", V, r"m"),
    "beam.timoshenko_phi_kGA0": ("track_model", "c.timoshenko_phi(1e6, 0.0, 1.0)", V, r"kGA"),
    "beam.timoshenko_stiffness_phi_m1": ("track_model", "c.timoshenko_beam_stiffness(1e6, -1.0, 1.0)", V, r"phi"),
    "beam.timoshenko_mass_L0": ("track_model", "c.timoshenko_beam_mass(60.0, 1.0, 0.1, 0.0, c.MassKind.consistent)",
                                V, r"L"),
    "beam.timoshenko_shape_off": ("track_model", "c.timoshenko_shape(5.0, 1.0, 0.1)", V, r"s"),
    "beam.timoshenko_d2_phi_nan": ("track_model", "c.timoshenko_shape_d2(0.5, 1.0, nan)", V, r"phi"),
    "beam.clamped_flexibility_EI0": ("track_model", "c.clamped_point_flexibility(0.5, 1.0, 0.0, 0.1)", V, r"EI"),
    # ---- vehicles, trains and their modes
    "rigid_body.dofs_count": ("vehicle", "c.RigidBody().dofs = [True]", V, r"dofs"),
    "rigid_body.cg_count": ("vehicle", "c.RigidBody().cg = [1.0, 2.0]", V, r"cg"),
    "rigid_body.cg_2d": ("vehicle", "c.RigidBody().cg = np.zeros((3, 3))", V, r"cg"),
    "rigid_body.cg_not_numbers": ("vehicle", "c.RigidBody().cg = 'ab'", T, r"cg"),
    "spring.stiffness_count": ("vehicle", "c.SuspensionSpring().stiffness = [1.0, 2.0, 3.0, 4.0]", V, r"stiffness"),
    "vehicle_spec.default": ("vehicle", "c.assemble_vehicle(c.VehicleSpec())", V, r"bodies"),
    "vehicle_spec.cg_nan": ("vehicle", "s = c.two_bogie_car_spec(c.CarParams()); b = s.bodies; b[0].cg = [nan, 0, 1]; "
                                       "s.bodies = b; c.assemble_vehicle(s)", V, r"bodies\[0\]\.cg\[0\]"),
    "vehicle_spec.stiffness_inf": ("vehicle", "s = c.two_bogie_car_spec(c.CarParams()); sp = s.springs; "
                                              "sp[0].stiffness = [inf, 0, 1]; s.springs = sp; c.assemble_vehicle(s)",
                                   V, r"springs\[0\]\.stiffness\[0\]"),
    "static.no_wheelsets": ("vehicle", "s = c.two_bogie_car_spec(c.CarParams()); s.wheelsets = []; "
                                       "c.static_on_rigid_rails(c.assemble_vehicle(s))", V, r"wheelsets"),
    "make_train.empty": ("vehicle", "c.make_train([], [])", V, r"vehicles"),
    "make_train.offsets_short": ("vehicle", "c.make_train([car()], [])", V, r"offsets"),
    "make_train.offset_nan": ("vehicle", "c.make_train([car()], [nan])", V, r"offsets\[0\]"),
    "make_train.offsets_decreasing": ("vehicle", "c.make_train([car(), car()], [10.0, 0.0])", V, r"offsets\[1\]"),
    "make_train.not_vehicles": ("vehicle", "c.make_train([car(), 2], [0.0, 30.0])", T, r"vehicles\[1\]"),
    # a list of 1e6 cars was copied into C++ first (17 GB): the process killed for memory
    "make_train.too_many": ("vehicle", "c.make_train([car()] * 10**6, [0.0] * 10**6)", V, r"vehicles"),
    "uniform_train.zero_cars": ("vehicle", "c.uniform_train(car(), 0, 22.5)", V, r"n_cars"),
    "uniform_train.too_many": ("vehicle", "c.uniform_train(car(), 10**7, 22.5)", V, r"n_cars"),
    "uniform_train.length_nan": ("vehicle", "c.uniform_train(car(), 2, nan)", V, r"car_length"),
    "uniform_train.offsets_overflow": ("vehicle", "c.uniform_train(car(), 3, 1e308)", V, r"offsets\[2\]"),
    "vehicle_modes.held_out_of_range": ("vehicle", "c.vehicle_modes(car(), [100])", V, r"held"),
    "vehicle_modes.held_all": ("vehicle", "c.vehicle_modes(car(), list(range(27)))", V, r"held"),
    # a str: a RuntimeError "Unable to cast Python instance of type <class 'str'>"
    "vehicle_modes.held_not_ints": ("vehicle", "c.vehicle_modes(car(), 'abc')", T, r"held"),
    "rigid_motion.default_spec": ("vehicle", "c.rigid_motion(c.VehicleSpec(), [0, 0, 0], [0, 0, 0], [0, 0, 0])", V,
                                  r"bodies"),
    # a NaN translation gave a NaN motion, silently
    "rigid_motion.translation_nan": ("vehicle", "c.rigid_motion(c.two_bogie_car_spec(c.CarParams()), [nan, 0, 0], "
                                                "[0, 0, 0], [0, 0, 0])", V, r"translation\[0\]"),
    "rigid_motion.rotation_2d": ("vehicle", "c.rigid_motion(c.two_bogie_car_spec(c.CarParams()), [0, 0, 0], "
                                            "np.zeros((3, 3)), [0, 0, 0])", V, r"rotation"),
    "car_params.mass_nan": ("vehicle", "p = c.CarParams(); p.carbody_mass = nan; c.metro_b_car(p)", V,
                            r"carbody_mass"),
    # car_heights did not check its parameters: NaN heights and a negative radius went through
    "car_heights.h1_nan": ("vehicle", "p = c.CarParams(); p.h1 = nan; c.car_heights(p)", V, r"h1"),
    "car_heights.radius_negative": ("vehicle", "p = c.CarParams(); p.wheel_radius = -1.0; c.car_heights(p)", V,
                                    r"wheel_radius"),
    "car_params.wheelbase": ("vehicle", "p = c.CarParams(); p.half_wheelbase = 10.0; c.two_bogie_car_spec(p)", V,
                             r"half_wheelbase"),
    # ---- the hertz-creep contact functions
    "hertz.friction_nan": ("contact", "p = c.HertzCreepParams(); p.friction = nan; p.validate()", V, r"friction"),
    "hertz_forces.default_state": ("contact", "c.hertz_creep_forces(c.HertzCreepParams(), c.WheelsetRef(), "
                                              "c.WheelsetContactState())", V, r"speed"),
    # the state's NaN and inf gave NaN and inf forces, silently
    "hertz_forces.dz_nan": ("contact", "c.hertz_creep_forces(c.HertzCreepParams(), c.WheelsetRef(), "
                                       "contact_state(dz=[nan, -1e-4]))", V, r"state\.dz\[0\]"),
    "hertz_forces.dy_inf": ("contact", "c.hertz_creep_forces(c.HertzCreepParams(), c.WheelsetRef(), "
                                       "contact_state(dy=inf))", V, r"state\.dy"),
    "hertz_forces.yaw_rate_nan": ("contact", "c.hertz_creep_forces(c.HertzCreepParams(), c.WheelsetRef(), "
                                             "contact_state(yaw_dot=nan))", V, r"state\.yaw_dot"),
    "hertz_forces.b0_nan": ("contact", "w = c.WheelsetRef(); w.b0 = nan; "
                                       "c.hertz_creep_forces(c.HertzCreepParams(), w, contact_state())", V,
                            r"wheelset\.b0"),
    "contact_state.dz_count": ("contact", "c.WheelsetContactState().dz = [1.0]", V, r"dz"),
    "hertz_constant.nan": ("contact", "c.hertz_constant(nan)", V, r"wheel_radius"),
    "hertz_ellipse.P_inf": ("contact", "c.hertz_contact_ellipse(inf, 0.42, 0.3, 2e11, 0.3)", V, r"P"),
    "hertz_ellipse.poisson": ("contact", "c.hertz_contact_ellipse(1e5, 0.42, 0.3, 2e11, 0.7)", V, r"poisson"),
    "kalker.ratio_nan": ("contact", "c.kalker_coefficients(nan, 0.3)", V, r"a_over_b"),
    # P = nan or < 0 returned zero coefficients, P = inf infinite ones, bad parameters NaN: silently
    "kalker_creep.P_nan": ("contact", "c.kalker_creep_coefficients(c.HertzCreepParams(), nan)", V, r"P"),
    "kalker_creep.P_negative": ("contact", "c.kalker_creep_coefficients(c.HertzCreepParams(), -1e5)", V, r"P"),
    "kalker_creep.young_nan": ("contact", "p = c.HertzCreepParams(); p.young = nan; "
                                          "c.kalker_creep_coefficients(p, 1e5)", V, r"young"),
    "kalker_creep.rail_radius_nan": ("contact", "p = c.HertzCreepParams(); p.rail_profile_radius = nan; "
                                                "c.kalker_creep_coefficients(p, 1e5)", V, r"rail_profile_radius"),
    # SHE's factor of F = nan was nan, of F < 0 above 1, of muP = nan zero
    "she.F_nan": ("contact", "c.shen_hedrick_elkins_factor(nan, 1e3)", V, r"F"),
    "she.F_negative": ("contact", "c.shen_hedrick_elkins_factor(-1e3, 1e3)", V, r"F"),
    "she.muP_nan": ("contact", "c.shen_hedrick_elkins_factor(1e3, nan)", V, r"muP"),
    # ---- the coupled run: its options, irregularity, train and the IDA options
    "irregularity.z_left_2d": ("coupled", "c.RailIrregularity().z_left = np.zeros((3, 3))", V,
                               r"irregularity\.z_left"),
    "irregularity.dx_zero": ("coupled", "i = irregularity(4); i.dx = 0.0; i.validate()", V, r"irregularity\.dx"),
    "irregularity.lengths_differ": ("coupled", "irregularity(4, z_left=np.zeros(5)).validate()", V,
                                    r"irregularity"),
    "irregularity.only_some_empty": ("coupled", "i = c.RailIrregularity(); i.z_right = np.zeros(3); i.validate()", V,
                                     r"irregularity\.z_left"),
    "irregularity.x0_nan": ("coupled", "irregularity(4, x0=nan).validate()", V, r"irregularity\.x0"),
    "simulate.default_options": ("coupled", "c.simulate_coupled(slab_track(), train1(), c.RailIrregularity(), "
                                            "c.CoupledOptions())", V, r"speed"),
    "simulate.speed_nan": ("coupled", "run(speed=nan)", V, r"speed"),
    "simulate.speed_inf": ("coupled", "run(speed=inf)", V, r"speed"),
    "simulate.dt_nan": ("coupled", "run(dt=nan)", V, r"dt"),
    "simulate.dt_too_coarse": ("coupled", "run(dt=0.1)", V, r"dt"),
    # gamma = beta = inf: refused as "train.vehicles[0]: effective stiffness not positive definite"
    "simulate.gamma_inf": ("coupled", "run(gamma=inf, beta=inf)", V, r"gamma"),
    # x_front_start = nan was reported as x_last_end's fault, x_last_end = inf as dt's
    "simulate.x_front_start_nan": ("coupled", "run(x_front_start=nan)", V, r"x_front_start"),
    "simulate.x_last_end_inf": ("coupled", "run(x_last_end=inf)", V, r"x_last_end"),
    "simulate.x_last_end_behind": ("coupled", "run(x_last_end=-30.0)", V, r"x_last_end"),
    "simulate.record_every_zero": ("coupled", "run(record_every=0)", V, r"record_every"),
    "simulate.max_iterations_zero": ("coupled", "run(max_iterations=0)", V, r"max_iterations"),
    "simulate.substep_levels_negative": ("coupled", "run(substep_levels=-1)", V, r"substep_levels"),
    "simulate.substep_levels_huge": ("coupled", "run(substep_levels=9)", V, r"substep_levels"),
    # max_steps < 0 was taken as "no limit", silently
    "simulate.max_steps_negative": ("coupled", "run(max_steps=-5)", V, r"max_steps"),
    "simulate.window_zero": ("coupled", "run(flexibility_window=0.0)", V, r"flexibility_window"),
    "simulate.gravity_nan": ("coupled", "run(gravity=nan)", V, r"gravity"),
    "simulate.force_tolerance_nan": ("coupled", "run(force_tolerance=nan)", V, r"force_tolerance"),
    "simulate.hertz_conicity_zero": ("coupled", "o = opts(); h = o.hertz; h.conicity = 0.0\n"
                                                "run(contact=c.ContactModel.hertz_creep, hertz=h)", V, r"conicity"),
    "simulate.irregularity_too_short": ("coupled", "run(irr=irregularity(4, x0=0.0))", V, r"irregularity"),
    "simulate.irregularity_nan": ("coupled", "z = np.zeros(4000); z[5] = nan; run(irr=irregularity(z_left=z))", V,
                                  r"irregularity\.z_left"),
    "simulate.train_without_wheelsets": ("coupled", "s = c.two_bogie_car_spec(c.CarParams()); s.wheelsets = []; "
                                                    "run(train=c.make_train([c.assemble_vehicle(s)], [0.0]))", V,
                                         r"train\.vehicles\[0\]"),
    # 2000 cars, 8000 wheelsets: the dense channel matrices alone 26 GiB
    "simulate.train_too_long": ("coupled", "run(train=c.uniform_train(car(), 2000, 22.5), x_front_start=14.0)", V,
                                r"train"),
    "simulate.track_none": ("coupled", "c.simulate_coupled(None, train1(), c.RailIrregularity(), opts())", T,
                            r"simulate_coupled\(\)"),
    "ida.corresponding": ("coupled", "c.simulate_coupled_ida(slab_track(), train1(), c.RailIrregularity(), opts(), "
                                     "c.IdaOptions())", V, r"contact"),
    "ida.rtol_nan": ("coupled", "m, o = ida_case(); i = c.IdaOptions(); i.rtol = nan\n"
                                "c.simulate_coupled_ida(m, train1(), c.RailIrregularity(), o, i)", V, r"rtol"),
    "ida.max_order": ("coupled", "m, o = ida_case(); i = c.IdaOptions(); i.max_order = 9\n"
                                 "c.simulate_coupled_ida(m, train1(), c.RailIrregularity(), o, i)", V, r"max_order"),
    # max_step = nan was skipped (IDA's choice), max_steps = 0 became SUNDIALS' default of 500
    "ida.max_step_nan": ("coupled", "m, o = ida_case(); i = c.IdaOptions(); i.max_step = nan\n"
                                    "c.simulate_coupled_ida(m, train1(), c.RailIrregularity(), o, i)", V, r"max_step"),
    "ida.max_steps_zero": ("coupled", "m, o = ida_case(); i = c.IdaOptions(); i.max_steps = 0\n"
                                      "c.simulate_coupled_ida(m, train1(), c.RailIrregularity(), o, i)", V,
                           r"max_steps"),
}

GROUP_TIMEOUT_S = 120


def _run_children(probes):
    """Runs [(name, code)] in child interpreters; {name: outcome dict}. A child that dies fails
    the probe it was in ({"crashed": description}) and a new one takes the rest."""
    results, todo = {}, list(probes)
    while todo:
        try:
            p = subprocess.run([sys.executable, "-c", CHILD], input=json.dumps(todo), capture_output=True,
                               text=True, timeout=GROUP_TIMEOUT_S)
            out, why = p.stdout, f"the child died with return code {p.returncode}: {p.stderr[-500:]}"
        except subprocess.TimeoutExpired as e:
            out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
            why = f"the child ran past {GROUP_TIMEOUT_S} s"
        started = None
        for line in out.splitlines():
            if line.startswith("START "):
                started = line[6:]
            elif line.startswith("RESULT "):
                r = json.loads(line[7:])
                results[r["name"]] = r
                started = None
        if started is not None:  # it died in this probe
            results[started] = {"name": started, "crashed": why}
        elif not any(n in results for n, _ in todo):  # died in the prelude: all of them fail
            results.update({n: {"name": n, "crashed": why} for n, _ in todo})
        todo = [(n, code) for n, code in todo if n not in results]
    return results


_RESULTS = {}


def _outcome(name):
    group = PROBES[name][0]
    if group not in _RESULTS:
        _RESULTS[group] = _run_children([(n, p[1]) for n, p in PROBES.items() if p[0] == group])
    return _RESULTS[group][name]


@pytest.mark.parametrize("name", list(PROBES))
def test_bad_input_is_a_clean_error_naming_the_argument(name):
    _, code, kind, field = PROBES[name]
    r = _outcome(name)
    assert "crashed" not in r, f"{name}: crashed: {r['crashed']}\n  probe: {code}"
    assert r["raised"] is not None, f"{name}: silently accepted\n  probe: {code}"
    assert r["value_error" if kind is ValueError else "type_error"], (
        f"{name}: raised {r['raised']}, not a {kind.__name__}: {r['message']}")
    assert re.match(field + ": ", r["message"]), (
        f"{name}: the message does not start with the argument ({field}): {r['message']}")


def test_the_valid_objects_the_probes_spoil_are_accepted():
    """The probes' starting points run: a refusal is then the spoiled field's, not the set-up's."""
    r = _run_children([("valid", "beam_run(); fryba(); modal_run(); frame_run(); modal().w_at(5.0)\n"
                                 "c.solve_modes(frame(), 3); c.build_track(ladder_spec()); run()\n"
                                 "c.hertz_creep_forces(c.HertzCreepParams(), c.WheelsetRef(), contact_state())\n"
                                 "irregularity().validate(); run(irr=irregularity())\n"
                                 "m, o = ida_case(); c.simulate_coupled_ida(m, train1(), c.RailIrregularity(), o, "
                                 "c.IdaOptions()) if c.has_ida else None")])["valid"]
    assert "crashed" not in r and r["raised"] is None, r


def test_a_crash_fails_only_its_probe():
    """The grouping still catches a crash: a probe that kills its child (SIGSEGV by a null read)
    fails with the child's return code, and the probes after it run in a new child."""
    r = _run_children([("before", "x = 1"), ("segfault", "import ctypes; ctypes.string_at(0)"),
                       ("after", "c.hertz_constant(nan)")])
    assert r["before"]["raised"] is None
    assert "return code -11" in r["segfault"]["crashed"]
    assert r["after"]["value_error"] and r["after"]["message"].startswith("wheel_radius: ")
