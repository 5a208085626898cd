// Benchmark of the coupled train–track–bridge run (bench/README.md): the paper's case
// (examples/paper_ladder.json) — B-type metro cars (27 DOF each, Table 2) at 80 km/h over the
// 3 × 27 m viaduct on the ladder (or slab) track with 30 m approaches, dt = 1 ms, corresponding
// contact, the front wheelset starting 1 m before the deck and the run ending when the last wheelset
// is 1 m past it (python/tblad/case_study.py build_case).
//
// The bridge's modes come from a mode-set CSV written by Python (bench/make_bench_modes.py, from
// examples/bridge_3x27.json), so that the bench and the case study share one bridge. The rails are
// smooth unless --irregularity names a profile CSV (also written by make_bench_modes.py).
//
// Two sweeps: the number of cars (--cars, default 1,3,6,12,24) at the given approach, and the track
// length (approach 30, 60, 120 m) at 6 cars; then the setup alone on a fine mesh (fasteners every
// 0.125 m, rail elements 0.0625 m, --fine-approach, off with --no-fine-mesh). Each run prints
// `key: value` lines with the setup's parts; the summary tables at the end give µs per step
// relative to a cost linear in the cars, (µs/step at N cars)/(N/6 · µs/step at 6 cars), and the
// setup relative to one linear in the track–bridge DOFs, so that both linearities can be read off.
//
//   bench_coupled --modes FILE [--cars 1,3,6,12,24] [--track ladder|slab] [--approach 30]
//                 [--speed 80] [--repeat 1] [--irregularity FILE] [--approaches 30,60,120]
//                 [--spans 27,27,27] [--record-every 1] [--no-length-sweep]
//                 [--contact corresponding|hertz-creep] [--dt 0.001] [--rail-element 0.15625]
//                 [--gamma G (Newmark's γ, β = (γ + ½)²/4; default 0.51 corresponding, 0.5 hertz-creep)]
//                 [--baseline-modes FILE [--baseline-irregularity FILE]] [--no-fine-mesh]
//                 [--fine-approach 30] [--cold-start]
//
// --baseline-modes runs, in the same process after sweep 1, the earlier default of the case study
// (corresponding contact, dt = 1 ms, half-bay rail elements) on that mode set (and profile) at 6
// cars, and prints this run's times beside it with their ratios.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tblad/coupled.hpp"
#include "tblad/coupled_model.hpp"
#include "tblad/errors.hpp"
#include "tblad/modal_bridge.hpp"
#include "tblad/track.hpp"
#include "tblad/vehicle.hpp"
#include "bench_inputs.hpp"

using namespace tblad;
using namespace tblad::bench;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double cpu_seconds() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

double peak_rss_mib() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: KiB
}

struct Config {
  TrackType track = TrackType::Ladder;
  std::vector<double> spans{27.0, 27.0, 27.0};
  double speed_kmh = 80.0;
  double dt = 1e-3;
  ContactModel contact = ContactModel::Corresponding;
  double gamma = -1.0;  ///< Newmark's γ (β = (γ + ½)²/4); < 0: the case file's default for the law
  double rail_element = TrackSpec().rail.element_length;  ///< rail element length (m)
  int record_every = 1;
  int repeat = 1;
  bool cold_start = false;  ///< each step's contact iteration from zero forces (CoupledOptions::warm_start off)
};

const char* contact_name(ContactModel c) {
  return c == ContactModel::HertzCreep ? "hertz-creep" : "corresponding";
}

// Newmark's γ of a run: as given, or the case file's default for the law (run.newmark_gamma:
// kConstraintNewmarkGamma for the corresponding constraint, whose trapezoidal ringing at half the
// sampling rate grows over a long train, 0.5 for a force law)
double gamma_of(const Config& cfg) {
  if (cfg.gamma >= 0) return cfg.gamma;
  return cfg.contact == ContactModel::Corresponding ? kConstraintNewmarkGamma : 0.5;
}

