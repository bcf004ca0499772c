#include "particles/observables.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <nlohmann/json.hpp>

#include <sstream>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/output_file.hpp"
#include "core/params.hpp"
#include "particles/dipole_kernel.hpp"

namespace magpile::dem {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// An event as its stored row: time, kind, four numbers (docs/hdf5-schema.md, /events/data).
void pack(const Event& e, std::vector<double>& t, std::vector<double>& kind, std::vector<double>& data) {
  t.push_back(event_time(e));
  kind.push_back(double(e.index()));
  if (const auto* i = std::get_if<InsertEvent>(&e)) data.insert(data.end(), {double(i->id), i->x, i->y, i->d});
  if (const auto* a = std::get_if<AvalancheStart>(&e))
    data.insert(data.end(), {a->alpha_before_deg, a->peak_signal, a->moving_grains, kNaN});
  if (const auto* s = std::get_if<AvalancheStop>(&e))
    data.insert(data.end(), {s->alpha_before_deg, s->alpha_after_deg, s->depth_d, s->mass_kg});
}

Event unpack(double t, int kind, const double* d) {
  switch (kind) {
    case kInsert: return InsertEvent{t, std::int64_t(d[0]), d[1], d[2], d[3], 0.0};
    case kAvalancheStart: return AvalancheStart{t, d[0], d[1], d[2]};
    case kAvalancheStop: return AvalancheStop{t, d[0], d[1], d[2], d[3]};
  }
  throw RunError("checkpoint: unknown event kind " + std::to_string(kind));
}
}  // namespace

double event_time(const Event& e) {
  return std::visit([](const auto& v) { return v.time; }, e);
}

const char* event_name(int kind) {
  switch (kind) {
    case kInsert: return "insert";
    case kAvalancheStart: return "avalanche_start";
    case kAvalancheStop: return "avalanche_stop";
  }
  return "unknown";
}

SurfaceFit fit_surface(const std::vector<double>& x, const std::vector<double>& y, const DemConfig& c) {
  return fit_surface_span(x, y, c, c.observe.skip_left * c.d_mean, c.length - c.observe.skip_right * c.d_mean);
}

SurfaceFit fit_surface_span(const std::vector<double>& x, const std::vector<double>& y, const DemConfig& c, double x0,
                            double x1) {
  SurfaceFit s;
  const double d = c.d_mean, w = c.observe.bin_width * d;
  const std::size_t nb = std::size_t(std::max(0.0, std::floor((x1 - x0) / w)));
  std::vector<long> best(nb, -1);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] < x0 || x[i] >= x0 + double(nb) * w) continue;
    const std::size_t b = std::min(nb - 1, std::size_t((x[i] - x0) / w));
    if (best[b] < 0 || y[i] > y[std::size_t(best[b])]) best[b] = long(i);
  }
  for (std::size_t b = 0; b < nb; ++b)
    if (best[b] >= 0 && y[std::size_t(best[b])] >= c.observe.min_height * d) {
      s.xs.push_back(x[std::size_t(best[b])]);
      s.ys.push_back(y[std::size_t(best[b])]);
    }
  if (s.xs.size() < 3) return s;
  s.line = fit_line(s.xs, s.ys);
  s.alpha_deg = -std::atan(s.line.b) * 180.0 / std::numbers::pi;
  // Roughness as Fig 4.3's caption defines it: the rms perpendicular distance of the surface grains from
  // the line, in d. (Slip: §4.2.3's text calls it the "mean distance"; the caption, "root mean square
  // deviation", is the one used here.)
  s.roughness_d = s.line.rms_perp / d;
  return s;
}

Observer::Observer(const DemConfig& c)
    : c_(c), o3_(c), nd_(std::size_t(std::ceil(c.observe.max_depth / c.observe.depth_bin))), nh_(std::size_t(c.observe.height_bins)) {}

