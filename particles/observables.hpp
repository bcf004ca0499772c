// Pile observables of thesis §2.5.4 and §4.2 sampled every `observables.every` steps:
//  * angle of repose alpha(t) from the highest grain per bin and a least-squares line, and its
//    time average with an autocorrelation-aware standard error; roughness (Fig 4.3);
//  * velocity profile in a column at x = L/4 against depth (in d) and against normalised
//    height (base 0, surface 1), time averaged (Fig 4.13);
//  * magnetic F_total = sum_j F_ij . r^_ij over all grains within the cutoff, and
//    F_net = F_total / (touching neighbours), binned in normalised height in the same column
//    (§4.2.6, Figs 4.10 and 4.12). The thesis defines F_net as the mean over "all N
//    neighbouring particles" but then notes F_total / F_net ~ 4.5, the mean contact number:
//    we divide by the contact number, which is what that ratio says was done;
//  * kinetic energy, grains present / inserted / removed, contacts per grain;
//  * events: insertions and avalanche start/stop. The signal (§4.2.7: the motion of a pile fed
//    slowly is intermittent surface and bulk slips) is the kinetic energy of the moving grains
//    only, in units of m g d: grains faster than avalanche_moving sqrt(g d), touching something,
//    outside the insertion zone, and not a freshly inserted grain that has not yet come to rest
//    once. The mean speed of all grains does not do: in an L = 50 d pile a surface avalanche
//    moves a few percent of ~1000 grains. Start above avalanche_on, stop below avalanche_off
//    (hysteresis), each crossing held for avalanche_min_duration (shorter blips are dropped);
//    a stop records alpha before and after, the depth motion reached and the mass moved (grains
//    displaced by more than avalanche_displacement d between start and stop).
//  * in 3D (sim.dimension = 3) also the wall forces F_a, F_w and the transverse profiles of
//    particles/observables_3d.hpp, on the profile samples; written under /walls and /profile3d.
// All state is plain named vectors so a checkpoint can store and restore it exactly.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "particles/dem.hpp"
#include "particles/observables_3d.hpp"
#include "particles/snapshots.hpp"
#include "particles/statistics.hpp"

namespace magpile {
class H5Writer;
class Params;
}

namespace magpile::dem {

struct SurfaceFit {
  double alpha_deg = std::numeric_limits<double>::quiet_NaN();
  double roughness_d = std::numeric_limits<double>::quiet_NaN();
  LineFit line;  // centre height of the surface grains: y = a + b x
  std::vector<double> xs, ys;  // the surface grains used
};
// Surface grains: in each bin of width bin_width between skip_left and L - skip_right, the grain
// with the highest centre, if higher than min_height. alpha = -atan(slope) (the pile descends to +x).
SurfaceFit fit_surface(const std::vector<double>& x, const std::vector<double>& y, const DemConfig& c);
// The same over [x0, x1): fit_surface is fit_surface_span(x, y, c, skip_left d, L - skip_right d). Over the
// whole container (0, L) it is the thesis's literal definition (§2.5.4: "the length of the container was
// divided into bins, and the highest particle in each bin identified"), insertion zone and foot included.
SurfaceFit fit_surface_span(const std::vector<double>& x, const std::vector<double>& y, const DemConfig& c, double x0,
                            double x1);

// The events a run records (thesis §2.5.4 insertions, §4.2.7 avalanches), one type per kind.
// An insertion is the engine's InsertEvent (dem.hpp).
struct AvalancheStart {
  double time;              // s: when the signal first crossed avalanche_on (recorded once confirmed)
  double alpha_before_deg;  // the surface of the sample before the motion
  double peak_signal;       // m g d, up to the confirmation
  double moving_grains;     // at the confirmation
};
struct AvalancheStop {
  double time;              // s: when the signal fell below avalanche_off for good
  double alpha_before_deg, alpha_after_deg;
  double depth_d;           // starting depth below the surface line of the deepest displaced grain, in d
  double mass_kg;           // mass displaced by more than avalanche_displacement d (or gone)
};
using Event = std::variant<InsertEvent, AvalancheStart, AvalancheStop>;
enum EventKind { kInsert = 0, kAvalancheStart = 1, kAvalancheStop = 2 };  // Event::index(), as stored
const char* event_name(int kind);
double event_time(const Event& e);

// The avalanche detector's state between samples (see the header comment).
struct AvalancheState {
  enum Phase { Quiet = 0, Starting = 1, Moving = 2, Stopping = 3 } phase = Quiet;
  double t_start = 0, alpha_before_deg = 0;
  double line_a = 0, line_b = 0;  // the surface line y = a + b x at the start
  double t_crossing = 0;          // Stopping: when the signal fell below avalanche_off
  double peak_signal = 0;         // m g d
};

class Observer {
 public:
  explicit Observer(const DemConfig& c);
  void sample(Simulation& sim);
  void write(H5Writer& w) const;
  // Snapshots (observables.snapshot_every) are written as they are taken, under `base`
  // (particles/snapshots.hpp); without this call they are counted only.
  void write_snapshots_as(const std::string& base, const Params& p);
  std::size_t snapshots() const { return sn_t_.size(); }
  nlohmann::json summary() const;
  MeanSem alpha_average() const;
  const Observer3d& obs3d() const { return o3_; }
  bool averaging() const { return avg_start_ == avg_start_; }