struct RunRow {
  int cars = 0;
  double approach = 0.0;
  int dofs_tb = 0, dofs_veh = 0;
  long steps = 0;
  double build_s = 0, setup_s = 0, loop_s = 0, total_s = 0;
  double cpu_s = 0;  ///< process CPU time of build + simulate_coupled (s); < total_s = lost to other load
  double us_step = 0, us_dof_step = 0, sim_per_wall = 0, iter_mean = 0;
  double loop_cpu_s = 0, us_step_cpu = 0;  ///< the loop's process CPU time (s) and per step (µs)
  int iter_max = 0;
  int unconverged = 0;        ///< steps whose contact iteration stopped unconverged
  double rss_mib = 0;
  SetupTimes parts;           ///< the setup by part (s, wall)
  SetupTimes parts_cpu;       ///< the same parts' process CPU time (s)
  StepTimes step;             ///< the loop's wall time by part of the step (s)
  double setup_cpu_s = 0;     ///< process CPU of a second setup (model and static start) (s)
  std::string flex_method;    ///< how the windowed flexibility was computed
  int flex_band = 0, flex_global = 0;
  bool setup_only = false;    ///< a setup-only run (one step)
  const char* mesh = "default";
};

// The fine mesh: fasteners every 0.125 m with rail elements of 0.0625 m (the track allows at most
// half the fastener spacing), the pads a fifth as stiff (and damped) as the 0.625 m default so that
// the support per metre is the same; 50 fasteners on a 6.25 m ladder unit from 0.0625 m.
void make_fine(TrackSpec& spec) {
  const double f = 0.125 / spec.fastener.spacing;
  spec.fastener.spacing = 0.125;
  spec.fastener.vertical.k *= f;
  spec.fastener.vertical.c *= f;
  spec.fastener.lateral.k *= f;
  spec.fastener.lateral.c *= f;
  spec.rail.element_length = 0.0625;
  spec.ladder.fasteners_per_unit = 50;
  spec.ladder.first_fastener = 0.0625;
}

double setup_parts_sum(const SetupTimes& p) {
  return p.vehicles + p.continuation + p.factorisation + p.flexibility + p.static_start;
}

RunRow run_case(const Config& cfg, const ModalBridge& bridge, const RailIrregularity& irr, int cars,
                double approach, bool fine = false) {
  RunRow best;
  best.total_s = 1e300;
  for (int k = 0; k < std::max(1, cfg.repeat); ++k) {
    const auto t0 = Clock::now();
    const double cpu0 = cpu_seconds();
    TrackSpec spec;
    spec.type = cfg.track;
    spec.approach = approach;
    spec.spans = cfg.spans;
    spec.rail.element_length = cfg.rail_element;
    if (fine) make_fine(spec);
    const TrackBridgeModel track = build_track(spec, &bridge);
    const Train train = uniform_train(metro_b_car(CarParams()), cars, CarParams().car_length);
    const double build_s = seconds_since(t0);

    CoupledOptions opt;
    opt.speed = cfg.speed_kmh / 3.6;
    opt.dt = cfg.dt;
    opt.contact = cfg.contact;
    opt.gamma = gamma_of(cfg);
    opt.beta = (opt.gamma + 0.5) * (opt.gamma + 0.5) / 4.0;
    opt.x_front_start = track.bridge_begin - 1.0;
    opt.x_last_end = track.bridge_end + 1.0;
    opt.record_every = cfg.record_every;
    opt.warm_start = !cfg.cold_start;
    if (fine) opt.max_steps = 1;  // the setup alone (and one step)
    opt.stop_on_nonconvergence = false;  // a step at the iteration's round-off floor is counted, not fatal
    // the setup once more on its own, for its process CPU time (on a loaded machine the wall
    // clock counts the time the core was given to others)
    const double cpu_setup0 = cpu_seconds();
    {
      const CoupledModel m(track, train, irr, opt);
      const CoupledState s0 = static_start(m);
      (void)s0;
    }
    const double setup_cpu = cpu_seconds() - cpu_setup0;
    const double cpu1 = cpu_seconds();
    const auto t1 = Clock::now();
    const CoupledResult r = simulate_coupled(track, train, irr, opt);
    const double sim_s = seconds_since(t1);
    const double sim_cpu = cpu_seconds() - cpu1;
    const double cpu_s = (cpu_setup0 - cpu0) + sim_cpu;  // build + simulate_coupled

    RunRow row;
    row.cars = cars;
    row.approach = approach;
    row.dofs_tb = r.dofs_track_bridge;
    row.dofs_veh = r.dofs_vehicles;
    row.steps = r.steps;
    row.build_s = build_s;
    row.setup_s = r.setup_seconds;
    row.loop_s = r.wall_seconds;
    row.total_s = build_s + sim_s;  // everything from the mode set on: assembly, setup, loop, output
    row.cpu_s = cpu_s;
    const double steps = static_cast<double>(std::max(1L, r.steps));
    row.us_step = r.wall_seconds * 1e6 / steps;
    row.loop_cpu_s = sim_cpu - setup_parts_sum(r.setup_cpu_times);  // the loop and its recording
    row.us_step_cpu = row.loop_cpu_s * 1e6 / steps;
    row.us_dof_step = row.us_step / static_cast<double>(r.dofs_track_bridge + r.dofs_vehicles);
    row.sim_per_wall = steps * cfg.dt / r.wall_seconds;
    row.iter_mean = r.iterations_mean;
    row.iter_max = r.iterations_max;
    row.unconverged = static_cast<int>(r.unconverged.size());
    row.parts = r.setup_times;
    row.parts_cpu = r.setup_cpu_times;
    row.step = r.step_times;
    row.setup_cpu_s = setup_cpu;
    row.flex_method = r.flexibility_method;
    row.flex_band = r.flexibility_band;
    row.flex_global = r.flexibility_global_dofs;
    row.setup_only = fine;
    row.mesh = fine ? "fine (pads 0.125 m, rail 0.0625 m)" : "default";
    if (k == 0 || row.total_s < best.total_s) best = row;  // best of N by total wall
  }
  best.rss_mib = peak_rss_mib();
  return best;
}