std::vector<std::pair<std::string, std::vector<double>*>> Observer::fields() {
  scalars_ = {avg_start_};
  ev_t_.clear(); ev_kind_.clear(); ev_data_.clear();
  for (const Event& e : events_) pack(e, ev_t_, ev_kind_, ev_data_);
  aval_store_ = {double(aval_.phase), aval_.t_start, aval_.alpha_before_deg, aval_.line_a, aval_.line_b,
                 aval_.t_crossing, aval_.peak_signal, 0.0};
  std::vector<std::pair<std::string, std::vector<double>*>> f{
          {"t", &t}, {"alpha", &alpha}, {"alpha_full", &alpha_full}, {"rough", &rough}, {"ke", &ke}, {"n_grains", &n_grains}, {"n_ins", &n_ins},
          {"n_rem", &n_rem}, {"z_mean", &z_mean}, {"speed", &speed}, {"aval_signal", &aval_signal}, {"aval_count", &aval_count}, {"ev_t", &ev_t_}, {"ev_kind", &ev_kind_},
          {"ev_data", &ev_data_}, {"pd_bin", &pd_bin_}, {"pd_speed", &pd_speed_}, {"pd_vx", &pd_vx_}, {"pd_n", &pd_n_},
          {"ph_bin", &ph_bin_}, {"ph_speed", &ph_speed_}, {"ph_vx", &ph_vx_}, {"pm_bin", &pm_bin_},
          {"pm_total", &pm_total_}, {"pm_net", &pm_net_}, {"aval", &aval_store_}, {"fresh_ids", &fresh_ids_},
          {"start_id", &start_id_}, {"start_x", &start_x_}, {"start_y", &start_y_}, {"start_m", &start_m_},
          {"scalars", &scalars_}, {"sn_t", &sn_t_}, {"sn_n", &sn_n_}};
  if (c_.dim == 3)
    for (auto& [name, v] : o3_.fields()) f.emplace_back("o3_" + name, v);
  return f;
}

void Observer::after_restore() {
  avg_start_ = scalars_.empty() ? kNaN : scalars_[0];
  events_.clear();
  if (ev_data_.size() != 4 * ev_t_.size() || ev_kind_.size() != ev_t_.size())
    throw RunError("checkpoint: the event table's columns have different lengths");
  for (std::size_t k = 0; k < ev_t_.size(); ++k) events_.push_back(unpack(ev_t_[k], int(ev_kind_[k]), &ev_data_[4 * k]));
  alpha_full.resize(t.size(), kNaN);  // a checkpoint written before the series existed
  aval_store_.resize(8, 0.0);
  const auto& a = aval_store_;
  aval_ = {AvalancheState::Phase(int(a[0])), a[1], a[2], a[3], a[4], a[5], a[6]};
  if (pd_n_.empty() && !pd_bin_.empty()) {
    // A checkpoint without the sample boundaries: within a sample the bins rise, so a bin not above
    // its predecessor starts the next sample (exact unless a sample's first bin lies below the
    // previous sample's last one, which the surface bin 0, occupied in practice, prevents).
    double pairs = 1;
    for (std::size_t k = 1; k < pd_bin_.size(); ++k) {
      if (pd_bin_[k] <= pd_bin_[k - 1]) { pd_n_.push_back(pairs); pairs = 0; }
      ++pairs;
    }
    pd_n_.push_back(pairs);
  }
}

void Observer::sample(Simulation& sim) {
  const Grains& g = sim.grains();
  const double now = sim.time();
  for (const auto& e : sim.take_insert_events()) {
    events_.push_back(e);
    fresh_ids_.push_back(double(e.id));
  }
  const SurfaceFit s = fit_surface(g.x, g.y, c_);
  double v_sum = 0, z_sum = 0;
  std::size_t mobile = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.fixed[i]) continue;
    ++mobile;
    v_sum += std::hypot(g.vx[i], g.vy[i]);
    z_sum += g.contacts[i];
  }
  const double mean_speed = mobile ? v_sum / double(mobile) : 0.0;
  t.push_back(now);
  alpha.push_back(s.alpha_deg);
  alpha_full.push_back(fit_surface_span(g.x, g.y, c_, 0.0, c_.length).alpha_deg);
  rough.push_back(s.roughness_d);
  ke.push_back(sim.kinetic_energy());
  n_grains.push_back(double(g.size()));
  n_ins.push_back(double(sim.inserted()));
  n_rem.push_back(double(sim.removed()));
  z_mean.push_back(mobile ? z_sum / double(mobile) : 0.0);
  speed.push_back(mean_speed);
  detect_avalanche(sim, s);
  if (c_.observe.snapshot_every > 0 && sim.steps() % c_.observe.snapshot_every == 0) take_snapshot(sim);
  if (!averaging() && now >= c_.observe.average_from && (!c_.observe.wait_for_outflow || sim.removed() > 0)) avg_start_ = now;
  if (averaging() && std::isfinite(s.alpha_deg) && sim.steps() % c_.observe.profile_every == 0) {
    sample_profile(sim, s);
    if (c_.R > 0) sample_magnetic(sim, s);
    if (sim.three_d()) {
      o3_.sample_walls(sim);
      o3_.sample_profiles(sim, s.line.a, s.line.b);
    }
  }
}

