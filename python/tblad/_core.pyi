"""
tblad compiled core: Newmark/IDA integrators, beams, moving loads, coupled runs
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import scipy.sparse
import typing
__all__: list[str] = ['BeamTheory', 'BearingSpec', 'CONSTRAINT_NEWMARK_GAMMA', 'CarHeights', 'CarParams', 'ConnectionForce', 'ContactEllipse', 'ContactGeometryTable', 'ContactLoss', 'ContactModel', 'CoupledOptions', 'CoupledResult', 'CreepCoefficients', 'FastenerSpec', 'FrameBridge', 'FrameBridgeSpec', 'FrameModes', 'GRAVITY', 'GirderSpec', 'HertzCreepParams', 'IdaOptions', 'IdaStats', 'InputError', 'KalkerCoefficients', 'LadderBeamSpec', 'LadderSpec', 'MassKind', 'ModalBridge', 'MovingLoadRecord', 'NewmarkOptions', 'PierSpec', 'Probe', 'RIGID', 'RailDirection', 'RailIrregularity', 'RailSpec', 'RayleighCoefficients', 'RigidBody', 'SimulationError', 'SlabSpec', 'SleeperUnit', 'SolverKind', 'SupportSpec', 'SuspensionSpring', 'TrackBridgeModel', 'TrackSpec', 'TrackSpringDamper', 'TrackType', 'Train', 'UnconvergedStep', 'VehicleMode', 'VehicleModel', 'VehicleSpec', 'VehicleStatic', 'WheelsetContactForces', 'WheelsetContactState', 'WheelsetRef', 'WheelsetSpec', 'assemble_vehicle', 'beam_theory_from_string', 'build_track', 'car_heights', 'clamped_point_flexibility', 'fryba_moving_forces', 'has_ida', 'hertz_constant', 'hertz_contact_ellipse', 'hertz_creep_forces', 'kalker_coefficients', 'kalker_creep_coefficients', 'make_modal_bridge', 'make_train', 'metro_b_car', 'plane_beam_mass', 'plane_beam_stiffness', 'rayleigh_from_frequencies', 'rayleigh_modal_ratios', 'rigid_motion', 'run_frame_moving_load', 'run_modal_moving_load', 'run_moving_load', 'shen_hedrick_elkins_factor', 'simulate_coupled', 'simulate_coupled_ida', 'solve_modes', 'static_on_rigid_rails', 'timoshenko_beam_mass', 'timoshenko_beam_stiffness', 'timoshenko_phi', 'timoshenko_rotation_shape', 'timoshenko_shape', 'timoshenko_shape_d1', 'timoshenko_shape_d2', 'track_type_from_string', 'two_bogie_car_spec', 'uniform_train', 'vehicle_modes', 'wheelset_body_dofs']
class InputError(ValueError):
    pass
class SimulationError(RuntimeError):
    pass
class SolverKind:
    """
    Members:
    
      cholmod
    
      umfpack
    
      cholmod_simplicial
    """
    __members__: typing.ClassVar[dict[str, SolverKind]]
    cholmod: typing.ClassVar[SolverKind]
    cholmod_simplicial: typing.ClassVar[SolverKind]
    umfpack: typing.ClassVar[SolverKind]
    @typing.overload
    def __eq__(self, other: SolverKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: SolverKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class MassKind:
    """
    Members:
    
      consistent
    
      lumped
    """
    __members__: typing.ClassVar[dict[str, MassKind]]
    consistent: typing.ClassVar[MassKind]
    lumped: typing.ClassVar[MassKind]
    @typing.overload
    def __eq__(self, other: MassKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: MassKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class NewmarkOptions:
    """
    Newmark parameters: gamma = 1/2, beta = 1/4 (constant average acceleration, no numerical damping), dt in s
    """
    solver: SolverKind
    def __init__(self) -> None:
        ...
    @property
    def beta(self) -> float:
        ...
    @beta.setter
    def beta(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dt(self) -> float:
        ...
    @dt.setter
    def dt(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gamma(self) -> float:
        ...
    @gamma.setter
    def gamma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance(self) -> float:
        ...
    @tolerance.setter
    def tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RayleighCoefficients:
    def ratio_at(self, omega: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        damping ratio at circular frequency omega (rad/s)
        """
    @property
    def alpha(self) -> float:
        """
        mass-proportional coefficient (1/s)
        """
    @property
    def beta(self) -> float:
        """
        stiffness-proportional coefficient (s)
        """