void print_row(const RunRow& r, int repeat) {
  std::printf("--- run: %d car(s), approach %.1f m\n", r.cars, r.approach);
  std::printf("cars: %d\n", r.cars);
  std::printf("approach_m: %.1f\n", r.approach);
  std::printf("dofs_track_bridge: %d\n", r.dofs_tb);
  std::printf("dofs_vehicles: %d\n", r.dofs_veh);
  std::printf("dofs_total: %d\n", r.dofs_tb + r.dofs_veh);
  std::printf("steps: %ld\n", r.steps);
  std::printf("build_seconds: %.4f\n", r.build_s);
  std::printf("setup_seconds: %.4f\n", r.setup_s);
  std::printf("setup_cpu_seconds: %.4f (a second setup's process CPU; wall %.4f above)\n", r.setup_cpu_s, r.setup_s);
  auto part = [&](const char* name, double wall, double cpu, const char* note) {
    std::printf("setup_%s_seconds: %.4f (cpu %.4f)%s\n", name, wall, cpu, note);
  };
  part("vehicles", r.parts.vehicles, r.parts_cpu.vehicles, " validation, the vehicles' effective flexibilities");
  part("continuation", r.parts.continuation, r.parts_cpu.continuation, "");
  part("factorisation", r.parts.factorisation, r.parts_cpu.factorisation, " end springs, K_eff assembly, CHOLMOD");
  part("flexibility", r.parts.flexibility, r.parts_cpu.flexibility, "");
  std::printf("flexibility_method: %s (band %d, %d global DOFs)\n", r.flex_method.c_str(), r.flex_band, r.flex_global);
  part("static_start", r.parts.static_start, r.parts_cpu.static_start, "");
  std::printf("setup_other_seconds: %.4f (recorder)\n", r.setup_s - setup_parts_sum(r.parts));
  if (r.setup_only) {
    std::printf("peak_rss_mib_so_far: %.1f\n", r.rss_mib);
    std::fflush(stdout);
    return;
  }
  std::printf("loop_wall_seconds: %.4f\n", r.loop_s);
  std::printf("total_wall_seconds%s: %.4f\n", repeat > 1 ? " (best of repeats)" : "", r.total_s);
  std::printf("cpu_seconds: %.4f (cpu/wall %.2f)\n", r.cpu_s, r.cpu_s / r.total_s);
  std::printf("loop_cpu_seconds: %.4f\n", r.loop_cpu_s);
  std::printf("us_per_step: %.2f (cpu %.2f)\n", r.us_step, r.us_step_cpu);
  std::printf("us_per_dof_step: %.5f\n", r.us_dof_step);
  std::printf("simulated_s_per_wall_s: %.4f\n", r.sim_per_wall);
  std::printf("iterations_mean: %.3f\n", r.iter_mean);
  std::printf("iterations_max: %d\n", r.iter_max);
  std::printf("unconverged_steps: %d\n", r.unconverged);
  const double per = 1e6 / static_cast<double>(std::max(1L, r.steps));
  for (const auto& [name, v] : r.step.parts()) std::printf("step_%s_us: %.2f\n", name, v * per);
  std::printf("peak_rss_mib_so_far: %.1f\n", r.rss_mib);
  std::fflush(stdout);
}

