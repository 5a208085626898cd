// The coupled step's cheaper forms of its parts against the direct forms they replace, to the bit:
// the track flexibility between the channels summed over located terms, and the wheels' load added
// into the right-hand side in place and undone after the solve. Tolerance 0 in both: the same
// products added in the same order (the located sum leaves out only terms that are exactly zero,
// and adding a zero changes no sum), so any difference is a fault, not round-off.
#include <cmath>
#include <vector>

#include "check.hpp"
#include "fixtures.hpp"
#include "tblad/coupled_model.hpp"
#include "tblad/track.hpp"

using namespace tblad;

namespace {
constexpr double kL = 27.0;

// A ladder track on a simply supported span with 10 m approaches, and three wheelsets, the first
// two 0.2 m apart (they load some of the same rail DOFs) and the third 6 m behind.
struct Setup {
  ModalBridge br = tblad_test::ss_vertical_bridge(8, 0.02, kL, 1.0e4, 4.0, 109);
  TrackBridgeModel tb;
  Train train;
  RailIrregularity irr;
  CoupledOptions o;
  Setup() {
    TrackSpec spec;
    spec.type = TrackType::Ladder;
    spec.approach = 10.0;
    spec.spans = {kL};
    tb = build_track(spec, &br);
    train.vehicles = {tblad_test::rigid_wheelset(7000.0), tblad_test::rigid_wheelset(7000.0),
                      tblad_test::rigid_wheelset(7000.0)};
    train.offsets = {0.0, 0.2, 6.2};
    o.speed = 10.0;
    o.x_front_start = 10.0;
    o.x_last_end = 12.0;
  }
};
}  // namespace

TEST(the_located_track_flexibility_sums_the_same_terms_as_the_direct_one) {
  // For every channel pair of the wheelsets placed from before the track's start to beyond its end
  // (on the modelled track and on the continued rail): between(f, located f, g, located g) equals
  // the direct Σ f.w·g.w·at(dof_f, dof_g) exactly.
  Setup su;
  const CoupledModel m(su.tb, su.train, su.irr, su.o);
  const double x0 = su.tb.rail_nodes.front(), x1 = su.tb.rail_nodes.back();
  Placement p;
  std::vector<RailFlexibility::Located> loc;
  std::vector<int> at;
  int pairs = 0, nonzero = 0, differ = 0, outside = 0;
  for (double ref = x0 - 3.0; ref <= x1 + 9.0; ref += 0.37) {
    m.place(ref, p);
    for (int s = 0; s < m.nws; ++s) outside += p.outside[s];
    at.assign(m.nch + 1, 0);
    for (int a = 0; a < m.nch; ++a) at[a + 1] = at[a] + p.G[a].n;
    loc.resize(at[m.nch]);
    for (int a = 0; a < m.nch; ++a) m.flexibility->locate(p.G[a], loc.data() + at[a]);
    for (int a = 0; a < m.nch; ++a)
      for (int b = 0; b < m.nch; ++b) {
        const double direct = m.flexibility->between(p.G[a], p.G[b]);
        const double located = m.flexibility->between(p.G[a], loc.data() + at[a], p.G[b], loc.data() + at[b]);
        ++pairs;
        nonzero += direct != 0.0;
        differ += !(located == direct);
      }
  }
  CHECK(pairs > 1000);
  CHECK(nonzero > pairs / 10);  // not a sum of zeros
  CHECK(outside > 0);           // the continued rail's end-node functionals are among them
  CHECK(differ == 0);
}

TEST(the_in_place_track_load_is_r_plus_the_added_load_and_is_undone) {
  // load_track_rhs(r) gives r + L, with L a zeroed vector loaded by add_track_load (the sum the step
  // formed before), at every DOF; restore_track_rhs gives r back; the scratch is zero again. At
  // placements with the wheelsets on the track (two of them loading shared DOFs) and one beyond it.
  Setup su;
  const CoupledModel m(su.tb, su.train, su.irr, su.o);
  std::vector<WheelForces> f(m.nws);
  for (int s = 0; s < m.nws; ++s) {
    f[s].P[0] = 4.1e4 + 1.3e3 * s;
    f[s].P[1] = 3.7e4 - 0.9e3 * s;
    f[s].Fy[0] = 1.7e3 * (s + 1);
    f[s].Fy[1] = -2.3e3 + 0.4e3 * s;
  }
  Vec r(m.ntb);
  for (int i = 0; i < m.ntb; ++i) r[i] = 1e3 * std::sin(0.7 * i) + 0.5;
  const double x0 = su.tb.rail_nodes.front();
  int shared = 0;
  for (double ref : {x0 + 12.31, x0 + 3.0, x0 + 0.1}) {  // the last: the third wheelset beyond the start
    Placement p;
    m.place(ref, p);
    Vec load = Vec::Zero(m.ntb);
    m.add_track_load(p, f, load);
    const Vec expect = r + load;
    // DOFs that two wheelsets' load functionals share (r + load must not add a load twice)
    std::vector<int> hits(m.ntb, 0);
    for (int s = 0; s < m.nws; ++s)
      for (const Functional* g : {&p.G[3 * s], &p.G[3 * s + 1], &p.rail_lateral[0][s], &p.rail_lateral[1][s]})
        for (int q = 0; q < g->n; ++q) shared += ++hits[g->dofs[q]] == 2;
    Vec rr = r, scratch;
    std::vector<double> saved;
    m.load_track_rhs(p, f, rr, scratch, saved);
    int differ = 0, dirty = 0;
    for (int i = 0; i < m.ntb; ++i) {
      differ += !(rr[i] == expect[i]);
      dirty += scratch[i] != 0.0;
    }
    CHECK(differ == 0);
    CHECK(dirty == 0);
    CHECK(load.cwiseAbs().maxCoeff() > 1e3);  // the wheels load the track here
    m.restore_track_rhs(p, f, rr, saved);
    int restored = 0;
    for (int i = 0; i < m.ntb; ++i) restored += rr[i] == r[i];
    CHECK(restored == m.ntb);
  }
  CHECK(shared > 0);
}