void Observer::detect_avalanche(const Simulation& sim, const SurfaceFit& s) {
  const Grains& g = sim.grains();
  const double now = sim.time();
  const double vmove = c_.observe.avalanche.moving * std::sqrt(c_.g * c_.d_mean);
  const double escale = c_.mass_of(c_.d_mean) * c_.g * c_.d_mean;
  // The slope the alpha fit sees: the insertion zone (impacts) and the rim at the open edge
  // (grains tipping over it into free fall) are not avalanches of the slope.
  const double x_lo = c_.observe.skip_left * c_.d_mean, x_hi = c_.length - c_.observe.skip_right * c_.d_mean;
  // A grain just inserted falls and then usually rolls down the slope on its own: that is the
  // feeding of §4.2.7, not an avalanche. It joins the signal once it has been at rest once.
  std::vector<std::uint8_t> fresh(g.size(), 0);
  std::vector<double> still_fresh;
  for (double id : fresh_ids_) {
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (double(g.id[i]) != id) continue;
      const bool rests = g.contacts[i] > 0 && std::hypot(g.vx[i], g.vy[i]) <= vmove;
      if (!rests) { fresh[i] = 1; still_fresh.push_back(id); }
      break;
    }  // a grain no longer present has left at the open edge
  }
  fresh_ids_ = std::move(still_fresh);
  // The moving layer: fast grains in contact with the pile, on the fitted part of the slope.
  std::vector<std::size_t> moving;
  double sig = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.fixed[i] || fresh[i] || g.contacts[i] == 0 || g.x[i] < x_lo || g.x[i] > x_hi) continue;
    const double v2 = g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i];
    if (v2 <= vmove * vmove) continue;
    moving.push_back(i);
    sig += 0.5 * g.mass[i] * v2 / escale;
  }
  aval_signal.push_back(sig);
  aval_count.push_back(double(moving.size()));

  using P = AvalancheState::Phase;
  if (aval_.phase == P::Quiet) {
    if (!(sig > c_.observe.avalanche.on)) return;
    // alpha before: the surface of the previous sample, before this motion reshaped it
    const double before = alpha.size() >= 2 && std::isfinite(alpha[alpha.size() - 2]) ? alpha[alpha.size() - 2] : s.alpha_deg;
    aval_ = {P::Starting, now, before, s.line.a, s.line.b, 0, sig};
    // Depth and mass come from displacements between start and stop, not from speeds: in a fed
    // pile most grains exceed avalanche_moving at some sample (creep, rattling after impacts),
    // and a speed criterion counted most of the pile as "moved" in every avalanche.
    start_id_.clear(); start_x_.clear(); start_y_.clear(); start_m_.clear();
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (g.fixed[i] || fresh[i] || g.x[i] < x_lo || g.x[i] > x_hi) continue;
      start_id_.push_back(double(g.id[i]));
      start_x_.push_back(g.x[i]);
      start_y_.push_back(g.y[i]);
      start_m_.push_back(g.mass[i]);
    }
  }
  aval_.peak_signal = std::max(aval_.peak_signal, sig);
  if (aval_.phase == P::Starting) {
    if (sig < c_.observe.avalanche.off) {  // a blip shorter than the minimum duration
      aval_ = {};
      return;
    }
    if (now - aval_.t_start < c_.observe.avalanche.min_duration) return;
    // Recorded at its start time once confirmed, so it may follow insertions of later time.
    events_.push_back(AvalancheStart{aval_.t_start, aval_.alpha_before_deg, aval_.peak_signal, double(moving.size())});
    aval_.phase = P::Moving;
  }
  if (aval_.phase == P::Moving) {
    if (!(sig < c_.observe.avalanche.off)) return;
    aval_.phase = P::Stopping;
    aval_.t_crossing = now;
  }
  if (aval_.phase == P::Stopping) {
    if (!(sig < c_.observe.avalanche.off)) {
      aval_.phase = P::Moving;
      return;
    }
    // alpha after: the surface once it has stayed quiet for the minimum duration
    if (now - aval_.t_crossing >= c_.observe.avalanche.min_duration) close_avalanche(g, aval_.t_crossing, s.alpha_deg);
  }
}

