// Bindings of the vehicles (vehicle.hpp, vehicle_model.hpp) and the hertz-creep contact
// (contact.hpp): the data classes, the assembler, the B car, trains, modes and the contact law.
// Shapes are checked here and raise ValueError naming the argument; matrices come back as numpy
// arrays (views into the owning C++ object for the read-only model fields).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <string>

#include "tblad/contact.hpp"
#include "tblad/errors.hpp"
#include "tblad/vehicle.hpp"

namespace py = pybind11;
using namespace tblad;

namespace {

// Three numbers (x, y, z) from a sequence or array (a column or row of 3 too): a wrong size or
// shape names the argument.
Eigen::Vector3d vec3(const py::object& o, const char* name) {
  auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!v)
    throw py::type_error(std::string(name) + ": must be 3 numbers (x, y, z), got " +
                         std::string(py::str(py::type::of(o).attr("__name__"))));
  if (v.ndim() == 2 && (v.shape(0) == 1 || v.shape(1) == 1) && v.size() == 3) {
    const double* d = v.data();
    return Eigen::Vector3d(d[0], d[1], d[2]);
  }
  if (v.ndim() != 1) {
    std::string shape;
    for (py::ssize_t k = 0; k < v.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(v.shape(k));
    throw InputError(name, "must have 3 components (x, y, z), got an array of shape (" + shape + ")");
  }
  if (v.shape(0) != 3)
    throw InputError(name, "must have 3 components (x, y, z), got " + std::to_string(v.shape(0)));
  return Eigen::Vector3d(v.at(0), v.at(1), v.at(2));
}

std::array<double, 2> pair(const double (&a)[2]) { return {a[0], a[1]}; }
void set_pair(double (&a)[2], const std::vector<double>& v, const char* name) {
  if (v.size() != 2)
    throw py::value_error(std::string(name) + ": must have 2 values (left, right), got " +
                          std::to_string(v.size()));
  a[0] = v[0];
  a[1] = v[1];
}

// A read/write Eigen::Vector3d member checked for length on assignment.
template <class C>
void vec3_property(py::class_<C>& cls, const char* name, Eigen::Vector3d C::*member, const char* doc) {
  cls.def_property(
      name, [member](const C& c) { return Eigen::Vector3d(c.*member); },
      [member, name](C& c, const py::object& v) { c.*member = vec3(v, name); },
      doc);
}

// A read/write pair member (left, right) of a contact struct.
template <class C>
void pair_property(py::class_<C>& cls, const char* name, double (C::*member)[2], const char* doc) {
  cls.def_property(
      name, [member](const C& c) { return pair(c.*member); },
      [member, name](C& c, const std::vector<double>& v) { set_pair(c.*member, v, name); }, doc);
}
template <class C>
void pair_readonly(py::class_<C>& cls, const char* name, const double (C::*member)[2], const char* doc) {
  cls.def_property_readonly(name, [member](const C& c) { return pair(c.*member); }, doc);
}

}  // namespace