class MovingLoadRecord:
    @property
    def acceleration(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def deflection(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def dofs(self) -> int:
        ...
    @property
    def steps(self) -> int:
        ...
    @property
    def times(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def wall_seconds(self) -> float:
        ...
class ModalBridge:
    """
    A bridge reduced to its modes, as the track sees it (modal_bridge.hpp). Fields are read-only numpy copies; assign whole arrays to change them, then call validate().
    """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def copy(self) -> ModalBridge:
        ...
    def lateral_at(self, x: typing.SupportsFloat | typing.SupportsIndex, z: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[1, n]"]:
        """
        (nm,) modal row of the lateral deck motion at x (m), height z above the shear centre (m): v - z*theta
        """
    def theta_at(self, x: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[1, n]"]:
        ...
    def v_at(self, x: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[1, n]"]:
        ...
    def validate(self) -> None:
        """
        checks sizes, x increasing, f > 0, 0 <= xi < 1; raises ValueError naming the field
        """
    def vertical_at(self, x: typing.SupportsFloat | typing.SupportsIndex, y: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[1, n]"]:
        """
        (nm,) modal row of the vertical deck motion at x (m), lateral offset y (m, + left): w + y*theta
        """
    def w_at(self, x: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[1, n]"]:
        ...
    @property
    def damping_ratios(self) -> numpy.ndarray:
        """
        (nm,) modal damping ratios (-)
        """
    @damping_ratios.setter
    def damping_ratios(self, arg1: typing.Any) -> None:
        ...
    @property
    def frequencies_hz(self) -> numpy.ndarray:
        """
        (nm,) natural frequencies (Hz), ascending
        """
    @frequencies_hz.setter
    def frequencies_hz(self, arg1: typing.Any) -> None:
        ...
    @property
    def kinds(self) -> list[str]:
        """
        list of nm str: vertical, lateral, torsional, longitudinal, pier
        """
    @kinds.setter
    def kinds(self, arg0: collections.abc.Sequence[str]) -> None:
        ...
    @property
    def modes(self) -> int:
        ...
    @property
    def theta(self) -> numpy.ndarray:
        """
        (ns, nm) torsion (rad, about +x)
        """
    @theta.setter
    def theta(self, arg1: typing.Any) -> None:
        ...
    @property
    def v(self) -> numpy.ndarray:
        """
        (ns, nm) lateral shape (m, y left)
        """
    @v.setter
    def v(self, arg1: typing.Any) -> None:
        ...
    @property
    def v_slope(self) -> numpy.ndarray:
        """
        (ns, nm) dv/dx (-); all zero or empty = estimated
        """
    @v_slope.setter
    def v_slope(self, arg1: typing.Any) -> None:
        ...
    @property
    def w(self) -> numpy.ndarray:
        """
        (ns, nm) vertical shape (m per unit modal coordinate, z up)
        """
    @w.setter
    def w(self, arg1: typing.Any) -> None:
        ...
    @property
    def w_slope(self) -> numpy.ndarray:
        """
        (ns, nm) dw/dx (-); all zero or empty = estimated
        """
    @w_slope.setter
    def w_slope(self, arg1: typing.Any) -> None:
        ...
    @property
    def x(self) -> numpy.ndarray:
        """
        (ns,) deck stations along the shear-centre line (m)
        """
    @x.setter
    def x(self, arg1: typing.Any) -> None:
        ...
    @property
    def x_begin(self) -> float:
        ...
    @property
    def x_end(self) -> float:
        ...
class GirderSpec:
    """
    girder section and mass (SI)
    """
    def __init__(self) -> None:
        ...
    @property
    def A(self) -> float:
        ...
    @A.setter
    def A(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def E(self) -> float:
        ...
    @E.setter
    def E(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def G(self) -> float:
        ...
    @G.setter
    def G(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Iy(self) -> float:
        """
        vertical bending (m^4)
        """
    @Iy.setter
    def Iy(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def Iz(self) -> float:
        """
        lateral bending (m^4)
        """
    @Iz.setter
    def Iz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def J(self) -> float:
        ...
    @J.setter
    def J(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def added_mass(self) -> float:
        """
        secondary dead load (kg/m)
        """
    @added_mass.setter
    def added_mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def added_polar_mass(self) -> float:
        """
        (kg*m^2/m)
        """
    @added_polar_mass.setter
    def added_polar_mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mass(self) -> float:
        """
        structural mass (kg/m)
        """
    @mass.setter
    def mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def polar_mass(self) -> float:
        """
        (kg*m^2/m)
        """
    @polar_mass.setter
    def polar_mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PierSpec:
    """
    solid rectangular pier (SI)
    """
    def __init__(self) -> None:
        ...
    @property
    def E(self) -> float:
        ...
    @E.setter
    def E(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def G(self) -> float:
        ...
    @G.setter
    def G(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def density(self) -> float:
        ...
    @density.setter
    def density(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def height(self) -> float:
        ...
    @height.setter
    def height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def top_mass(self) -> float:
        ...
    @top_mass.setter
    def top_mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def width_x(self) -> float:
        ...
    @width_x.setter
    def width_x(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def width_y(self) -> float:
        ...
    @width_y.setter
    def width_y(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BearingSpec:
    def __init__(self) -> None:
        ...
    @property
    def stiffness(self) -> typing.Annotated[list[float], "FixedSize(6)"]:
        """
        [kx, ky, kz (N/m), krx, kry, krz (N*m/rad)]; 0 free, RIGID (inf) rigid
        """
    @stiffness.setter
    def stiffness(self, arg1: typing.Any) -> None:
        ...
    @property
    def y(self) -> float:
        """
        lateral position (m, + left)
        """
    @y.setter
    def y(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SupportSpec:
    has_pier: bool
    pier: PierSpec
    def __init__(self) -> None:
        ...
    @property
    def bearings(self) -> list[BearingSpec]:
        ...
    @bearings.setter
    def bearings(self, arg0: collections.abc.Sequence[BearingSpec]) -> None:
        ...
    @property
    def foundation(self) -> typing.Annotated[list[float], "FixedSize(6)"]:
        """
        pier base springs [kx, ky, kz, krx, kry, krz]; RIGID = fixed
        """
    @foundation.setter
    def foundation(self, arg1: typing.Any) -> None:
        ...
class FrameBridgeSpec:
    """
    input of the 3-D frame bridge (bridge.hpp)
    """
    continuous: bool
    girder: GirderSpec
    mass_kind: MassKind
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        ...
    @property
    def bearing_depth(self) -> float:
        ...
    @bearing_depth.setter
    def bearing_depth(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def element_length(self) -> float:
        ...
    @element_length.setter
    def element_length(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def joint_gap(self) -> float:
        ...
    @joint_gap.setter
    def joint_gap(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def spans(self) -> list[float]:
        ...
    @spans.setter
    def spans(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def supports(self) -> list[SupportSpec]:
        ...
    @supports.setter
    def supports(self, arg0: collections.abc.Sequence[SupportSpec]) -> None:
        ...
class FrameBridge:
    """
    the assembled 3-D frame bridge (immutable)
    """
    def __init__(self, spec: FrameBridgeSpec) -> None:
        ...
    def deflection_influence(self, record_x: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], record_y: typing.SupportsFloat | typing.SupportsIndex, query_x: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], load_y: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (records, queries) deflection (m, down +) at record points per unit downward force (N)
        """
    def on_deck(self, x: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        ...
    @property
    def dofs(self) -> int:
        """
        reduced DOFs (after rigid constraints)
        """
    @property
    def eliminated(self) -> int:
        ...
    @property
    def full_dofs(self) -> int:
        ...
    @property
    def full_mass(self) -> scipy.sparse.csc_matrix:
        ...
    @property
    def full_stiffness(self) -> scipy.sparse.csc_matrix:
        ...
    @property
    def girder_nodes(self) -> list[int]:
        ...
    @property
    def girder_x(self) -> numpy.ndarray:
        ...
    @property
    def length(self) -> float:
        ...
    @property
    def mass(self) -> scipy.sparse.csc_matrix:
        """
        reduced M (scipy.sparse)
        """
    @property
    def node_is_pier(self) -> list[bool]:
        ...
    @property
    def node_positions(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        (n, 3) node coordinates (m)
        """
    @property
    def stiffness(self) -> scipy.sparse.csc_matrix:
        """
        reduced K (scipy.sparse)
        """
    @property
    def support_x(self) -> list[float]:
        ...
    @property
    def transformation(self) -> scipy.sparse.csc_matrix:
        """
        u = T q
        """
class FrameModes:
    def full_shapes(self, bridge: FrameBridge) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def energy_shares(self) -> numpy.ndarray:
        """
        (nm, 5) kinetic-energy shares: vertical, lateral, torsional, longitudinal, pier
        """
    @property
    def frequencies_hz(self) -> numpy.ndarray:
        ...
    @property
    def kinds(self) -> list[str]:
        ...
    @property
    def shapes(self) -> numpy.ndarray:
        """
        (dofs, nm) reduced coordinates, mass-normalised
        """
class TrackType:
    """
    Members:
    
      ladder
    
      slab
    
      deck
    """
    __members__: typing.ClassVar[dict[str, TrackType]]
    deck: typing.ClassVar[TrackType]
    ladder: typing.ClassVar[TrackType]
    slab: typing.ClassVar[TrackType]
    @typing.overload
    def __eq__(self, other: TrackType) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: TrackType) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class RailDirection:
    """
    Members:
    
      vertical
    
      lateral
    """
    __members__: typing.ClassVar[dict[str, RailDirection]]
    lateral: typing.ClassVar[RailDirection]
    vertical: typing.ClassVar[RailDirection]
    @typing.overload
    def __eq__(self, other: RailDirection) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: RailDirection) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class TrackSpringDamper:
    """
    A linear spring-damper: k (N/m), c (N*s/m)
    """
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, k: typing.SupportsFloat | typing.SupportsIndex, c: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def c(self) -> float:
        """
        damping (N*s/m)
        """
    @c.setter
    def c(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k(self) -> float:
        """
        stiffness (N/m)
        """
    @k.setter
    def k(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BeamTheory:
    """
    Bending theory of the rail elements
    
    Members:
    
      euler
    
      timoshenko
    """
    __members__: typing.ClassVar[dict[str, BeamTheory]]
    euler: typing.ClassVar[BeamTheory]
    timoshenko: typing.ClassVar[BeamTheory]
    @typing.overload
    def __eq__(self, other: BeamTheory) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: BeamTheory) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class RailSpec:
    """
    The rails: plane beams in vertical and lateral bending, Euler-Bernoulli (Hermite) or Timoshenko elements (SI)
    """
    mass_kind: MassKind
    def __init__(self) -> None:
        ...
    @property
    def E(self) -> float:
        """
        Pa
        """
    @E.setter
    def E(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def G(self) -> float:
        """
        the shear modulus used (Pa)
        """
    @property
    def I_lateral(self) -> float:
        """
        m^4
        """
    @I_lateral.setter
    def I_lateral(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def I_vertical(self) -> float:
        """
        m^4
        """
    @I_vertical.setter
    def I_vertical(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def area(self) -> float:
        """
        m^2 (Timoshenko: shear area kappa*A, density mass/area)
        """
    @area.setter
    def area(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def beam(self) -> BeamTheory:
        """
        BeamTheory.euler or .timoshenko
        """
    @beam.setter
    def beam(self, arg0: BeamTheory) -> None:
        ...
    @property
    def element_length(self) -> float:
        """
        largest element (m), <= spacing/2
        """
    @element_length.setter
    def element_length(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mass(self) -> float:
        """
        kg/m
        """
    @mass.setter
    def mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def shear_coefficient_lateral(self) -> float:
        """
        kappa, lateral bending
        """
    @shear_coefficient_lateral.setter
    def shear_coefficient_lateral(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def shear_coefficient_vertical(self) -> float:
        """
        kappa, vertical bending
        """
    @shear_coefficient_vertical.setter
    def shear_coefficient_vertical(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def shear_modulus(self) -> float | None:
        """
        Pa; None: E/(2(1 + 0.3))
        """
    @shear_modulus.setter
    def shear_modulus(self, arg0: typing.SupportsFloat | typing.SupportsIndex | None) -> None:
        ...
class FastenerSpec:
    """
    Rail fasteners: spacing (m) and per-pad spring-dampers
    """
    lateral: TrackSpringDamper
    vertical: TrackSpringDamper
    def __init__(self) -> None:
        ...
    @property
    def spacing(self) -> float:
        """
        m
        """
    @spacing.setter
    def spacing(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SlabSpec:
    """
    Slab track: fasteners fixed to the deck
    """
    def __init__(self) -> None:
        ...
    @property
    def fastener_height(self) -> float:
        """
        m above the shear centre
        """
    @fastener_height.setter
    def fastener_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def first_fastener(self) -> float | None:
        """
        m from the deck's start; None: spacing/2
        """
    @first_fastener.setter
    def first_fastener(self, arg0: typing.SupportsFloat | typing.SupportsIndex | None) -> None:
        ...
class LadderBeamSpec:
    """
    A ladder unit's longitudinal PC beam (vertical bending)
    """
    mass_kind: MassKind
    def __init__(self) -> None:
        ...
    @property
    def E(self) -> float:
        """
        Pa
        """
    @E.setter
    def E(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def element_length(self) -> float:
        """
        m
        """
    @element_length.setter
    def element_length(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def height(self) -> float:
        """
        m
        """
    @height.setter
    def height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mass(self) -> float | None:
        """
        kg/m; None: unit_mass/(2*unit_length)
        """
    @mass.setter
    def mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex | None) -> None:
        ...
    @property
    def width(self) -> float:
        """
        m
        """
    @width.setter
    def width(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class LadderSpec:
    """
    The ladder track's units, isolators and buffer pads (SI)
    """
    beam: LadderBeamSpec
    isolator_shear: TrackSpringDamper
    isolator_vertical: TrackSpringDamper
    transverse_buffer: TrackSpringDamper
    def __init__(self) -> None:
        ...
    @property
    def buffer_positions(self) -> list[float]:
        """
        fractions of the unit length
        """
    @buffer_positions.setter
    def buffer_positions(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def fasteners_per_unit(self) -> int:
        ...
    @fasteners_per_unit.setter
    def fasteners_per_unit(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def first_fastener(self) -> float:
        ...
    @first_fastener.setter
    def first_fastener(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def first_isolator(self) -> float:
        ...
    @first_isolator.setter
    def first_isolator(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def frame_mass(self) -> float | None:
        ...
    @frame_mass.setter
    def frame_mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex | None) -> None:
        ...
    @property
    def frame_yaw_inertia(self) -> float | None:
        ...
    @frame_yaw_inertia.setter
    def frame_yaw_inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex | None) -> None:
        ...
    @property
    def isolator_pitch(self) -> float:
        ...
    @isolator_pitch.setter
    def isolator_pitch(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def isolators_per_beam(self) -> int:
        ...
    @isolators_per_beam.setter
    def isolators_per_beam(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def longitudinal_buffer(self) -> TrackSpringDamper:
        """
        recorded, not assembled (acts along x)
        """
    @longitudinal_buffer.setter
    def longitudinal_buffer(self, arg0: TrackSpringDamper) -> None:
        ...
    @property
    def unit_gap(self) -> float:
        ...
    @unit_gap.setter
    def unit_gap(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def unit_length(self) -> float:
        ...
    @unit_length.setter
    def unit_length(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def unit_mass(self) -> float:
        ...
    @unit_mass.setter
    def unit_mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def unit_starts(self) -> list[float]:
        """
        start x of every unit (m); empty: auto layout
        """
    @unit_starts.setter
    def unit_starts(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
class TrackSpec:
    """
    The track as data (SI); see docs/track.md and tblad.track
    """
    fastener: FastenerSpec
    ladder: LadderSpec
    rail: RailSpec
    slab: SlabSpec
    type: TrackType
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        raises ValueError naming the case-file field
        """
    @property
    def approach(self) -> float:
        """
        m on rigid ground beyond each deck end
        """
    @approach.setter
    def approach(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def connection_height(self) -> float:
        """
        m, isolator plane above the shear centre
        """
    @connection_height.setter
    def connection_height(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def eccentricity(self) -> float:
        """
        m, track centre from the shear centre
        """
    @eccentricity.setter
    def eccentricity(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gravity(self) -> float:
        """
        m/s^2
        """
    @gravity.setter
    def gravity(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rail_half_spacing(self) -> float:
        """
        m
        """
    @rail_half_spacing.setter
    def rail_half_spacing(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def spans(self) -> list[float]:
        """
        span lengths (m)
        """
    @spans.setter
    def spans(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
class Probe:
    """
    A named linear functional of the DOF vector: value = weights . u[dofs]
    """
    def __repr__(self) -> str:
        ...
    def value(self, u: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> float:
        ...
    @property
    def dofs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def unit(self) -> str:
        ...
    @property
    def weights(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class ConnectionForce:
    """
    A spring-damper of the track: force = k*(g.u[dofs]) + c*(g.v[dofs]), g.u = top - bottom (positive in extension)
    """
    def __repr__(self) -> str:
        ...
    @property
    def below(self) -> str:
        ...
    @property
    def c(self) -> float:
        ...
    @property
    def dofs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[m, 1]"]:
        ...
    @property
    def g(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def k(self) -> float:
        ...
    @property
    def kind(self) -> str:
        ...
    @property
    def on_bridge(self) -> bool:
        ...
    @property
    def rail(self) -> int:
        ...
    @property
    def unit(self) -> int:
        ...
    @property
    def x(self) -> float:
        ...
class SleeperUnit:
    """
    A ladder unit: two PC beams (vertical) and a rigid frame (Y, yaw)
    """
    @property
    def beam_dofs(self) -> list[list[int]]:
        ...
    @property
    def beam_nodes(self) -> list[float]:
        ...
    @property
    def end_dof(self) -> int:
        ...
    @property
    def first_dof(self) -> int:
        ...
    @property
    def lateral_dof(self) -> int:
        ...
    @property
    def on_bridge(self) -> bool:
        ...
    @property
    def x_begin(self) -> float:
        ...
    @property
    def x_centre(self) -> float:
        ...
    @property
    def x_end(self) -> float:
        ...
    @property
    def yaw_dof(self) -> int:
        ...
class TrackBridgeModel:
    """
    The assembled track-bridge system: track DOFs (rails, sleepers) then the bridge's modal coordinates; M, C, K symmetric scipy.sparse (ndof, ndof)
    """
    def connection_matrix(self) -> scipy.sparse.csc_matrix:
        """
        sparse (n_connections, ndof) G: elongations G u, forces k*(G u) + c*(G v)
        """
    def probe(self, name: str) -> Probe:
        ...
    def rail_at(self, rail: typing.SupportsInt | typing.SupportsIndex, direction: typing.Any, x: typing.SupportsFloat | typing.SupportsIndex) -> tuple:
        """
        (dofs, weights) of the rail displacement at x (m): rail 0 left / 1 right, 'vertical' (up) or 'lateral' (left); empty outside the modelled track
        """
    def rail_derivative(self, rail: typing.SupportsInt | typing.SupportsIndex, direction: typing.Any, x: typing.SupportsFloat | typing.SupportsIndex, order: typing.SupportsInt | typing.SupportsIndex) -> tuple:
        """
        (dofs, weights) of the rail's displacement (0), slope (1) or curvature (2) of the deflection line at x, with the elements' own shape functions
        """
    def rail_dofs(self, rail: typing.SupportsInt | typing.SupportsIndex, direction: typing.Any) -> list[int]:
        """
        DOF indices [w0, theta0, w1, theta1, ...] of a rail beam
        """
    def rail_local_flexibility(self, direction: typing.Any, x: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        m/N: static deflection of a unit point load at x in its own element with the nodes held (0 at nodes)
        """
    def rail_operator(self, rail: typing.SupportsInt | typing.SupportsIndex, direction: typing.Any, xs: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], order: typing.SupportsInt | typing.SupportsIndex = 0) -> scipy.sparse.csc_matrix:
        """
        sparse (len(xs), ndof): rows of rail_at (order 0) or rail_derivative (1, 2) at the points xs (m)
        """
    def sleeper_lateral_at(self, unit: typing.SupportsInt | typing.SupportsIndex, x: typing.SupportsFloat | typing.SupportsIndex) -> tuple:
        ...
    def sleeper_vertical_at(self, unit: typing.SupportsInt | typing.SupportsIndex, beam: typing.SupportsInt | typing.SupportsIndex, x: typing.SupportsFloat | typing.SupportsIndex) -> tuple:
        ...
    @property
    def C(self) -> scipy.sparse.csc_matrix:
        """
        damping
        """
    @property
    def K(self) -> scipy.sparse.csc_matrix:
        """
        stiffness
        """
    @property
    def M(self) -> scipy.sparse.csc_matrix:
        """
        mass (kg, kg*m, kg*m^2; 1 for modes)
        """
    @property
    def assembly_seconds(self) -> float:
        ...
    @property
    def bridge_begin(self) -> float:
        ...
    @property
    def bridge_end(self) -> float:
        ...
    @property
    def connection_below(self) -> list[str]:
        ...
    @property
    def connection_c(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_connections,) N*s/m
        """
    @property
    def connection_k(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_connections,) N/m
        """
    @property
    def connection_kinds(self) -> list[str]:
        ...
    @property
    def connection_x(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n_connections,) m
        """
    @property
    def connections(self) -> list[ConnectionForce]:
        ...
    @property
    def dof_counts(self) -> list[tuple[str, int]]:
        ...
    @property
    def fastener_x(self) -> list[float]:
        ...
    @property
    def first_modal_dof(self) -> int:
        ...
    @property
    def gravity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (ndof,) N: consistent gravity load of the track masses, -g on vertical translations
        """
    @property
    def gravity_ms2(self) -> float:
        """
        m/s^2: the g the gravity load was built with (a coupled run rescales it to its own)
        """
    @property
    def n_modes(self) -> int:
        ...
    @property
    def ndof(self) -> int:
        ...
    @property
    def probe_names(self) -> list[str]:
        ...
    @property
    def probes(self) -> list[Probe]:
        ...
    @property
    def rail_EI(self) -> list[float]:
        """
        [vertical, lateral] bending stiffness (N*m^2)
        """
    @property
    def rail_beam(self) -> BeamTheory:
        ...
    @property
    def rail_kGA(self) -> list[float]:
        """
        [vertical, lateral] shear stiffness kappa*G*A (N); inf for Euler
        """
    @property
    def rail_nodes(self) -> list[float]:
        """
        (nn,) m
        """
    @property
    def rail_rhoI(self) -> list[float]:
        """
        [vertical, lateral] rotary inertia rho*I (kg*m); 0 for Euler
        """
    @property
    def sleepers(self) -> list[SleeperUnit]:
        ...
    @property
    def track_type(self) -> str:
        ...
    @property
    def x_begin(self) -> float:
        ...
    @property
    def x_end(self) -> float:
        ...
class RigidBody:
    """
    A rigid body: mass (kg), inertias about its CG (kg·m², principal axes along the vehicle axes), CG (m, vehicle frame: x fwd, y left, z up from the rail top), DOF mask over (x, y, z, roll, pitch, yaw)
    """
    name: str
    def __init__(self) -> None:
        ...
    @property
    def cg(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        CG position (3,), m
        """
    @cg.setter
    def cg(self, arg1: typing.Any) -> None:
        ...
    @property
    def dofs(self) -> typing.Annotated[list[bool], "FixedSize(6)"]:
        """
        DOF mask, 6 booleans (x, y, z, roll, pitch, yaw)
        """
    @dofs.setter
    def dofs(self, arg1: collections.abc.Sequence[bool]) -> None:
        ...
    @property
    def inertia_pitch(self) -> float:
        ...
    @inertia_pitch.setter
    def inertia_pitch(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia_roll(self) -> float:
        ...
    @inertia_roll.setter
    def inertia_roll(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inertia_yaw(self) -> float:
        ...
    @inertia_yaw.setter
    def inertia_yaw(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mass(self) -> float:
        ...
    @mass.setter
    def mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SuspensionSpring:
    """
    Linear spring-damper between a point of body_a and a point of body_b ('' or 'ground': the fixed frame), stiffness/damping per global direction
    """
    body_a: str
    body_b: str
    name: str
    def __init__(self) -> None:
        ...
    @property
    def damping(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (cx, cy, cz), N·s/m
        """
    @damping.setter
    def damping(self, arg1: typing.Any) -> None:
        ...
    @property
    def point_a(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        attachment on body_a (3,), m
        """
    @point_a.setter
    def point_a(self, arg1: typing.Any) -> None:
        ...
    @property
    def point_b(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        attachment on body_b (3,), m
        """
    @point_b.setter
    def point_b(self, arg1: typing.Any) -> None:
        ...
    @property
    def stiffness(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        (kx, ky, kz), N/m
        """
    @stiffness.setter
    def stiffness(self, arg1: typing.Any) -> None:
        ...
class WheelsetSpec:
    """
    Marks a body as a wheelset
    """
    body: str
    def __init__(self) -> None:
        ...
    @property
    def b0(self) -> float:
        """
        contact half-distance (m)
        """
    @b0.setter
    def b0(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def r0(self) -> float:
        """
        rolling radius (m)
        """
    @r0.setter
    def r0(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def yaw_body(self) -> str:
        """
        body whose yaw is the wheelset's when it has none (its bogie)
        """
    @yaw_body.setter
    def yaw_body(self, arg0: str) -> None:
        ...
class VehicleSpec:
    """
    A vehicle as data (lists are copied on assignment)
    """
    carbody: str
    name: str
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        raises ValueError naming the field
        """
    @property
    def bodies(self) -> list[RigidBody]:
        ...
    @bodies.setter
    def bodies(self, arg0: collections.abc.Sequence[RigidBody]) -> None:
        ...
    @property
    def springs(self) -> list[SuspensionSpring]:
        ...
    @springs.setter
    def springs(self, arg0: collections.abc.Sequence[SuspensionSpring]) -> None:
        ...
    @property
    def wheelsets(self) -> list[WheelsetSpec]:
        ...
    @wheelsets.setter
    def wheelsets(self, arg0: collections.abc.Sequence[WheelsetSpec]) -> None:
        ...
class WheelsetRef:
    """
    A wheelset as the contact sees it: DOF indices into the vehicle (-1: none)
    """
    body: str
    yaw_is_bogie: bool
    def __init__(self) -> None:
        ...
    @property
    def b0(self) -> float:
        ...
    @b0.setter
    def b0(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dof_roll(self) -> int:
        ...
    @dof_roll.setter
    def dof_roll(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def dof_y(self) -> int:
        ...
    @dof_y.setter
    def dof_y(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def dof_yaw(self) -> int:
        ...
    @dof_yaw.setter
    def dof_yaw(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def dof_z(self) -> int:
        ...
    @dof_z.setter
    def dof_z(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def r0(self) -> float:
        ...
    @r0.setter
    def r0(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def static_load_left(self) -> float:
        """
        N
        """
    @static_load_left.setter
    def static_load_left(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def static_load_right(self) -> float:
        """
        N
        """
    @static_load_right.setter
    def static_load_right(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def x(self) -> float:
        """
        position ahead of the vehicle reference (m)
        """
    @x.setter
    def x(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class VehicleModel:
    """
    An assembled vehicle: M, C, K (nd, nd), gravity (nd), DOF names, wheelsets
    """
    def __repr__(self) -> str:
        ...
    @property
    def C(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        damping matrix (nd, nd): N·s/m, N·m·s/rad
        """
    @property
    def K(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        stiffness matrix (nd, nd): N/m, N·m/rad
        """
    @property
    def M(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        mass matrix (nd, nd): kg, kg·m²
        """
    @property
    def carbody_pitch(self) -> int:
        ...
    @property
    def carbody_roll(self) -> int:
        ...
    @property
    def carbody_y(self) -> int:
        ...
    @property
    def carbody_yaw(self) -> int:
        ...
    @property
    def carbody_z(self) -> int:
        ...
    @property
    def dof_names(self) -> list[str]:
        ...
    @property
    def gravity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        gravity load (nd): −m·g on z DOFs, N
        """
    @property
    def name(self) -> str:
        ...
    @property
    def size(self) -> int:
        ...
    @property
    def total_mass(self) -> float:
        """
        kg
        """
    @property
    def wheelsets(self) -> list[WheelsetRef]:
        ...
class Train:
    """
    Vehicles at offsets (m behind the train's front reference)
    """
    def __len__(self) -> int:
        ...
    @property
    def offsets(self) -> list[float]:
        ...
    @property
    def vehicles(self) -> list[VehicleModel]:
        ...
class VehicleStatic:
    @property
    def load_left(self) -> list[float]:
        """
        N per wheelset
        """
    @property
    def load_right(self) -> list[float]:
        """
        N per wheelset
        """
    @property
    def reaction_roll(self) -> list[float]:
        """
        N·m per wheelset
        """
    @property
    def reaction_y(self) -> list[float]:
        """
        N per wheelset
        """
    @property
    def reaction_z(self) -> list[float]:
        """
        N per wheelset
        """
    @property
    def u(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        static displacement (nd), wheelsets held (m, rad)
        """
class CarParams:
    """
    2-bogie, 4-axle, 27-DOF car; defaults: B-type metro car, paper Table 2 (SI; suspension per bogie / per wheelset, both sides together)
    """
    name: str
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        ...
    @property
    def bogie_mass(self) -> float:
        ...
    @bogie_mass.setter
    def bogie_mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bogie_pitch_inertia(self) -> float:
        ...
    @bogie_pitch_inertia.setter
    def bogie_pitch_inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bogie_roll_inertia(self) -> float:
        ...
    @bogie_roll_inertia.setter
    def bogie_roll_inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bogie_yaw_inertia(self) -> float:
        ...
    @bogie_yaw_inertia.setter
    def bogie_yaw_inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def car_length(self) -> float:
        ...
    @car_length.setter
    def car_length(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def carbody_mass(self) -> float:
        ...
    @carbody_mass.setter
    def carbody_mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def carbody_pitch_inertia(self) -> float:
        ...
    @carbody_pitch_inertia.setter
    def carbody_pitch_inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def carbody_roll_inertia(self) -> float:
        ...
    @carbody_roll_inertia.setter
    def carbody_roll_inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def carbody_yaw_inertia(self) -> float:
        ...
    @carbody_yaw_inertia.setter
    def carbody_yaw_inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def contact_half_distance(self) -> float:
        ...
    @contact_half_distance.setter
    def contact_half_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def h1(self) -> float:
        ...
    @h1.setter
    def h1(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def h2(self) -> float:
        ...
    @h2.setter
    def h2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def h3(self) -> float:
        ...
    @h3.setter
    def h3(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def half_bogie_spacing(self) -> float:
        ...
    @half_bogie_spacing.setter
    def half_bogie_spacing(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def half_wheelbase(self) -> float:
        ...
    @half_wheelbase.setter
    def half_wheelbase(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def primary_half_spacing(self) -> float:
        ...
    @primary_half_spacing.setter
    def primary_half_spacing(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def primary_lateral_damping(self) -> float:
        ...
    @primary_lateral_damping.setter
    def primary_lateral_damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def primary_lateral_stiffness(self) -> float:
        ...
    @primary_lateral_stiffness.setter
    def primary_lateral_stiffness(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def primary_vertical_damping(self) -> float:
        ...
    @primary_vertical_damping.setter
    def primary_vertical_damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def primary_vertical_stiffness(self) -> float:
        ...
    @primary_vertical_stiffness.setter
    def primary_vertical_stiffness(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def secondary_half_spacing(self) -> float:
        ...
    @secondary_half_spacing.setter
    def secondary_half_spacing(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def secondary_lateral_damping(self) -> float:
        ...
    @secondary_lateral_damping.setter
    def secondary_lateral_damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def secondary_lateral_stiffness(self) -> float:
        ...
    @secondary_lateral_stiffness.setter
    def secondary_lateral_stiffness(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def secondary_longitudinal_damping(self) -> float:
        ...
    @secondary_longitudinal_damping.setter
    def secondary_longitudinal_damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def secondary_longitudinal_stiffness(self) -> float:
        ...
    @secondary_longitudinal_stiffness.setter
    def secondary_longitudinal_stiffness(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def secondary_vertical_damping(self) -> float:
        ...
    @secondary_vertical_damping.setter
    def secondary_vertical_damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def secondary_vertical_stiffness(self) -> float:
        ...
    @secondary_vertical_stiffness.setter
    def secondary_vertical_stiffness(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wheel_radius(self) -> float:
        ...
    @wheel_radius.setter
    def wheel_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wheelset_mass(self) -> float:
        ...
    @wheelset_mass.setter
    def wheelset_mass(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wheelset_roll_inertia(self) -> float:
        ...
    @wheelset_roll_inertia.setter
    def wheelset_roll_inertia(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class CarHeights:
    """
    heights above the rail top (m)
    """
    @property
    def bogie_cg(self) -> float:
        ...
    @property
    def carbody_cg(self) -> float:
        ...
    @property
    def primary(self) -> float:
        ...
    @property
    def secondary(self) -> float:
        ...
    @property
    def wheelset_cg(self) -> float:
        ...
class VehicleMode:
    @property
    def body(self) -> str:
        ...
    @property
    def damped_frequency_hz(self) -> float:
        """
        Im λ/2π (Hz)
        """
    @property
    def damping_ratio(self) -> float:
        """
        −Re λ/|λ|
        """
    @property
    def description(self) -> str:
        ...
    @property
    def energy(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        kinetic-energy share per DOF (nd)
        """
    @property
    def frequency_hz(self) -> float:
        """
        undamped natural frequency (Hz)
        """
    @property
    def natural_frequency_hz(self) -> float:
        """
        |λ|/2π of the damped system (Hz)
        """
    @property
    def shape(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        undamped shape (nd), mass-normalised
        """
class ContactGeometryTable:
    """
    Contact-geometry functions of the wheelset's lateral displacement y (m, + left) for the hertz-creep law, interpolated by monotone piecewise-cubic Hermite (PCHIP); the Hertz and Kalker coefficients derived at each node from the relative curvatures A, B (1/m)
    """
    @staticmethod
    def conical(conicity: typing.SupportsFloat | typing.SupportsIndex, wheel_radius: typing.SupportsFloat | typing.SupportsIndex, rail_profile_radius: typing.SupportsFloat | typing.SupportsIndex, young: typing.SupportsFloat | typing.SupportsIndex, poisson: typing.SupportsFloat | typing.SupportsIndex, b0: typing.SupportsFloat | typing.SupportsIndex, r0: typing.SupportsFloat | typing.SupportsIndex, y_max: typing.SupportsFloat | typing.SupportsIndex, n: typing.SupportsInt | typing.SupportsIndex) -> ContactGeometryTable:
        """
        The conical tread of HertzCreepParams as a table (its limit case), n nodes on ±y_max (m)
        """
    def __init__(self, y: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], r_left: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], r_right: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], delta_left: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], delta_right: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], roll: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], yc_left: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], yc_right: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], A_left: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], A_right: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], B_left: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], B_right: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], young: typing.SupportsFloat | typing.SupportsIndex, poisson: typing.SupportsFloat | typing.SupportsIndex, G_left: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex] = [], G_right: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex] = []) -> None:
        """
        Columns (SI) per y node: rolling radii (m), contact angles in the track frame (rad), roll (rad), lateral contact positions (m), relative curvatures A (rolling direction) and B (lateral) (1/m); E (Pa), ν; optional Hertz constants G (m/N^(2/3), default from A, B)
        """
    def evaluate(self, y: typing.SupportsFloat | typing.SupportsIndex) -> dict:
        """
        The interpolated functions at y (m) and their derivatives d/dy ('d_' + name): radii (m), angles (rad), positions (m), G (m/N^(2/3)), ab = a·b/P^(2/3) (m²/N^(2/3)), C11, C22, C23, C33 (–)
        """
    @property
    def poisson(self) -> float:
        """
        ν (–)
        """
    @property
    def y(self) -> list[float]:
        """
        nodes (m)
        """
    @property
    def young(self) -> float:
        """
        E (Pa)
        """
class HertzCreepParams:
    """
    Parameters of the hertz-creep contact law (SI)
    """
    gravitational_stiffness: bool
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        ...
    @property
    def conicity(self) -> float:
        ...
    @conicity.setter
    def conicity(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flange_clearance(self) -> float:
        ...
    @flange_clearance.setter
    def flange_clearance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flange_stiffness(self) -> float:
        ...
    @flange_stiffness.setter
    def flange_stiffness(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction(self) -> float:
        ...
    @friction.setter
    def friction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def geometry(self) -> ContactGeometryTable:
        """
        ContactGeometryTable of a profile pair, or None for the conical tread
        """
    @geometry.setter
    def geometry(self, arg1: ContactGeometryTable) -> None:
        ...
    @property
    def poisson(self) -> float:
        ...
    @poisson.setter
    def poisson(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rail_profile_radius(self) -> float:
        ...
    @rail_profile_radius.setter
    def rail_profile_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def spin(self) -> bool:
        """
        include the spin creepage (Kalker's f23, f33) in the creep forces and the yaw moment
        """
    @spin.setter
    def spin(self, arg0: bool) -> None:
        ...
    @property
    def wheel_radius(self) -> float:
        ...
    @wheel_radius.setter
    def wheel_radius(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def young(self) -> float:
        ...
    @young.setter
    def young(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class WheelsetContactState:
    """
    Relative wheel–rail kinematics of one wheelset (0 left, 1 right)
    """
    def __init__(self) -> None:
        ...
    @property
    def dy(self) -> float:
        ...
    @dy.setter
    def dy(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dy_dot(self) -> float:
        ...
    @dy_dot.setter
    def dy_dot(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dz(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        wheel minus rail height (m), < 0: compression
        """
    @dz.setter
    def dz(self, arg1: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def dz_dot(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        rate of dz (m/s)
        """
    @dz_dot.setter
    def dz_dot(self, arg1: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def speed(self) -> float:
        ...
    @speed.setter
    def speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def yaw(self) -> float:
        ...
    @yaw.setter
    def yaw(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def yaw_dot(self) -> float:
        ...
    @yaw_dot.setter
    def yaw_dot(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class WheelsetContactForces:
    """
    Forces of the rails on the wheelset (0 left, 1 right)
    """
    def __init__(self) -> None:
        ...
    @property
    def Fx(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        longitudinal creep force per wheel (N, +x)
        """
    @property
    def Fy(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        lateral force per wheel (N, +y)
        """
    @property
    def M_spin(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        spin moment per wheel about its contact normal, saturated (N·m)
        """
    @property
    def Mz(self) -> float:
        ...
    @property
    def P(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        normal force per wheel (N)
        """
    @property
    def creep_spin(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        spin creepage per wheel (1/m; 0 with the spin off)
        """
    @property
    def creep_x(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        longitudinal creepage per wheel
        """
    @property
    def creep_y(self) -> float:
        ...
    @property
    def dFy_ddy(self) -> float:
        ...
    @property
    def dFy_ddy_dot(self) -> float:
        ...
    @property
    def dFy_ddz(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        ∂(Fy0 + Fy1)/∂dz per wheel (N/m)
        """
    @property
    def dFy_dyaw(self) -> float:
        ...
    @property
    def dFy_dyaw_dot(self) -> float:
        ...
    @property
    def dMz_ddy(self) -> float:
        ...
    @property
    def dMz_ddy_dot(self) -> float:
        ...
    @property
    def dMz_ddz(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        ∂Mz/∂dz per wheel (N·m/m)
        """
    @property
    def dMz_dyaw(self) -> float:
        ...
    @property
    def dMz_dyaw_dot(self) -> float:
        ...
    @property
    def dP_ddy(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        ∂P/∂dy per wheel (N/m; 0 for the cone)
        """
    @property
    def dP_ddz(self) -> typing.Annotated[list[float], "FixedSize(2)"]:
        """
        ∂P/∂dz per wheel (N/m)
        """
    @property
    def in_contact(self) -> typing.Annotated[list[bool], "FixedSize(2)"]:
        ...
class ContactEllipse:
    @property
    def a(self) -> float:
        """
        semi-axis along x (m)
        """
    @property
    def approach(self) -> float:
        """
        Hertz approach (m)
        """
    @property
    def b(self) -> float:
        """
        semi-axis along y (m)
        """
    @property
    def p0(self) -> float:
        """
        peak pressure (Pa)
        """
class KalkerCoefficients:
    @property
    def C11(self) -> float:
        ...
    @property
    def C22(self) -> float:
        ...
    @property
    def C23(self) -> float:
        ...
    @property
    def C33(self) -> float:
        ...
class CreepCoefficients:
    @property
    def ellipse(self) -> ContactEllipse:
        ...
    @property
    def f11(self) -> float:
        """
        N
        """
    @property
    def f22(self) -> float:
        """
        N
        """
    @property
    def f23(self) -> float:
        """
        N·m
        """
    @property
    def f33(self) -> float:
        """
        N·m²
        """
class ContactModel:
    """
    Members:
    
      corresponding
    
      hertz_creep
    """
    __members__: typing.ClassVar[dict[str, ContactModel]]
    corresponding: typing.ClassVar[ContactModel]
    hertz_creep: typing.ClassVar[ContactModel]
    @typing.overload
    def __eq__(self, other: ContactModel) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ContactModel) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class RailIrregularity:
    """
    rail irregularities on a uniform grid x0 + i*dx (m); z up, y left (m)
    """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        ...
    @property
    def dx(self) -> float:
        ...
    @dx.setter
    def dx(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def x0(self) -> float:
        ...
    @x0.setter
    def x0(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def y_left(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) m
        """
    @y_left.setter
    def y_left(self, arg1: typing.Any) -> None:
        ...
    @property
    def y_right(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) m
        """
    @y_right.setter
    def y_right(self, arg1: typing.Any) -> None:
        ...
    @property
    def z_left(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) m
        """
    @z_left.setter
    def z_left(self, arg1: typing.Any) -> None:
        ...
    @property
    def z_right(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        (n,) m
        """
    @z_right.setter
    def z_right(self, arg1: typing.Any) -> None:
        ...
class CoupledOptions:
    contact: ContactModel
    hertz: HertzCreepParams
    static_start: bool
    def __init__(self) -> None:
        ...
    @property
    def beta(self) -> float:
        ...
    @beta.setter
    def beta(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def contact_rate_backward(self) -> bool:
        """
        True: contact rates by backward difference (L-stable for the stiff creep damping)
        """
    @contact_rate_backward.setter
    def contact_rate_backward(self, arg0: bool) -> None:
        ...
    @property
    def dt(self) -> float:
        """
        s
        """
    @dt.setter
    def dt(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def flexibility_window(self) -> float:
        """
        m
        """
    @flexibility_window.setter
    def flexibility_window(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def force_tolerance(self) -> float:
        """
        N
        """
    @force_tolerance.setter
    def force_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gamma(self) -> float:
        ...
    @gamma.setter
    def gamma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gap_tolerance(self) -> float:
        """
        m
        """
    @gap_tolerance.setter
    def gap_tolerance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gravity(self) -> float:
        """
        m/s^2
        """
    @gravity.setter
    def gravity(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_steps(self) -> int:
        ...
    @max_steps.setter
    def max_steps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def record_every(self) -> int:
        ...
    @record_every.setter
    def record_every(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def speed(self) -> float:
        """
        m/s
        """
    @speed.setter
    def speed(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stop_on_nonconvergence(self) -> bool:
        """
        True: a step that does not converge stops the run; False: recorded, run goes on
        """
    @stop_on_nonconvergence.setter
    def stop_on_nonconvergence(self, arg0: bool) -> None:
        ...
    @property
    def substep_levels(self) -> int:
        """
        a step that does not converge is retried in sub-steps down to dt/2^levels (0 .. 8; 0: no retry)
        """
    @substep_levels.setter
    def substep_levels(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def warm_start(self) -> bool:
        """
        start each step's contact iteration from the previous step's forces (force laws and constraints; false: from zero forces and the free response)
        """
    @warm_start.setter
    def warm_start(self, arg0: bool) -> None:
        ...
    @property
    def x_front_start(self) -> float:
        """
        m
        """
    @x_front_start.setter
    def x_front_start(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def x_last_end(self) -> float:
        """
        m
        """
    @x_last_end.setter
    def x_last_end(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class UnconvergedStep:
    @property
    def channel(self) -> int:
        """
        0/1 left/right vertical, 2 lateral
        """
    @property
    def residual(self) -> float:
        """
        N (force law) or m (constraint)
        """
    @property
    def t(self) -> float:
        """
        s
        """
    @property
    def vehicle(self) -> int:
        ...
    @property
    def wheelset(self) -> int:
        ...
    @property
    def x(self) -> float:
        """
        m, the wheelset with the largest residual
        """
class ContactLoss:
    @property
    def side(self) -> int:
        ...
    @property
    def t_end(self) -> float:
        ...
    @property
    def t_start(self) -> float:
        ...
    @property
    def vehicle(self) -> int:
        ...
    @property
    def wheelset(self) -> int:
        ...
    @property
    def x(self) -> float:
        """
        m, at lift-off
        """
    @property
    def x_end(self) -> float:
        """
        m, at landing
        """
class IdaStats:
    """
    what SUNDIALS IDA did in the cross-check
    """
    @property
    def error_test_failures(self) -> int:
        ...
    @property
    def factorisation_seconds(self) -> float:
        """
        s in KLU's analyses and factorisations
        """
    @property
    def force_jacobian(self) -> bool:
        ...
    @property
    def jacobian_evaluations(self) -> int:
        ...
    @property
    def jacobian_seconds(self) -> float:
        """
        s assembling Newton's matrix
        """
    @property
    def last_order(self) -> int:
        ...
    @property
    def last_step(self) -> float:
        """
        s
        """
    @property
    def mean_step(self) -> float:
        """
        s
        """
    @property
    def nonlinear_failures(self) -> int:
        ...
    @property
    def nonlinear_iterations(self) -> int:
        ...
    @property
    def residual_evaluations(self) -> int:
        ...
    @property
    def residual_seconds(self) -> float:
        """
        s
        """
    @property
    def solve_seconds(self) -> float:
        """
        s in the linear solves
        """
    @property
    def step_solve_failures(self) -> int:
        ...
    @property
    def steps(self) -> int:
        ...
    @property
    def symbolic_analyses(self) -> int:
        ...
class CoupledResult:
    @property
    def carbody_acc_y(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def carbody_acc_z(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def contact_law(self) -> str:
        ...
    @property
    def contact_losses(self) -> list[ContactLoss]:
        ...
    @property
    def dofs_track_bridge(self) -> int:
        ...
    @property
    def dofs_vehicles(self) -> int:
        ...
    @property
    def ida_stats(self) -> IdaStats:
        """
        IDA's step statistics (IDA runs)
        """
    @property
    def interrupted(self) -> bool:
        """
        stopped by Ctrl-C / SIGTERM before its end
        """
    @property
    def interrupted_at(self) -> float:
        """
        s
        """
    @property
    def iterations_max(self) -> int:
        ...
    @property
    def iterations_mean(self) -> float:
        ...
    @property
    def newton_iterations_mean(self) -> float:
        ...
    @property
    def probe_acc(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def probe_disp(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def probe_names(self) -> list[str]:
        ...
    @property
    def residual_max(self) -> float:
        ...
    @property
    def setup_seconds(self) -> float:
        ...
    @property
    def static_P(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def static_contact_force(self) -> float:
        ...
    @property
    def step_times(self) -> dict:
        """
        the Newmark loop's wall time by part of the step (s, summed over the steps; empty parts 0 for IDA): placement, predictor, vehicles, channel_matrix, contact_newton, response_solves, kinematics, update, recording
        """
    @property
    def steps(self) -> int:
        ...
    @property
    def steps_planned(self) -> int:
        """
        the steps of the whole run
        """
    @property
    def substep_depth_max(self) -> int:
        """
        the finest sub-step level used (1: dt/2, 2: dt/4, ...)
        """
    @property
    def substepped_steps(self) -> int:
        """
        steps whose contact iteration converged only when split into sub-steps
        """
    @property
    def time(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def train_weight(self) -> float:
        ...
    @property
    def unconverged(self) -> list[UnconvergedStep]:
        ...
    @property
    def wall_seconds(self) -> float:
        ...
    @property
    def wheel_P(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def wheel_Q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def wheel_x(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
class IdaOptions:
    """
    SUNDIALS IDA tolerances for the cross-check integrator
    """
    def __init__(self) -> None:
        ...
    @property
    def atol(self) -> float:
        """
        m, m/s
        """
    @atol.setter
    def atol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def error_test_velocities(self) -> bool:
        """
        include the velocities in the local error test (default False: displacements only)
        """
    @error_test_velocities.setter
    def error_test_velocities(self, arg0: bool) -> None:
        ...
    @property
    def force_jacobian(self) -> bool:
        """
        put the contact forces' Jacobian into Newton's matrix (False: M, C, K only)
        """
    @force_jacobian.setter
    def force_jacobian(self, arg0: bool) -> None:
        ...
    @property
    def max_order(self) -> int:
        """
        highest BDF order 1..5; 0 (default): 2 for the coupled run (A-stable)
        """
    @max_order.setter
    def max_order(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_step(self) -> float:
        """
        s; 0 = IDA's choice
        """
    @max_step.setter
    def max_step(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_steps(self) -> int:
        ...
    @max_steps.setter
    def max_steps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def rtol(self) -> float:
        ...
    @rtol.setter
    def rtol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
def assemble_vehicle(spec: VehicleSpec) -> VehicleModel:
    """
    Assembles M, C, K, gravity, DOF names, wheelsets and static wheel loads from a VehicleSpec
    """
def beam_theory_from_string(name: str) -> BeamTheory:
    ...
@typing.overload
def build_track(spec: TrackSpec) -> TrackBridgeModel:
    """
    Assembles the track on rigid ground (no bridge): spec.spans define the deck region
    """
@typing.overload
def build_track(spec: TrackSpec, bridge: ModalBridge) -> TrackBridgeModel:
    """
    Assembles the track on the bridge's modes (bridge None: rigid ground)
    """
def car_heights(params: CarParams) -> CarHeights:
    ...
def clamped_point_flexibility(s: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex, EI: typing.SupportsFloat | typing.SupportsIndex, phi: typing.SupportsFloat | typing.SupportsIndex) -> float:
    ...
def fryba_moving_forces(L: typing.SupportsFloat | typing.SupportsIndex, EI: typing.SupportsFloat | typing.SupportsIndex, mass: typing.SupportsFloat | typing.SupportsIndex, alpha: typing.SupportsFloat | typing.SupportsIndex, beta: typing.SupportsFloat | typing.SupportsIndex, modes: typing.SupportsInt | typing.SupportsIndex, loads: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], offsets: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], speed: typing.SupportsFloat | typing.SupportsIndex, x_start: typing.SupportsFloat | typing.SupportsIndex, x: typing.SupportsFloat | typing.SupportsIndex, times: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
    ...
def hertz_constant(wheel_radius: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    G = 4.57e-8·R^-0.149 (m/N^(2/3)), R in m
    """
def hertz_contact_ellipse(P: typing.SupportsFloat | typing.SupportsIndex, rolling_radius: typing.SupportsFloat | typing.SupportsIndex, rail_profile_radius: typing.SupportsFloat | typing.SupportsIndex, young: typing.SupportsFloat | typing.SupportsIndex, poisson: typing.SupportsFloat | typing.SupportsIndex) -> ContactEllipse:
    ...
def hertz_creep_forces(params: HertzCreepParams, wheelset: WheelsetRef, state: WheelsetContactState) -> WheelsetContactForces:
    """
    The hertz-creep law for one wheelset (signs: docs/vehicle.md)
    """
def kalker_coefficients(a_over_b: typing.SupportsFloat | typing.SupportsIndex, poisson: typing.SupportsFloat | typing.SupportsIndex) -> KalkerCoefficients:
    ...
def kalker_creep_coefficients(params: HertzCreepParams, P: typing.SupportsFloat | typing.SupportsIndex) -> CreepCoefficients:
    """
    Kalker's creep coefficients of one wheel at normal load P (N); 0 for P = 0
    """
def make_modal_bridge(bridge: FrameBridge, modes: FrameModes, damping_ratios: typing.Any) -> ModalBridge:
    ...
def make_train(vehicles: collections.abc.Sequence, offsets: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> Train:
    """
    Train from vehicles and offsets (m, >= 0, non-decreasing)
    """
def metro_b_car(params: CarParams = ...) -> VehicleModel:
    ...
def plane_beam_mass(m: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex, kind: MassKind) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    ...
def plane_beam_stiffness(EI: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    ...
def rayleigh_from_frequencies(f1: typing.SupportsFloat | typing.SupportsIndex, f2: typing.SupportsFloat | typing.SupportsIndex, xi1: typing.SupportsFloat | typing.SupportsIndex, xi2: typing.SupportsFloat | typing.SupportsIndex) -> RayleighCoefficients:
    """
    Eq. (18): Rayleigh alpha (1/s), beta (s) from f1 < f2 (Hz)
    """
def rayleigh_modal_ratios(alpha: typing.SupportsFloat | typing.SupportsIndex, beta: typing.SupportsFloat | typing.SupportsIndex, frequencies_hz: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    xi_n = alpha/(2 omega_n) + beta omega_n / 2
    """
def rigid_motion(spec: VehicleSpec, translation: typing.Any, rotation: typing.Any, about: typing.Any) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    DOF vector (nd) of a small rigid motion of the whole vehicle
    """
def run_frame_moving_load(bridge: FrameBridge, offsets: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], loads: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], speed: typing.SupportsFloat | typing.SupportsIndex, x_start: typing.SupportsFloat | typing.SupportsIndex, load_y: typing.SupportsFloat | typing.SupportsIndex, alpha: typing.SupportsFloat | typing.SupportsIndex, beta: typing.SupportsFloat | typing.SupportsIndex, options: NewmarkOptions, t_end: typing.SupportsFloat | typing.SupportsIndex, record_x: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], record_y: typing.SupportsFloat | typing.SupportsIndex) -> MovingLoadRecord:
    ...
def run_modal_moving_load(bridge: ModalBridge, offsets: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], loads: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], speed: typing.SupportsFloat | typing.SupportsIndex, x_start: typing.SupportsFloat | typing.SupportsIndex, load_y: typing.SupportsFloat | typing.SupportsIndex, options: NewmarkOptions, t_end: typing.SupportsFloat | typing.SupportsIndex, record_x: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], record_y: typing.SupportsFloat | typing.SupportsIndex) -> MovingLoadRecord:
    ...
def run_moving_load(spans: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], EI: typing.SupportsFloat | typing.SupportsIndex, mass: typing.SupportsFloat | typing.SupportsIndex, element_length: typing.SupportsFloat | typing.SupportsIndex, mass_kind: MassKind, offsets: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], loads: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], speed: typing.SupportsFloat | typing.SupportsIndex, x_start: typing.SupportsFloat | typing.SupportsIndex, alpha: typing.SupportsFloat | typing.SupportsIndex, beta: typing.SupportsFloat | typing.SupportsIndex, options: NewmarkOptions, t_end: typing.SupportsFloat | typing.SupportsIndex, record_x: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> MovingLoadRecord:
    ...
def shen_hedrick_elkins_factor(F: typing.SupportsFloat | typing.SupportsIndex, muP: typing.SupportsFloat | typing.SupportsIndex) -> tuple[float, float]:
    """
    (ε, dε/dF) of the SHE saturation
    """
def simulate_coupled(track: TrackBridgeModel, train: Train, irregularity: RailIrregularity, options: CoupledOptions) -> typing.Any:
    """
    the coupled run (Newmark). Ctrl-C or SIGTERM (when its Python handler raises) stops it at the next poll: the partial result has interrupted = True and interrupt_exception = the exception, which the caller re-raises after writing what was computed
    """
def simulate_coupled_ida(track: TrackBridgeModel, train: Train, irregularity: RailIrregularity, options: CoupledOptions, ida: IdaOptions) -> CoupledResult:
    """
    the same coupled equations integrated by SUNDIALS IDA (hertz-creep contact only), recorded every options.record_every * options.dt
    """
def solve_modes(bridge: FrameBridge, count: typing.SupportsInt | typing.SupportsIndex = 0, max_frequency_hz: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> FrameModes:
    """
    lowest modes (count <= 0: no limit; max_frequency_hz <= 0: no limit)
    """
def static_on_rigid_rails(model: VehicleModel) -> VehicleStatic:
    ...
def timoshenko_beam_mass(m: typing.SupportsFloat | typing.SupportsIndex, rhoI: typing.SupportsFloat | typing.SupportsIndex, phi: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex, kind: MassKind) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    ...
def timoshenko_beam_stiffness(EI: typing.SupportsFloat | typing.SupportsIndex, phi: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"]:
    ...
def timoshenko_phi(EI: typing.SupportsFloat | typing.SupportsIndex, kGA: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    phi = 12 EI/(kGA L^2)
    """
def timoshenko_rotation_shape(s: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex, phi: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    ...
def timoshenko_shape(s: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex, phi: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    ...
def timoshenko_shape_d1(s: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex, phi: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    ...
def timoshenko_shape_d2(s: typing.SupportsFloat | typing.SupportsIndex, L: typing.SupportsFloat | typing.SupportsIndex, phi: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
    ...
def track_type_from_string(name: str) -> TrackType:
    ...
def two_bogie_car_spec(params: CarParams) -> VehicleSpec:
    ...
def uniform_train(car: VehicleModel, n_cars: typing.SupportsInt | typing.SupportsIndex, car_length: typing.SupportsFloat | typing.SupportsIndex) -> Train:
    """
    n_cars identical cars at offsets 0, L, 2L, ... (m)
    """
def vehicle_modes(model: VehicleModel, held: typing.Any = None) -> list[VehicleMode]:
    """
    Modes with the DOFs `held` fixed (default: every wheelset-body DOF), sorted by frequency
    """
def wheelset_body_dofs(model: VehicleModel) -> list[int]:
    ...
CONSTRAINT_NEWMARK_GAMMA: float = 0.51
GRAVITY: float = 9.81
RIGID: float
__version__: str = '0.1.0'
has_ida: bool = True