void Observer::close_avalanche(const Grains& g, double t_stop, double alpha_after) {
  // Moved: displaced by more than avalanche_displacement d since the start, or gone through the
  // open edge. Depth: the deepest such grain's starting depth below the surface line at the start.
  std::int64_t max_id = 0;
  for (std::size_t i = 0; i < g.size(); ++i) max_id = std::max(max_id, g.id[i]);
  std::vector<long> where(std::size_t(max_id) + 1, -1);
  for (std::size_t i = 0; i < g.size(); ++i) where[std::size_t(g.id[i])] = long(i);
  const double thr = c_.observe.avalanche.displacement * c_.d_mean, la = aval_.line_a, lb = aval_.line_b;
  double depth = 0, mass = 0;
  for (std::size_t k = 0; k < start_id_.size(); ++k) {
    const auto id = std::size_t(start_id_[k]);
    const long i = id < where.size() ? where[id] : -1;
    if (i >= 0 && std::hypot(g.x[std::size_t(i)] - start_x_[k], g.y[std::size_t(i)] - start_y_[k]) <= thr) continue;
    mass += start_m_[k];
    if (std::isfinite(la)) depth = std::max(depth, (la + lb * start_x_[k] - start_y_[k]) / c_.d_mean);
  }
  events_.push_back(AvalancheStop{t_stop, aval_.alpha_before_deg, alpha_after, depth, mass});
  aval_ = {};
  start_id_.clear(); start_x_.clear(); start_y_.clear(); start_m_.clear();
}

// The averaging window as contiguous blocks of equal numbers of depth-profile samples: per block and
// depth bin the mean speed and v_x and the samples behind them (slipmodel/decay_bootstrap.hpp).
void Observer::write_profile_blocks(H5Writer& w) const {
  const std::size_t ns = pd_n_.size();
  if (ns == 0) return;
  const std::size_t nb = std::min<std::size_t>(ns, std::size_t(c_.observe.profile_blocks));
  std::vector<double> sp(nb * nd_, 0), vx(nb * nd_, 0), n(nb * nd_, 0);
  std::size_t k = 0;
  for (std::size_t s = 0; s < ns; ++s) {
    const std::size_t b = s * nb / ns;
    for (std::size_t e = k + std::size_t(pd_n_[s]); k < e && k < pd_bin_.size(); ++k) {
      const std::size_t i = b * nd_ + std::size_t(pd_bin_[k]);
      sp[i] += pd_speed_[k];
      vx[i] += pd_vx_[k];
      n[i] += 1;
    }
  }
  for (std::size_t i = 0; i < sp.size(); ++i) {
    sp[i] = n[i] > 0 ? sp[i] / n[i] : kNaN;
    vx[i] = n[i] > 0 ? vx[i] / n[i] : kNaN;
  }
  w.group("/profile/blocks");
  w.dataset("/profile/blocks/speed", sp, {nb, nd_}, "m s^-1", "mean speed per time block (rows) and depth bin (columns of /profile/depth)");
  w.dataset("/profile/blocks/vx", vx, {nb, nd_}, "m s^-1", "mean horizontal velocity per time block and depth bin");
  w.dataset("/profile/blocks/samples", n, {nb, nd_}, "1", "profile samples behind each block's bin mean");
  w.attr("/profile/blocks", "blocks", std::int64_t(nb));
  w.attr("/profile/blocks", "samples", std::int64_t(ns));
  w.attr("/profile/blocks", "method", "the averaging window's profile samples in order, split into contiguous blocks of equal sample counts");
}