  // Time series (one entry per sample).
  std::vector<double> t, alpha, rough, ke, n_grains, n_ins, n_rem, z_mean, speed;
  std::vector<double> alpha_full;  // the surface line over the whole container (fit_surface_span over 0..L)
  std::vector<double> aval_signal, aval_count;  // moving-grain kinetic energy (m g d) and number
  // The events recorded so far, in the order recorded (an avalanche start once confirmed, so it may
  // follow insertions of later time).
  const std::vector<Event>& events() const { return events_; }
  void record(const Event& e) { events_.push_back(e); }

  // Every piece of state, by name, for checkpoints.
  std::vector<std::pair<std::string, std::vector<double>*>> fields();
  void after_restore();

 private:
  void sample_profile(const Simulation& sim, const SurfaceFit& s);
  void write_profile_blocks(H5Writer& w) const;
  void sample_magnetic(const Simulation& sim, const SurfaceFit& s);
  void take_snapshot(const Simulation& sim);
  void detect_avalanche(const Simulation& sim, const SurfaceFit& s);
  void close_avalanche(const Grains& g, double t_stop, double alpha_after);

  DemConfig c_;
  Observer3d o3_;  // sampled and written only in 3D
  std::size_t nd_, nh_;
  double avg_start_ = std::numeric_limits<double>::quiet_NaN();
  // per-sample bin means, as (bin, value) pairs, so they serialise as flat vectors; pd_n_: the pairs
  // each depth-profile sample added (the sample boundaries the time blocks need)
  std::vector<double> pd_bin_, pd_speed_, pd_vx_, pd_n_, ph_bin_, ph_speed_, ph_vx_, pm_bin_, pm_total_, pm_net_;
  std::vector<Event> events_;
  AvalancheState aval_;
  // Their serialised forms (fields(), after_restore()): per event its time, kind and four numbers
  // (docs/hdf5-schema.md, /events/data); the avalanche state as eight numbers.
  std::vector<double> ev_t_, ev_kind_, ev_data_, aval_store_;
  // the grains of the slope at the avalanche start: id, position, mass
  std::vector<double> start_id_, start_x_, start_y_, start_m_;
  // ids of inserted grains that have not yet been at rest once (excluded from the signal)
  std::vector<double> fresh_ids_;
  std::vector<double> scalars_;  // avg_start (serialised)
  // snapshots so far: each one's time and grain count (the files hold the grains)
  std::vector<double> sn_t_, sn_n_;
  std::shared_ptr<const SnapshotWriter> snap_;
};

}  // namespace magpile::dem