// µs per step by part of the step for each run, and each part's share of the loop.
void print_step_table(const std::vector<RunRow>& rows) {
  std::printf("\n=== summary: the step by part, us per step (wall; the parts sum to the loop)\n| cars | approach m |");
  for (const auto& [name, v] : StepTimes().parts()) {
    (void)v;
    std::printf(" %s |", name);
  }
  std::printf(" sum | loop |\n|---:|---:|");
  for (size_t k = 0; k < StepTimes().parts().size() + 2; ++k) std::printf("---:|");
  std::printf("\n");
  for (const auto& r : rows) {
    if (r.setup_only) continue;
    const double per = 1e6 / static_cast<double>(std::max(1L, r.steps));
    double sum = 0;
    std::printf("| %d | %.0f |", r.cars, r.approach);
    for (const auto& [name, v] : r.step.parts()) {
      (void)name;
      sum += v;
      std::printf(" %.1f |", v * per);
    }
    std::printf(" %.1f | %.1f |\n", sum * per, r.us_step);
  }
}

void print_table(const char* title, const std::vector<RunRow>& rows, bool by_cars) {
  // the reference row: 6 cars (by cars) or the first row (by length)
  const RunRow* ref = &rows.front();
  if (by_cars)
    for (const auto& r : rows)
      if (r.cars == 6) ref = &r;
  std::printf("\n%s\n", title);
  std::printf("| cars | approach m | DOF t-b | DOF veh | DOF total | steps | build s | setup s | "
              "loop s | total s | cpu/wall | us/step | us/step cpu | us/DOF/step | sim s/wall s | iter mean | peak RSS MiB | %s | %s |\n",
              by_cars ? "us/step / (N/6 us/step at 6)" : "setup / (DOF ratio x setup at first)",
              by_cars ? "the same, cpu" : "the same, cpu");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& r : rows) {
    const double ratio = by_cars ? r.us_step / (static_cast<double>(r.cars) / ref->cars * ref->us_step)
                                 : r.setup_s / (static_cast<double>(r.dofs_tb) / ref->dofs_tb * ref->setup_s);
    const double ratio_cpu = by_cars ? r.us_step_cpu / (static_cast<double>(r.cars) / ref->cars * ref->us_step_cpu)
                                     : r.setup_cpu_s / (static_cast<double>(r.dofs_tb) / ref->dofs_tb * ref->setup_cpu_s);
    std::printf("| %d | %.0f | %d | %d | %d | %ld | %.3f | %.3f | %.3f | %.3f | %.2f | %.1f | %.1f | %.4f | %.3f | "
                "%.2f | %.1f | %.2f | %.2f |\n",
                r.cars, r.approach, r.dofs_tb, r.dofs_veh, r.dofs_tb + r.dofs_veh, r.steps, r.build_s,
                r.setup_s, r.loop_s, r.total_s, r.cpu_s / r.total_s, r.us_step, r.us_step_cpu, r.us_dof_step,
                r.sim_per_wall, r.iter_mean, r.rss_mib, ratio, ratio_cpu);
  }
  // the train's part of the step: what each car adds to the one-car run's step (CPU), constant if
  // the cost is linear in the cars (a fixed track part plus a part per car)
  const RunRow* one = nullptr;
  for (const auto& r : rows)
    if (by_cars && r.cars == 1) one = &r;
  if (one) {
    std::printf("\nper car added to the 1-car run (CPU): (us/step at N - at 1) / (N - 1)\n");
    std::printf("| cars | us/step cpu | per car added | relative to the first |\n");
    std::printf("|---:|---:|---:|---:|\n");
    double first = 0;
    for (const auto& r : rows) {
      if (r.cars <= 1) continue;
      const double per = (r.us_step_cpu - one->us_step_cpu) / (r.cars - 1);
      if (first == 0) first = per;
      std::printf("| %d | %.1f | %.2f | %.2f |\n", r.cars, r.us_step_cpu, per, per / first);
    }
  }
  std::fflush(stdout);
}