void bind_vehicle(py::module_& m) {
  m.attr("GRAVITY") = kGravity;

  // ---- data of the assembler -------------------------------------------------------------------
  py::class_<RigidBody> body(m, "RigidBody",
                             "A rigid body: mass (kg), inertias about its CG (kg·m², principal axes "
                             "along the vehicle axes), CG (m, vehicle frame: x fwd, y left, z up from "
                             "the rail top), DOF mask over (x, y, z, roll, pitch, yaw)");
  body.def(py::init<>())
      .def_readwrite("name", &RigidBody::name)
      .def_readwrite("mass", &RigidBody::mass)
      .def_readwrite("inertia_roll", &RigidBody::inertia_roll)
      .def_readwrite("inertia_pitch", &RigidBody::inertia_pitch)
      .def_readwrite("inertia_yaw", &RigidBody::inertia_yaw)
      .def_property(
          "dofs", [](const RigidBody& b) { return b.dofs; },
          [](RigidBody& b, const std::vector<bool>& d) {
            if (d.size() != 6)
              throw py::value_error("dofs: must have 6 flags (x, y, z, roll, pitch, yaw), got " +
                                    std::to_string(d.size()));
            for (int k = 0; k < 6; ++k) b.dofs[k] = d[k];
          },
          "DOF mask, 6 booleans (x, y, z, roll, pitch, yaw)");
  vec3_property(body, "cg", &RigidBody::cg, "CG position (3,), m");

  py::class_<SuspensionSpring> spring(m, "SuspensionSpring",
                                  "Linear spring-damper between a point of body_a and a point of "
                                  "body_b ('' or 'ground': the fixed frame), stiffness/damping per "
                                  "global direction");
  spring.def(py::init<>())
      .def_readwrite("name", &SuspensionSpring::name)
      .def_readwrite("body_a", &SuspensionSpring::body_a)
      .def_readwrite("body_b", &SuspensionSpring::body_b);
  vec3_property(spring, "point_a", &SuspensionSpring::point_a, "attachment on body_a (3,), m");
  vec3_property(spring, "point_b", &SuspensionSpring::point_b, "attachment on body_b (3,), m");
  vec3_property(spring, "stiffness", &SuspensionSpring::stiffness, "(kx, ky, kz), N/m");
  vec3_property(spring, "damping", &SuspensionSpring::damping, "(cx, cy, cz), N·s/m");

  py::class_<WheelsetSpec>(m, "WheelsetSpec", "Marks a body as a wheelset")
      .def(py::init<>())
      .def_readwrite("body", &WheelsetSpec::body)
      .def_readwrite("yaw_body", &WheelsetSpec::yaw_body,
                     "body whose yaw is the wheelset's when it has none (its bogie)")
      .def_readwrite("b0", &WheelsetSpec::b0, "contact half-distance (m)")
      .def_readwrite("r0", &WheelsetSpec::r0, "rolling radius (m)");

  py::class_<VehicleSpec>(m, "VehicleSpec", "A vehicle as data (lists are copied on assignment)")
      .def(py::init<>())
      .def_readwrite("name", &VehicleSpec::name)
      .def_readwrite("bodies", &VehicleSpec::bodies)
      .def_readwrite("springs", &VehicleSpec::springs)
      .def_readwrite("wheelsets", &VehicleSpec::wheelsets)
      .def_readwrite("carbody", &VehicleSpec::carbody)
      .def("validate", &VehicleSpec::validate, "raises ValueError naming the field");

  // ---- the assembled model ---------------------------------------------------------------------
  py::class_<WheelsetRef>(m, "WheelsetRef",
                          "A wheelset as the contact sees it: DOF indices into the vehicle (-1: none)")
      .def(py::init<>())
      .def_readwrite("x", &WheelsetRef::x, "position ahead of the vehicle reference (m)")
      .def_readwrite("dof_y", &WheelsetRef::dof_y)
      .def_readwrite("dof_z", &WheelsetRef::dof_z)
      .def_readwrite("dof_roll", &WheelsetRef::dof_roll)
      .def_readwrite("dof_yaw", &WheelsetRef::dof_yaw)
      .def_readwrite("yaw_is_bogie", &WheelsetRef::yaw_is_bogie)
      .def_readwrite("b0", &WheelsetRef::b0)
      .def_readwrite("r0", &WheelsetRef::r0)
      .def_readwrite("static_load_left", &WheelsetRef::static_load_left, "N")
      .def_readwrite("static_load_right", &WheelsetRef::static_load_right, "N")
      .def_readwrite("body", &WheelsetRef::body);

  py::class_<VehicleModel>(m, "VehicleModel",
                           "An assembled vehicle: M, C, K (nd, nd), gravity (nd), DOF names, wheelsets")
      .def_readonly("name", &VehicleModel::name)
      .def_property_readonly("size", &VehicleModel::size)
      .def_readonly("M", &VehicleModel::M, "mass matrix (nd, nd): kg, kg·m²")
      .def_readonly("C", &VehicleModel::C, "damping matrix (nd, nd): N·s/m, N·m·s/rad")
      .def_readonly("K", &VehicleModel::K, "stiffness matrix (nd, nd): N/m, N·m/rad")
      .def_readonly("gravity", &VehicleModel::gravity, "gravity load (nd): −m·g on z DOFs, N")
      .def_readonly("dof_names", &VehicleModel::dof_names)
      .def_readonly("wheelsets", &VehicleModel::wheelsets)
      .def_readonly("carbody_y", &VehicleModel::carbody_y)
      .def_readonly("carbody_z", &VehicleModel::carbody_z)
      .def_readonly("carbody_roll", &VehicleModel::carbody_roll)
      .def_readonly("carbody_pitch", &VehicleModel::carbody_pitch)
      .def_readonly("carbody_yaw", &VehicleModel::carbody_yaw)
      .def_readonly("total_mass", &VehicleModel::total_mass, "kg")
      .def("__repr__", [](const VehicleModel& v) {
        return "<VehicleModel '" + v.name + "': " + std::to_string(v.size()) + " DOFs, " +
               std::to_string(v.wheelsets.size()) + " wheelsets>";
      });

  py::class_<Train>(m, "Train", "Vehicles at offsets (m behind the train's front reference)")
      .def_readonly("vehicles", &Train::vehicles)
      .def_readonly("offsets", &Train::offsets)
      .def("__len__", [](const Train& t) { return t.vehicles.size(); });
  m.def(
      "make_train",
      [](const py::sequence& vehicles, std::vector<double> offsets) {
        // counted before the list is copied into C++ (every vehicle's matrices are copied)
        check::vehicle_count(static_cast<long long>(py::len(vehicles)), "vehicles");
        std::vector<VehicleModel> v;
        v.reserve(py::len(vehicles));
        for (size_t i = 0; i < py::len(vehicles); ++i) {
          const py::object o = vehicles[i];
          if (!py::isinstance<VehicleModel>(o))
            throw py::type_error("vehicles[" + std::to_string(i) + "]: must be a VehicleModel, got " +
                                 std::string(py::str(py::type::of(o).attr("__name__"))));
          v.push_back(o.cast<const VehicleModel&>());
        }
        return make_train(std::move(v), std::move(offsets));
      },
      py::arg("vehicles"), py::arg("offsets"), "Train from vehicles and offsets (m, >= 0, non-decreasing)");
  m.def("uniform_train", &uniform_train, py::arg("car"), py::arg("n_cars"), py::arg("car_length"),
        "n_cars identical cars at offsets 0, L, 2L, ... (m)");

  m.def("assemble_vehicle", &assemble_vehicle, py::arg("spec"),
        "Assembles M, C, K, gravity, DOF names, wheelsets and static wheel loads from a VehicleSpec");
  m.def("wheelset_body_dofs", &wheelset_body_dofs, py::arg("model"));

  py::class_<VehicleStatic>(m, "VehicleStatic")
      .def_readonly("u", &VehicleStatic::u, "static displacement (nd), wheelsets held (m, rad)")
      .def_readonly("reaction_z", &VehicleStatic::reaction_z, "N per wheelset")
      .def_readonly("reaction_y", &VehicleStatic::reaction_y, "N per wheelset")
      .def_readonly("reaction_roll", &VehicleStatic::reaction_roll, "N·m per wheelset")
      .def_readonly("load_left", &VehicleStatic::load_left, "N per wheelset")
      .def_readonly("load_right", &VehicleStatic::load_right, "N per wheelset");
  m.def("static_on_rigid_rails", &static_on_rigid_rails, py::arg("model"));

  m.def(
      "rigid_motion",
      [](const VehicleSpec& s, const py::object& t, const py::object& r, const py::object& about) {
        return rigid_motion(s, vec3(t, "translation"), vec3(r, "rotation"), vec3(about, "about"));
      },
      py::arg("spec"), py::arg("translation"), py::arg("rotation"), py::arg("about"),
      "DOF vector (nd) of a small rigid motion of the whole vehicle");

  // ---- the B car -------------------------------------------------------------------------------
  py::class_<CarParams> cp(m, "CarParams",
                           "2-bogie, 4-axle, 27-DOF car; defaults: B-type metro car, paper Table 2 "
                           "(SI; suspension per bogie / per wheelset, both sides together)");
  cp.def(py::init<>()).def_readwrite("name", &CarParams::name).def("validate", &CarParams::validate);
#define TBLAD_CAR(f) cp.def_readwrite(#f, &CarParams::f)
  TBLAD_CAR(carbody_mass); TBLAD_CAR(carbody_roll_inertia); TBLAD_CAR(carbody_pitch_inertia);
  TBLAD_CAR(carbody_yaw_inertia); TBLAD_CAR(bogie_mass); TBLAD_CAR(bogie_roll_inertia);
  TBLAD_CAR(bogie_pitch_inertia); TBLAD_CAR(bogie_yaw_inertia); TBLAD_CAR(wheelset_mass);
  TBLAD_CAR(wheelset_roll_inertia); TBLAD_CAR(half_bogie_spacing); TBLAD_CAR(half_wheelbase);
  TBLAD_CAR(car_length); TBLAD_CAR(primary_vertical_stiffness); TBLAD_CAR(primary_lateral_stiffness);
  TBLAD_CAR(primary_vertical_damping); TBLAD_CAR(primary_lateral_damping);
  TBLAD_CAR(secondary_vertical_stiffness); TBLAD_CAR(secondary_lateral_stiffness);
  TBLAD_CAR(secondary_vertical_damping); TBLAD_CAR(secondary_lateral_damping);
  TBLAD_CAR(secondary_longitudinal_stiffness); TBLAD_CAR(secondary_longitudinal_damping);
  TBLAD_CAR(primary_half_spacing); TBLAD_CAR(secondary_half_spacing); TBLAD_CAR(h1); TBLAD_CAR(h2);
  TBLAD_CAR(h3); TBLAD_CAR(wheel_radius); TBLAD_CAR(contact_half_distance);
#undef TBLAD_CAR
  py::class_<CarHeights>(m, "CarHeights", "heights above the rail top (m)")
      .def_readonly("wheelset_cg", &CarHeights::wheelset_cg)
      .def_readonly("primary", &CarHeights::primary)
      .def_readonly("bogie_cg", &CarHeights::bogie_cg)
      .def_readonly("secondary", &CarHeights::secondary)
      .def_readonly("carbody_cg", &CarHeights::carbody_cg);
  m.def("car_heights", &car_heights, py::arg("params"));
  m.def("two_bogie_car_spec", &two_bogie_car_spec, py::arg("params"));
  m.def("metro_b_car", &metro_b_car, py::arg("params") = CarParams());

  // ---- modes -----------------------------------------------------------------------------------
  py::class_<VehicleMode>(m, "VehicleMode")
      .def_readonly("frequency_hz", &VehicleMode::frequency_hz, "undamped natural frequency (Hz)")
      .def_readonly("natural_frequency_hz", &VehicleMode::natural_frequency_hz,
                    "|λ|/2π of the damped system (Hz)")
      .def_readonly("damped_frequency_hz", &VehicleMode::damped_frequency_hz, "Im λ/2π (Hz)")
      .def_readonly("damping_ratio", &VehicleMode::damping_ratio, "−Re λ/|λ|")
      .def_readonly("shape", &VehicleMode::shape, "undamped shape (nd), mass-normalised")
      .def_readonly("energy", &VehicleMode::energy, "kinetic-energy share per DOF (nd)")
      .def_readonly("body", &VehicleMode::body)
      .def_readonly("description", &VehicleMode::description);
  m.def(
      "vehicle_modes",
      [](const VehicleModel& v, py::object held) {
        if (held.is_none()) return vehicle_modes(v);
        std::vector<int> h;
        try {
          h = held.cast<std::vector<int>>();
        } catch (const py::cast_error&) {
          throw py::type_error("held: must be a sequence of DOF indices (int), got " +
                               std::string(py::str(py::type::of(held).attr("__name__"))));
        }
        return vehicle_modes(v, h);
      },
      py::arg("model"), py::arg("held") = py::none(),
      "Modes with the DOFs `held` fixed (default: every wheelset-body DOF), sorted by frequency");

  // ---- contact ---------------------------------------------------------------------------------
  py::class_<ContactGeometryTable, std::shared_ptr<ContactGeometryTable>> cgt(
      m, "ContactGeometryTable",
      "Contact-geometry functions of the wheelset's lateral displacement y (m, + left) for the "
      "hertz-creep law, interpolated by monotone piecewise-cubic Hermite (PCHIP); the Hertz and "
      "Kalker coefficients derived at each node from the relative curvatures A, B (1/m)");
  cgt.def(py::init([](std::vector<double> y, std::vector<double> r_left, std::vector<double> r_right,
                      std::vector<double> delta_left, std::vector<double> delta_right,
                      std::vector<double> roll, std::vector<double> yc_left, std::vector<double> yc_right,
                      std::vector<double> A_left, std::vector<double> A_right, std::vector<double> B_left,
                      std::vector<double> B_right, double young, double poisson,
                      std::vector<double> G_left, std::vector<double> G_right) {
            ContactGeometryColumns c{std::move(y),       std::move(r_left),  std::move(r_right),
                                     std::move(delta_left), std::move(delta_right), std::move(roll),
                                     std::move(yc_left), std::move(yc_right), std::move(A_left),
                                     std::move(A_right), std::move(B_left),  std::move(B_right),
                                     std::move(G_left),  std::move(G_right)};
            return std::make_shared<ContactGeometryTable>(std::move(c), young, poisson);
          }),
          py::arg("y"), py::arg("r_left"), py::arg("r_right"), py::arg("delta_left"), py::arg("delta_right"),
          py::arg("roll"), py::arg("yc_left"), py::arg("yc_right"), py::arg("A_left"), py::arg("A_right"),
          py::arg("B_left"), py::arg("B_right"), py::arg("young"), py::arg("poisson"),
          py::arg("G_left") = std::vector<double>(), py::arg("G_right") = std::vector<double>(),
          "Columns (SI) per y node: rolling radii (m), contact angles in the track frame (rad), roll "
          "(rad), lateral contact positions (m), relative curvatures A (rolling direction) and B "
          "(lateral) (1/m); E (Pa), ν; optional Hertz constants G (m/N^(2/3), default from A, B)")
      .def_static(
          "conical",
          [](double conicity, double wheel_radius, double rail_profile_radius, double young, double poisson,
             double b0, double r0, double y_max, int n) {
            return std::make_shared<ContactGeometryTable>(ContactGeometryTable::conical(
                conicity, wheel_radius, rail_profile_radius, young, poisson, b0, r0, y_max, n));
          },
          py::arg("conicity"), py::arg("wheel_radius"), py::arg("rail_profile_radius"), py::arg("young"),
          py::arg("poisson"), py::arg("b0"), py::arg("r0"), py::arg("y_max"), py::arg("n"),
          "The conical tread of HertzCreepParams as a table (its limit case), n nodes on ±y_max (m)")
      .def_property_readonly("young", &ContactGeometryTable::young, "E (Pa)")
      .def_property_readonly("poisson", &ContactGeometryTable::poisson, "ν (–)")
      .def_property_readonly("y", [](const ContactGeometryTable& t) { return t.columns().y; }, "nodes (m)")
      .def(
          "evaluate",
          [](const ContactGeometryTable& t, double y) {
            check::finite("y", y, "m");
            ContactGeometryTable::Point p;
            t.evaluate(y, p);
            static const char* names[ContactGeometryTable::kFields] = {
                "r_left", "r_right", "delta_left", "delta_right", "roll", "yc_left", "yc_right",
                "G_left", "G_right", "ab_left", "ab_right", "C11_left", "C11_right", "C22_left", "C22_right",
                "C23_left", "C23_right", "C33_left", "C33_right"};
            py::dict d;
            for (int f = 0; f < ContactGeometryTable::kFields; ++f) {
              d[names[f]] = p.v[f];
              d[(std::string("d_") + names[f]).c_str()] = p.dv[f];
            }
            return d;
          },
          py::arg("y"),
          "The interpolated functions at y (m) and their derivatives d/dy ('d_' + name): radii (m), "
          "angles (rad), positions (m), G (m/N^(2/3)), ab = a·b/P^(2/3) (m²/N^(2/3)), C11, C22, C23, C33 (–)");

  py::class_<HertzCreepParams>(m, "HertzCreepParams", "Parameters of the hertz-creep contact law (SI)")
      .def(py::init<>())
      .def_readwrite("conicity", &HertzCreepParams::conicity)
      .def_readwrite("friction", &HertzCreepParams::friction)
      .def_readwrite("wheel_radius", &HertzCreepParams::wheel_radius)
      .def_readwrite("young", &HertzCreepParams::young)
      .def_readwrite("poisson", &HertzCreepParams::poisson)
      .def_readwrite("rail_profile_radius", &HertzCreepParams::rail_profile_radius)
      .def_readwrite("flange_clearance", &HertzCreepParams::flange_clearance)
      .def_readwrite("flange_stiffness", &HertzCreepParams::flange_stiffness)
      .def_readwrite("gravitational_stiffness", &HertzCreepParams::gravitational_stiffness)
      .def_readwrite("spin", &HertzCreepParams::spin,
                     "include the spin creepage (Kalker's f23, f33) in the creep forces and the yaw moment")
      .def_property(
          "geometry",
          [](const HertzCreepParams& p) { return std::const_pointer_cast<ContactGeometryTable>(p.geometry); },
          [](HertzCreepParams& p, std::shared_ptr<ContactGeometryTable> t) { p.geometry = std::move(t); },
          "ContactGeometryTable of a profile pair, or None for the conical tread")
      .def("validate", &HertzCreepParams::validate);

  py::class_<WheelsetContactState> st(m, "WheelsetContactState",
                                      "Relative wheel–rail kinematics of one wheelset (0 left, 1 right)");
  st.def(py::init<>())
      .def_readwrite("dy", &WheelsetContactState::dy)
      .def_readwrite("dy_dot", &WheelsetContactState::dy_dot)
      .def_readwrite("yaw", &WheelsetContactState::yaw)
      .def_readwrite("yaw_dot", &WheelsetContactState::yaw_dot)
      .def_readwrite("speed", &WheelsetContactState::speed);
  pair_property(st, "dz", &WheelsetContactState::dz, "wheel minus rail height (m), < 0: compression");
  pair_property(st, "dz_dot", &WheelsetContactState::dz_dot, "rate of dz (m/s)");

  py::class_<WheelsetContactForces> fo(m, "WheelsetContactForces",
                                       "Forces of the rails on the wheelset (0 left, 1 right)");
  fo.def(py::init<>())
      .def_readonly("Mz", &WheelsetContactForces::Mz)
      .def_readonly("creep_y", &WheelsetContactForces::creep_y)
      .def_readonly("dFy_ddy", &WheelsetContactForces::dFy_ddy)
      .def_readonly("dFy_ddy_dot", &WheelsetContactForces::dFy_ddy_dot)
      .def_readonly("dFy_dyaw", &WheelsetContactForces::dFy_dyaw)
      .def_readonly("dFy_dyaw_dot", &WheelsetContactForces::dFy_dyaw_dot)
      .def_readonly("dMz_ddy", &WheelsetContactForces::dMz_ddy)
      .def_readonly("dMz_ddy_dot", &WheelsetContactForces::dMz_ddy_dot)
      .def_readonly("dMz_dyaw", &WheelsetContactForces::dMz_dyaw)
      .def_readonly("dMz_dyaw_dot", &WheelsetContactForces::dMz_dyaw_dot)
      .def_property_readonly("in_contact", [](const WheelsetContactForces& f) {
        return std::array<bool, 2>{f.in_contact[0], f.in_contact[1]};
      });
  pair_readonly(fo, "P", &WheelsetContactForces::P, "normal force per wheel (N)");
  pair_readonly(fo, "Fy", &WheelsetContactForces::Fy, "lateral force per wheel (N, +y)");
  pair_readonly(fo, "Fx", &WheelsetContactForces::Fx, "longitudinal creep force per wheel (N, +x)");
  pair_readonly(fo, "creep_x", &WheelsetContactForces::creep_x, "longitudinal creepage per wheel");
  pair_readonly(fo, "creep_spin", &WheelsetContactForces::creep_spin,
                "spin creepage per wheel (1/m; 0 with the spin off)");
  pair_readonly(fo, "M_spin", &WheelsetContactForces::M_spin,
                "spin moment per wheel about its contact normal, saturated (N·m)");
  pair_readonly(fo, "dP_ddz", &WheelsetContactForces::dP_ddz, "∂P/∂dz per wheel (N/m)");
  pair_readonly(fo, "dP_ddy", &WheelsetContactForces::dP_ddy, "∂P/∂dy per wheel (N/m; 0 for the cone)");
  pair_readonly(fo, "dFy_ddz", &WheelsetContactForces::dFy_ddz, "∂(Fy0 + Fy1)/∂dz per wheel (N/m)");
  pair_readonly(fo, "dMz_ddz", &WheelsetContactForces::dMz_ddz, "∂Mz/∂dz per wheel (N·m/m)");

  m.def(
      "hertz_creep_forces",
      [](const HertzCreepParams& p, const WheelsetRef& w, const WheelsetContactState& s) {
        // the state is checked here (a NaN would give NaN forces); the coupled run's own states
        // are checked as they are integrated
        for (int k = 0; k < 2; ++k) {
          check::finite("state.dz[" + std::to_string(k) + "]", s.dz[k], "m");
          check::finite("state.dz_dot[" + std::to_string(k) + "]", s.dz_dot[k], "m/s");
        }
        check::finite("state.dy", s.dy, "m");
        check::finite("state.dy_dot", s.dy_dot, "m/s");
        check::finite("state.yaw", s.yaw, "rad");
        check::finite("state.yaw_dot", s.yaw_dot, "rad/s");
        WheelsetContactForces f;
        hertz_creep_forces(p, w, s, f);
        return f;
      },
      py::arg("params"), py::arg("wheelset"), py::arg("state"),
      "The hertz-creep law for one wheelset (signs: docs/vehicle.md)");
  m.def("hertz_constant", &hertz_constant, py::arg("wheel_radius"),
        "G = 4.57e-8·R^-0.149 (m/N^(2/3)), R in m");

  py::class_<ContactEllipse>(m, "ContactEllipse")
      .def_readonly("a", &ContactEllipse::a, "semi-axis along x (m)")
      .def_readonly("b", &ContactEllipse::b, "semi-axis along y (m)")
      .def_readonly("p0", &ContactEllipse::p0, "peak pressure (Pa)")
      .def_readonly("approach", &ContactEllipse::approach, "Hertz approach (m)");
  m.def("hertz_contact_ellipse", &hertz_contact_ellipse, py::arg("P"), py::arg("rolling_radius"),
        py::arg("rail_profile_radius"), py::arg("young"), py::arg("poisson"));
  py::class_<KalkerCoefficients>(m, "KalkerCoefficients")
      .def_readonly("C11", &KalkerCoefficients::C11)
      .def_readonly("C22", &KalkerCoefficients::C22)
      .def_readonly("C23", &KalkerCoefficients::C23)
      .def_readonly("C33", &KalkerCoefficients::C33);
  m.def("kalker_coefficients", &kalker_coefficients, py::arg("a_over_b"), py::arg("poisson"));
  py::class_<CreepCoefficients>(m, "CreepCoefficients")
      .def_readonly("f11", &CreepCoefficients::f11, "N")
      .def_readonly("f22", &CreepCoefficients::f22, "N")
      .def_readonly("f23", &CreepCoefficients::f23, "N·m")
      .def_readonly("f33", &CreepCoefficients::f33, "N·m²")
      .def_readonly("ellipse", &CreepCoefficients::ellipse);
  m.def(
      "kalker_creep_coefficients",
      [](const HertzCreepParams& p, double P) {
        p.validate();
        check::non_negative("P", P, "N");
        return kalker_creep_coefficients(p, P);
      },
      py::arg("params"), py::arg("P"), "Kalker's creep coefficients of one wheel at normal load P (N); 0 for P = 0");
  m.def(
      "shen_hedrick_elkins_factor",
      [](double F, double muP) {
        check::non_negative("F", F, "N (a force resultant's magnitude)");
        check::non_negative("muP", muP, "N (0: no normal load, no tangential force)");
        double d = 0;
        const double e = shen_hedrick_elkins_factor(F, muP, &d);
        return py::make_tuple(e, d);
      },
      py::arg("F"), py::arg("muP"), "(ε, dε/dF) of the SHE saturation");
}