void Observer::sample_profile(const Simulation& sim, const SurfaceFit& s) {
  const Grains& g = sim.grains();
  const double xc = c_.observe.profile_x * c_.length, hw = c_.observe.profile_halfwidth * c_.d_mean;
  const double ys = s.line.a + s.line.b * xc;
  if (!(ys > 0)) return;
  std::vector<double> ds(nd_, 0), dv(nd_, 0), dn(nd_, 0), hs(nh_, 0), hv(nh_, 0), hn(nh_, 0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.fixed[i] || std::fabs(g.x[i] - xc) > hw) continue;
    const double sp = std::hypot(g.vx[i], g.vy[i]);
    const double depth = std::max(0.0, (ys - g.y[i]) / c_.d_mean);
    const auto bd = std::size_t(depth / c_.observe.depth_bin);
    if (bd < nd_) { ds[bd] += sp; dv[bd] += g.vx[i]; dn[bd] += 1; }
    const auto bh = std::min(nh_ - 1, std::size_t(std::max(0.0, g.y[i] / ys) * double(nh_)));
    hs[bh] += sp; hv[bh] += g.vx[i]; hn[bh] += 1;
  }
  double pairs = 0;
  for (std::size_t b = 0; b < nd_; ++b)
    if (dn[b] > 0) { pd_bin_.push_back(double(b)); pd_speed_.push_back(ds[b] / dn[b]); pd_vx_.push_back(dv[b] / dn[b]); ++pairs; }
  pd_n_.push_back(pairs);
  for (std::size_t b = 0; b < nh_; ++b)
    if (hn[b] > 0) { ph_bin_.push_back(double(b)); ph_speed_.push_back(hs[b] / hn[b]); ph_vx_.push_back(hv[b] / hn[b]); }
}

void Observer::sample_magnetic(const Simulation& sim, const SurfaceFit& s) {
  const Grains& g = sim.grains();
  const double xc = c_.observe.profile_x * c_.length, hw = c_.observe.profile_halfwidth * c_.d_mean;
  const double ys = s.line.a + s.line.b * xc;
  if (!(ys > 0) || !(c_.Fv > 0)) return;
  const double kc = dipole::prefactor(1.0, 1.0), rc2 = c_.cutoff * c_.cutoff;
  const Vec3 b = c_.field_dir;
  std::vector<double> st(nh_, 0), sn(nh_, 0), nt(nh_, 0), nn(nh_, 0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (std::fabs(g.x[i] - xc) > hw) continue;
    double ft = 0;
    for (std::size_t j = 0; j < g.size(); ++j) {
      const double dx = g.x[j] - g.x[i], dy = g.y[j] - g.y[i], dz = g.z[j] - g.z[i];  // dz = 0 in 2D
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (j == i || r2 >= rc2) continue;
      ft += dipole::radial_force(dx, dy, dz, b.x, b.y, b.z, kc * g.moment[i] * g.moment[j]);
    }
    ft /= c_.Fv;
    const auto bh = std::min(nh_ - 1, std::size_t(std::max(0.0, g.y[i] / ys) * double(nh_)));
    st[bh] += ft; nt[bh] += 1;
    if (g.contacts[i] > 0) { sn[bh] += ft / g.contacts[i]; nn[bh] += 1; }
  }
  for (std::size_t k = 0; k < nh_; ++k)
    if (nt[k] > 0) {
      pm_bin_.push_back(double(k));
      pm_total_.push_back(st[k] / nt[k]);
      pm_net_.push_back(nn[k] > 0 ? sn[k] / nn[k] : kNaN);
    }
}

void Observer::take_snapshot(const Simulation& sim) {
  const Grains& g = sim.grains();
  const std::size_t n = g.size();
  // Per-grain F_total over the magnetic half list (each pair adds to both grains), F_net by contacts.
  std::vector<double> ft(n, 0.0);
  const HalfList ml = c_.R > 0 && c_.Fv > 0 ? sim.magnet_pair_list() : HalfList{};
  if (c_.R > 0 && c_.Fv > 0 && ml.start.size() == n + 1) {
    const double kc = dipole::prefactor(1.0, 1.0), rc2 = c_.cutoff * c_.cutoff;
    const Vec3 b = c_.field_dir;
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = ml.start[i]; k < ml.start[i + 1]; ++k) {
        const std::size_t j = ml.j[k];
        const double dx = g.x[j] - g.x[i], dy = g.y[j] - g.y[i], dz = g.z[j] - g.z[i];
        if (dx * dx + dy * dy + dz * dz >= rc2) continue;
        const double f = dipole::radial_force(dx, dy, dz, b.x, b.y, b.z, kc * g.moment[i] * g.moment[j]) / c_.Fv;
        ft[i] += f;
        ft[j] += f;
      }
  }
  std::vector<double> fnet(n);
  for (std::size_t i = 0; i < n; ++i) fnet[i] = g.contacts[i] > 0 && c_.R > 0 ? ft[i] / g.contacts[i] : kNaN;
  sn_t_.push_back(sim.time());
  sn_n_.push_back(double(n));
  if (snap_) snap_->write(sn_t_.size() - 1, sim.steps(), g, fnet, c_.length, c_.width, sn_t_, sn_n_);
}