void print_setup_table(const std::vector<RunRow>& rows) {
  const RunRow* ref = nullptr;  // setup per track-bridge DOF relative to the 6-car default-mesh row with the fewest DOFs
  for (const auto& r : rows)
    if (!r.setup_only && r.cars == 6 && (!ref || r.dofs_tb < ref->dofs_tb)) ref = &r;
  if (!ref) ref = &rows.front();
  std::printf("\n=== summary: the setup by part, wall s (process CPU s)\n");
  std::printf("| mesh | cars | approach m | DOF t-b | setup s | setup cpu s | vehicles | continuation | factorisation | "
              "flexibility | static start | flexibility method | setup per DOF / ref |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|\n");
  for (const auto& r : rows)
    std::printf("| %s | %d | %.0f | %d | %.3f | %.3f | %.3f (%.3f) | %.3f (%.3f) | %.3f (%.3f) | %.3f (%.3f) | "
                "%.3f (%.3f) | %s (band %d, %d global) | %.2f |\n",
                r.mesh, r.cars, r.approach, r.dofs_tb, r.setup_s, r.setup_cpu_s, r.parts.vehicles, r.parts_cpu.vehicles,
                r.parts.continuation, r.parts_cpu.continuation, r.parts.factorisation, r.parts_cpu.factorisation,
                r.parts.flexibility, r.parts_cpu.flexibility, r.parts.static_start, r.parts_cpu.static_start,
                r.flex_method.c_str(), r.flex_band, r.flex_global, (r.setup_s / r.dofs_tb) / (ref->setup_s / ref->dofs_tb));
  std::fflush(stdout);
}

void usage() {
  std::fprintf(stderr,
               "usage: bench_coupled --modes FILE [--cars 1,3,6,12,24] [--track ladder|slab] "
               "[--approach 30] [--speed 80] [--repeat 1]\n"
               "                     [--irregularity FILE] [--approaches 30,60,120] "
               "[--spans 27,27,27] [--record-every 1] [--no-length-sweep]\n"
               "                     [--contact corresponding|hertz-creep] [--dt 0.001] "
               "[--rail-element 0.15625] [--gamma G]\n"
               "                     [--baseline-modes FILE [--baseline-irregularity FILE]]\n"
               "                     [--no-fine-mesh] [--fine-approach 30] [--cold-start]\n"
               "  --modes FILE: mode-set CSV of the bridge (python3 bench/make_bench_modes.py)\n"
               "  --baseline-modes FILE: also run the earlier default (corresponding, dt 1 ms, "
               "half-bay rails) on this mode set, 6 cars, and print the ratios\n"
               "  --cold-start: each step's contact iteration from zero forces and the free response "
               "(CoupledOptions::warm_start off; the default starts from the previous step's)\n");
}

}  // namespace

