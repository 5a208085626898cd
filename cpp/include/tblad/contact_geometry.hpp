#pragma once
/// \file contact_geometry.hpp
/// Wheel–rail contact geometry as tabulated functions of the wheelset's lateral displacement
/// relative to the track, for the `hertz-creep` law (contact.hpp: HertzCreepParams::geometry).
///
/// Vehicle-dynamics programs describe a profile pair by *contact-geometry functions* of the
/// wheelset's lateral displacement y (m, + left): the rolling radii, the contact angles, the
/// wheelset's roll, the lateral contact positions and the relative curvatures of the Hertz ellipse
/// at each wheel. The Python module `tblad.contact_geometry` computes them from the wheel and rail
/// profiles by a rigid contact search; this table holds them on a grid and interpolates them.
///
/// Interpolation: piecewise-cubic Hermite with Fritsch–Carlson monotone slopes (PCHIP), which is
/// C¹ (the law's Jacobian, which uses the interpolant's exact derivative, stays consistent with
/// its values: Newton's convergence and the finite-difference checks need that), reproduces
/// linear data exactly (a cone's Δr = 2λy is interpolated without error), and does not overshoot
/// where a function rises steeply (the contact angle near the flange): a natural cubic spline
/// would ring there, and piecewise-linear interpolation has a derivative jump at every node.
/// Outside the grid every function keeps its end value (derivative 0): the grid should cover the
/// flange clearance, beyond which the law's flange spring acts.
#include <vector>

namespace tblad {

/// The tabulated columns as given (SI; index L = left wheel at y = +b0, R = right).
struct ContactGeometryColumns {
  std::vector<double> y;                     ///< wheelset lateral displacement (m, + left), increasing
  std::vector<double> r_left, r_right;       ///< rolling radii at the contact points (m, > 0)
  std::vector<double> delta_left, delta_right;  ///< contact angles in the track frame (rad, + rising
                                                ///< toward the field side; |δ| < 1.5)
  std::vector<double> roll;                  ///< wheelset roll of the rigid contact (rad, + lifts the left wheel)
  std::vector<double> yc_left, yc_right;     ///< lateral contact positions in the track frame (m, + left)
  /// Relative curvatures of the Hertz ellipse (1/m, > 0): A along the rolling direction
  /// (1/(2 r) for a wheel on a straight rail), B lateral ((κ_wheel + κ_rail)/2).
  std::vector<double> A_left, A_right, B_left, B_right;
  /// Optional Hertz constants G (m/N^{2/3}) of δ = G·P^{2/3}; empty: from A, B by Hertz's theory.
  std::vector<double> G_left, G_right;
};

/// The contact-geometry table with the Hertz and Kalker coefficients derived at each node.
class ContactGeometryTable {
 public:
  /// The interpolated fields, per wheel (0 left, 1 right).
  enum Field {
    kRadius0, kRadius1,    ///< rolling radius (m)
    kDelta0, kDelta1,      ///< contact angle (rad)
    kRoll,                 ///< wheelset roll (rad)
    kYc0, kYc1,            ///< lateral contact position (m)
    kG0, kG1,              ///< Hertz constant G (m/N^{2/3}): δ = G·P^{2/3}
    kAb0, kAb1,            ///< a·b/P^{2/3} of the Hertz ellipse (m²/N^{2/3})
    kC11_0, kC11_1,        ///< Kalker's C11 (–) at the ellipse's a/b
    kC22_0, kC22_1,        ///< Kalker's C22 (–)
    kC23_0, kC23_1,        ///< Kalker's C23 (–), lateral force of spin
    kC33_0, kC33_1,        ///< Kalker's C33 (–), spin moment of spin
    kFields
  };
  /// Values and their derivatives d/dy (unit/m) at one y.
  struct Point {
    double v[kFields] = {};
    double dv[kFields] = {};
  };
  /// Throws InputError naming the column and the node for bad data (sizes, non-increasing y,
  /// non-finite values, radii or curvatures ≤ 0, an ellipse outside Kalker's table, E ≤ 0,
  /// ν outside [0, 0.5]). `young` (Pa) and `poisson` (–) give E* and G_s of the coefficients.
  ContactGeometryTable(ContactGeometryColumns columns, double young, double poisson);

  /// The conical tread of HertzCreepParams as a table (the conical option's limit case):
  /// r = r0 ± λy, tan δ = ±λy/b0 (the roll λy/b0 alone tilts the normal: the conical option's
  /// gravitational term −P·λ·dy/b0 per wheel), roll λy/b0, y_c = ±b0 + y, A = 1/(2·wheel_radius),
  /// B = 1/(2·rail_profile_radius), G = hertz_constant(wheel_radius); n nodes on [−y_max, y_max].
  /// Its δ carries the roll alone, so the wheel's own angle γ = δ − s·roll is ~0: it is the conical
  /// option's limit with HertzCreepParams::spin off (with it on, the cone's spin −s·sin λ/r0 needs
  /// δ = atan λ, a table of constant contact angle and no roll).
  static ContactGeometryTable conical(double conicity, double wheel_radius, double rail_profile_radius,
                                      double young, double poisson, double b0, double r0,
                                      double y_max, int n);

  void evaluate(double y, Point& out) const;
  const ContactGeometryColumns& columns() const { return columns_; }
  /// The node values of one field (for checks and records).
  const std::vector<double>& node_values(Field f) const { return values_[f]; }
  double young() const { return young_; }
  double poisson() const { return poisson_; }
  double y_min() const { return columns_.y.front(); }
  double y_max() const { return columns_.y.back(); }

 private:
  ContactGeometryColumns columns_;
  double young_, poisson_;
  std::vector<double> values_[kFields];  // node values
  std::vector<double> slopes_[kFields];  // PCHIP node slopes
};

}  // namespace tblad