void Observer::write_snapshots_as(const std::string& base, const Params& p) {
  snap_ = std::make_shared<SnapshotWriter>(base, p);
}

MeanSem Observer::alpha_average() const {
  std::vector<double> a;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (averaging() && t[k] >= avg_start_ && std::isfinite(alpha[k])) a.push_back(alpha[k]);
  return mean_sem(a);
}

nlohmann::json Observer::summary() const {
  const auto a = alpha_average();
  std::vector<double> r;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (averaging() && t[k] >= avg_start_ && std::isfinite(rough[k])) r.push_back(rough[k]);
  const auto rr = mean_sem(r);
  std::map<std::string, int> counts;
  for (const Event& e : events_) ++counts[event_name(int(e.index()))];
  nlohmann::json j{{"alpha_mean_deg", a.mean}, {"alpha_sem_deg", a.sem}, {"alpha_tau_samples", a.tau_int},
                   {"alpha_samples", a.n}, {"roughness_mean_d", rr.mean}, {"events", counts},
                   {"average_start_s", averaging() ? nlohmann::json(avg_start_) : nlohmann::json(nullptr)}};
  if (!alpha.empty()) j["alpha_last_deg"] = alpha.back();
  if (c_.dim == 3) j.update(o3_.summary());
  return j;
}