int main(int argc, char** argv) {
  Config cfg;
  std::string modes_path, irr_path, base_modes_path, base_irr_path;
  std::vector<double> cars_list{1, 3, 6, 12, 24}, approaches{30, 60, 120};
  double approach = 30.0, fine_approach = 30.0;
  bool length_sweep = true, fine_mesh = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail(a + ": needs a value");
      return argv[++i];
    };
    if (a == "--modes") modes_path = value();
    else if (a == "--cars") cars_list = parse_list(value(), "--cars");
    else if (a == "--track") {
      try {
        cfg.track = track_type_from_string(value());
      } catch (const InputError&) {
        fail("--track: must be ladder or slab");
      }
    } else if (a == "--approach") approach = to_double(value(), "--approach");
    else if (a == "--approaches") approaches = parse_list(value(), "--approaches");
    else if (a == "--speed") cfg.speed_kmh = to_double(value(), "--speed");
    else if (a == "--repeat") cfg.repeat = static_cast<int>(to_double(value(), "--repeat"));
    else if (a == "--irregularity") irr_path = value();
    else if (a == "--spans") cfg.spans = parse_list(value(), "--spans");
    else if (a == "--record-every") cfg.record_every = static_cast<int>(to_double(value(), "--record-every"));
    else if (a == "--no-length-sweep") length_sweep = false;
    else if (a == "--no-fine-mesh") fine_mesh = false;
    else if (a == "--cold-start") cfg.cold_start = true;
    else if (a == "--fine-approach") fine_approach = to_double(value(), "--fine-approach");
    else if (a == "--dt") cfg.dt = to_double(value(), "--dt");
    else if (a == "--rail-element") cfg.rail_element = to_double(value(), "--rail-element");
    else if (a == "--gamma") cfg.gamma = to_double(value(), "--gamma");
    else if (a == "--contact") {
      const std::string c = value();
      if (c == "corresponding") cfg.contact = ContactModel::Corresponding;
      else if (c == "hertz-creep") cfg.contact = ContactModel::HertzCreep;
      else fail("--contact: must be corresponding or hertz-creep, got '" + c + "'");
    } else if (a == "--baseline-modes") base_modes_path = value();
    else if (a == "--baseline-irregularity") base_irr_path = value();
    else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else {
      usage();
      fail("unknown argument '" + a + "'");
    }
  }
  if (modes_path.empty()) {
    usage();
    fail("--modes FILE is required (write it with: python3 bench/make_bench_modes.py "
         "build-bench/paper_modes.csv)");
  }
  for (double c : cars_list)
    if (!(c >= 1) || c != std::floor(c)) fail("--cars: integers >= 1");
  if (!(cfg.speed_kmh > 0)) fail("--speed: must be > 0 km/h");
  if (cfg.repeat < 1) fail("--repeat: must be >= 1");
  if (cfg.record_every < 1) fail("--record-every: must be >= 1");
  if (!(cfg.dt > 0) || !std::isfinite(cfg.dt)) fail("--dt: must be a finite time step > 0 s");
  if (cfg.gamma >= 0 ? !(cfg.gamma >= 0.5 && cfg.gamma <= 1.0) : cfg.gamma != -1.0)
    fail("--gamma: Newmark's gamma, 0.5 .. 1 (beta = (gamma + 1/2)^2/4)");
  if (!(cfg.rail_element > 0) || !std::isfinite(cfg.rail_element))
    fail("--rail-element: must be a finite length > 0 m");
  if (!base_irr_path.empty() && base_modes_path.empty())
    fail("--baseline-irregularity: only with --baseline-modes");

  const auto t_read = Clock::now();
  const ModalBridge bridge = read_modes_csv(modes_path);
  const double read_s = seconds_since(t_read);
  RailIrregularity irr;
  if (!irr_path.empty()) irr = read_irregularity_csv(irr_path);

  std::printf("problem: B-type metro cars (27 DOF, Table 2) over the 3-span viaduct, %s track, "
              "%.0f km/h, dt = %g s, Newmark gamma %g, %s contact, rail elements %g m, x from deck start "
              "- 1 m to deck end + 1 m\n",
              to_string(cfg.track), cfg.speed_kmh, cfg.dt, gamma_of(cfg), contact_name(cfg.contact),
              cfg.rail_element);
  std::printf("modes_file: %s\n", modes_path.c_str());
  std::printf("bridge_modes: %d (%.3f .. %.3f Hz), stations: %d, deck %.2f .. %.2f m\n", bridge.modes(),
              bridge.frequencies_hz[0], bridge.frequencies_hz[bridge.modes() - 1],
              static_cast<int>(bridge.x.size()), bridge.x_begin(), bridge.x_end());
  std::printf("modes_read_seconds: %.4f\n", read_s);
  std::printf("rails: %s\n", irr.empty() ? "smooth" : irr_path.c_str());
  std::printf("record_every: %d\n", cfg.record_every);
  std::printf("repeat: %d (each run: the repeat with the least total wall)\n", cfg.repeat);
  std::fflush(stdout);

  std::vector<RunRow> car_rows, len_rows, fine_rows;
  try {
    std::printf("\n=== sweep 1: number of cars (approach %.1f m)\n", approach);
    for (double c : cars_list) {
      car_rows.push_back(run_case(cfg, bridge, irr, static_cast<int>(c), approach));
      print_row(car_rows.back(), cfg.repeat);
    }
    if (length_sweep) {
      std::printf("\n=== sweep 2: track length (6 cars)\n");
      for (double ap : approaches) {
        // reuse the 6-car run of sweep 1 where it is the same case
        auto same = std::find_if(car_rows.begin(), car_rows.end(),
                                 [&](const RunRow& r) { return r.cars == 6 && r.approach == ap; });
        if (same != car_rows.end()) {
          len_rows.push_back(*same);
          std::printf("--- run: 6 car(s), approach %.1f m: as in sweep 1\n", ap);
        } else {
          len_rows.push_back(run_case(cfg, bridge, irr, 6, ap));
          print_row(len_rows.back(), cfg.repeat);
        }
      }
    }
    if (fine_mesh) {
      std::printf("\n=== the setup on a fine mesh (fasteners every 0.125 m, rail elements 0.0625 m), 6 cars, approach %.1f m\n",
                  fine_approach);
      fine_rows.push_back(run_case(cfg, bridge, irr, 6, fine_approach, true));
      print_row(fine_rows.back(), cfg.repeat);
    }
  } catch (const std::exception& e) {
    fail(std::string("run failed: ") + e.what());
  }

  print_table("=== summary: cost per step vs number of cars (ratio: relative to linear in the cars through 6 cars)",
              car_rows, true);
  if (length_sweep)
    print_table("=== summary: cost vs track length, 6 cars (ratio: setup relative to linear in the track-bridge DOFs "
                "through the first row)",
                len_rows, false);
  {
    std::vector<RunRow> all = car_rows;
    for (const auto& r : len_rows)
      if (std::none_of(all.begin(), all.end(), [&](const RunRow& q) { return q.cars == r.cars && q.approach == r.approach; }))
        all.push_back(r);
    all.insert(all.end(), fine_rows.begin(), fine_rows.end());
    print_setup_table(all);
    print_step_table(all);
  }

  if (!base_modes_path.empty()) {
    // the earlier default of the case study, run in the same process: corresponding contact,
    // dt = 1 ms, half-bay rail elements, its own mode set and profile
    Config base = cfg;
    base.contact = ContactModel::Corresponding;
    base.gamma = -1.0;  // the law's default
    base.dt = 1e-3;
    base.rail_element = 0.3125;
    const ModalBridge base_bridge = read_modes_csv(base_modes_path);
    RailIrregularity base_irr;
    if (!base_irr_path.empty()) base_irr = read_irregularity_csv(base_irr_path);
    auto six = std::find_if(car_rows.begin(), car_rows.end(),
                            [&](const RunRow& r) { return r.cars == 6 && r.approach == approach; });
    try {
      const RunRow now = six != car_rows.end() ? *six : run_case(cfg, bridge, irr, 6, approach);
      std::printf("\n=== baseline: the earlier default (corresponding, dt = 1 ms, rail elements 0.3125 m, "
                  "%d modes to %.1f Hz, rails: %s), 6 cars\n",
                  base_bridge.modes(), base_bridge.frequencies_hz[base_bridge.modes() - 1],
                  base_irr.empty() ? "smooth" : base_irr_path.c_str());
      const RunRow b = run_case(base, base_bridge, base_irr, 6, approach);
      print_row(b, cfg.repeat);
      std::printf("\n| 6 cars | DOF total | steps | setup s | loop s | total s | us/step |\n");
      std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
      std::printf("| this run (%s, dt %g s, %d modes, rail %g m) | %d | %ld | %.3f | %.3f | %.3f | %.1f |\n",
                  contact_name(cfg.contact), cfg.dt, bridge.modes(), cfg.rail_element,
                  now.dofs_tb + now.dofs_veh, now.steps, now.setup_s, now.loop_s, now.total_s, now.us_step);
      std::printf("| baseline (corresponding, dt 0.001 s, %d modes, rail 0.3125 m) | %d | %ld | %.3f | %.3f | "
                  "%.3f | %.1f |\n",
                  base_bridge.modes(), b.dofs_tb + b.dofs_veh, b.steps, b.setup_s, b.loop_s, b.total_s, b.us_step);
      std::printf("ratio_total_wall (this / baseline): %.2f\n", now.total_s / b.total_s);
      std::printf("ratio_loop_wall (this / baseline): %.2f\n", now.loop_s / b.loop_s);
      std::printf("ratio_us_per_step (this / baseline): %.2f\n", now.us_step / b.us_step);
    } catch (const std::exception& e) {
      fail(std::string("baseline run failed: ") + e.what());
    }
  }

  std::printf("\npeak_rss_mib: %.1f\n", peak_rss_mib());
  for (const auto& r : car_rows)
    if (r.cars == 6 && r.approach == 30.0 && cfg.speed_kmh == 80.0)
      std::printf("goal (6 cars, 80 km/h, %s, total wall < 5 s): %.3f s -> %s\n", to_string(cfg.track),
                  r.total_s, r.total_s < 5.0 ? "met" : "NOT met");
  return 0;
}
