/// \file contact_corresponding.cpp
/// The `corresponding` contact law: a kinematic constraint, the wheels follow the rails.
#include "tblad/contact_law.hpp"
#include "tblad/errors.hpp"

namespace tblad {

void ContactLaw::forces(const WheelsetRef&, const ChannelKinematics&, WheelForces&) const {
  throw InputError("contact", "the '" + name() +
                                  "' law is a kinematic constraint: its forces are multipliers, not "
                                  "functions of the state (an index-3 DAE that IDA does not take)");
}

namespace {

class CorrespondingLaw final : public ContactLaw {
 public:
  std::string name() const override { return "corresponding"; }
  bool is_constraint() const override { return true; }
  void evaluate(const WheelsetRef&, const double lam[kContactChannels], const ChannelKinematics& k,
                ChannelResidual& out) const override {
    out = ChannelResidual();
    for (int c = 0; c < kContactChannels; ++c) {
      out.r[c] = k.d[c];  // the gap to close (m)
      out.dr_dd[c][c] = 1.0;
    }
    out.forces.P[0] = lam[0];
    out.forces.P[1] = lam[1];
    // the lateral force of the wheelset, split equally between its two wheels
    out.forces.Fy[0] = out.forces.Fy[1] = 0.5 * lam[2];
    out.forces.Mz = 0.0;
    out.in_contact[0] = lam[0] > 0.0;
    out.in_contact[1] = lam[1] > 0.0;
  }
};

}  // namespace

std::shared_ptr<const ContactLaw> make_corresponding_law() { return std::make_shared<CorrespondingLaw>(); }

}  // namespace tblad