void Observer::write(H5Writer& w) const {
  w.dataset("/series/time", t, "s", "sample times");
  w.dataset("/series/alpha_deg", alpha, "deg", "angle of the surface line (NaN: fewer than 3 surface bins)");
  w.dataset("/series/alpha_full_deg", alpha_full, "deg",
            "angle of the surface line fitted over the whole container (every bin, the insertion zone and the foot "
            "included: the thesis's literal definition, §2.5.4); NaN before a checkpoint that lacked it");
  w.dataset("/series/roughness_d", rough, "d", "rms perpendicular distance of surface grains from the line");
  w.dataset("/series/kinetic_energy", ke, "J", "translational + rotational kinetic energy of mobile grains");
  w.dataset("/series/n_grains", n_grains, "1", "grains present (fixed included)");
  w.dataset("/series/n_inserted", n_ins, "1", "grains inserted so far");
  w.dataset("/series/n_removed", n_rem, "1", "grains removed at the open edge so far");
  w.dataset("/series/contacts_per_grain", z_mean, "1", "mean touching neighbours of mobile grains (walls included)");
  w.dataset("/series/mean_speed", speed, "m s^-1", "mean speed of mobile grains");
  w.dataset("/series/avalanche_signal", aval_signal, "m g d",
            "kinetic energy of the moving grains (faster than avalanche_moving, in contact, on the fitted slope, "
            "not freshly inserted), per m g d of a mean grain");
  w.dataset("/series/avalanche_grains", aval_count, "1", "grains counted in /series/avalanche_signal");

  const auto a = alpha_average();
  w.dataset("/repose/time", t, "s", "sample times");
  w.dataset("/repose/alpha_deg", alpha, "deg", "angle of repose alpha(t)");
  w.attr("/repose", "alpha_mean_deg", a.mean);
  w.attr("/repose", "alpha_sem_deg", a.sem);
  w.attr("/repose", "alpha_tau_samples", a.tau_int);
  w.attr("/repose", "alpha_samples", std::int64_t(a.n));
  w.attr("/repose", "average_start_s", averaging() ? avg_start_ : kNaN);
  w.attr("/repose", "sem_method", "sqrt(var 2 tau_int / n), tau_int with Sokal window 5 tau");

  std::vector<double> depth(nd_), hnorm(nh_);
  for (std::size_t b = 0; b < nd_; ++b) depth[b] = (double(b) + 0.5) * c_.observe.depth_bin;
  for (std::size_t b = 0; b < nh_; ++b) hnorm[b] = (double(b) + 0.5) / double(nh_);
  w.dataset("/profile/depth", depth, "d", "depth below the surface line at x = profile_x L (bin centres)");
  write_binned(w, "/profile/speed", pd_bin_, pd_speed_, nd_, "m s^-1", "time-averaged mean speed against depth", "/profile/samples", "samples in which the depth bin held grains");
  write_binned(w, "/profile/vx", pd_bin_, pd_vx_, nd_, "m s^-1", "time-averaged mean horizontal velocity against depth");
  w.dataset("/profile/height_norm", hnorm, "1", "normalised height (base 0, surface line 1), bin centres");
  write_binned(w, "/profile/speed_vs_height", ph_bin_, ph_speed_, nh_, "m s^-1", "time-averaged mean speed against normalised height");
  write_binned(w, "/profile/vx_vs_height", ph_bin_, ph_vx_, nh_, "m s^-1", "time-averaged mean horizontal velocity against normalised height");
  w.attr("/profile", "x_m", c_.observe.profile_x * c_.length);
  write_profile_blocks(w);
  w.attr("/profile", "halfwidth_m", c_.observe.profile_halfwidth * c_.d_mean);

  if (c_.R > 0) {
    w.dataset("/magnetic/height_norm", hnorm, "1", "normalised height, bin centres");
    write_binned(w, "/magnetic/F_total", pm_bin_, pm_total_, nh_, "F_v", "time-averaged sum of radial dipole forces F.r^ per grain (negative: attraction)");
    std::vector<double> bin_net, val_net;
    for (std::size_t k = 0; k < pm_net_.size(); ++k)
      if (std::isfinite(pm_net_[k])) { bin_net.push_back(pm_bin_[k]); val_net.push_back(pm_net_[k]); }
    write_binned(w, "/magnetic/F_net", bin_net, val_net, nh_, "F_v", "time-averaged F_total / touching neighbours per grain");
    w.attr("/magnetic", "F_v_N", c_.Fv);
  }

  if (c_.dim == 3) o3_.write(w);

  std::vector<double> ev_t, ev_kind, ev_data;
  for (const Event& e : events_) pack(e, ev_t, ev_kind, ev_data);
  std::vector<std::string> kinds;
  for (double k : ev_kind) kinds.emplace_back(event_name(int(k)));
  w.group("/events");
  w.dataset("/events/time", ev_t, "s", "event times");
  w.dataset_strings("/events/kind", kinds, "insert, avalanche_start, avalanche_stop");
  w.dataset("/events/data", ev_data, {ev_t.size(), 4}, "mixed",
            "insert: id, x (m), y (m), d (m); avalanche_start: alpha_before (deg), peak signal (m g d), moving grains, -; "
            "avalanche_stop: alpha_before (deg), alpha_after (deg), depth reached (d), mass moved (kg)");
  w.attr("/events", "columns", "see /events/data@description");
  // The columns the continuum solver's events use too (app/cmd_continuum.cpp), so both streams
  // read alike: alpha at the event, depth reached (m), duration since the avalanche start (s).
  const std::size_t ne = ev_t.size();
  std::vector<double> ea(ne, kNaN), ez(ne, kNaN), ed(ne, 0.0);
  double t_start = kNaN;
  for (std::size_t k = 0; k < ne; ++k) {
    const double* row = &ev_data[4 * k];
    if (int(ev_kind[k]) == kAvalancheStart) { ea[k] = row[0]; t_start = ev_t[k]; }
    if (int(ev_kind[k]) == kAvalancheStop) {
      ea[k] = row[1];
      ez[k] = row[2] * c_.d_mean;
      ed[k] = std::isfinite(t_start) ? ev_t[k] - t_start : kNaN;
    }
  }
  w.dataset("/events/alpha", ea, "deg", "slope angle at the event (after the avalanche at a stop; NaN for insertions)");
  w.dataset("/events/depth", ez, "m", "stop: starting depth below the surface line of the deepest grain the avalanche displaced (NaN otherwise)");
  w.dataset("/events/duration", ed, "s", "stop: time since the avalanche started (0 otherwise)");
}

}  // namespace magpile::dem
