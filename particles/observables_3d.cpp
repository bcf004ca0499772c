#include "particles/observables_3d.hpp"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/json_number.hpp"
#include "core/h5.hpp"
#include "particles/dipole_kernel.hpp"

namespace magpile::dem {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

MeanSem finite_mean_sem(const std::vector<double>& x) {
  std::vector<double> f;
  f.reserve(x.size());
  for (double v : x)
    if (std::isfinite(v)) f.push_back(v);
  return mean_sem(f);
}

}  // namespace

void per_bin(const std::vector<double>& bin, const std::vector<double>& val, std::size_t nb, std::vector<double>& mean,
             std::vector<double>& sem, std::vector<double>& count) {
  std::vector<std::vector<double>> s(nb);
  for (std::size_t k = 0; k < bin.size(); ++k) s[std::size_t(bin[k])].push_back(val[k]);
  mean.assign(nb, kNaN);
  sem.assign(nb, kNaN);
  count.assign(nb, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    const auto r = mean_sem(s[b]);
    mean[b] = r.mean;
    sem[b] = r.sem;
    count[b] = double(r.n);
  }
}

void write_binned(H5Writer& w, const std::string& path, const std::vector<double>& bin, const std::vector<double>& val,
                  std::size_t nb, const std::string& unit, const std::string& what, const std::string& samples,
                  const std::string& samples_what) {
  std::vector<double> m, e, n;
  per_bin(bin, val, nb, m, e, n);
  w.dataset(path, m, unit, what);
  w.dataset(path + "_sem", e, unit, "standard error of " + path + " (autocorrelation allowed for)");
  if (!samples.empty()) w.dataset(samples, n, "1", samples_what);
}

Observer3d::Observer3d(const DemConfig& c)
    : c_(c),
      x_lo_(c.observe.skip_left * c.d_mean),
      x_hi_(c.length - c.observe.skip_right * c.d_mean),
      nz_(std::size_t(std::max(1.0, std::ceil(c.width / (c.observe.width_bin * c.d_mean) - 1e-9)))),
      nzn_(std::size_t(std::max(1.0, std::round((c.width - c.d_mean) / (c.observe.width_bin * c.d_mean))))),
      nh_(std::size_t(c.observe.height_bins)) {}

std::size_t Observer3d::cells() const {
  return std::size_t(std::max(1.0, std::ceil(c_.length / (c_.observe.bin_width * c_.d_mean) - 1e-9)));
}

double Observer3d::transverse_limit(const Grains& g, std::size_t i) const {
  // F / F_v of induced dipoles m_k = M V_k: with F_v = 3 mu0 m_0^2 / (2 pi d^4) the prefactor
  // K = 3 mu0 m_i m_j / (4 pi) becomes d^4 (d_i d_j / d^2)^3 / 2, whatever M is.
  const double d = c_.d_mean, rc2 = c_.cutoff * c_.cutoff, di = 2.0 * g.radius[i] / d;
  const Vec3 b = c_.field_dir;
  double fz = 0;
  for (std::size_t j = 0; j < g.size(); ++j) {
    const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], dz = g.z[i] - g.z[j];
    if (j == i || dx * dx + dy * dy + dz * dz >= rc2) continue;
    const double dj = 2.0 * g.radius[j] / d, s = di * dj;
    // (dx, dy, dz) = x_i - x_j: pair_force then gives the force on i from j.
    fz += dipole::pair_force(dx, dy, dz, b.x, b.y, b.z, 0.5 * d * d * d * d * s * s * s).z;
  }
  return fz;
}

WallSample Observer3d::wall_sample(Simulation& sim) const {
  WallSample s;
  const bool mag = c_.R > 0 && c_.Fv > 0;
  std::vector<double> fx, fy, fz;
  if (mag) sim.magnetic_forces(fx, fy, fz);
  const Grains& g = sim.grains();
  const double W = c_.width, layer = c_.observe.wall_layer * c_.d_mean;
  const double mg = c_.mass_of(c_.d_mean) * c_.g, inv_mg = mg > 0 ? 1.0 / mg : kNaN;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.fixed[i]) continue;
    if (const int side = wall_side(g.z[i], W, layer)) {
      s.layer.push_back(i);
      s.fa_Fv.push_back(mag ? side * fz[i] / c_.Fv : side * transverse_limit(g, i));
      s.fa_mg.push_back(mag ? side * fz[i] * inv_mg : 0.0);
    }
    // Touching: the overlap the engine's wall contact uses (force_field_contacts.cpp, walls_3d).
    if (g.z[i] < g.radius[i] || g.z[i] > W - g.radius[i]) {
      s.touch.push_back(i);
      s.fw_mg.push_back(g.f_wall[i] * inv_mg);
    }
  }
  return s;
}

WallSample Observer3d::sample_walls(Simulation& sim) {
  WallSample s = wall_sample(sim);
  const Grains& g = sim.grains();
  const std::size_t nc = cells();
  const double cw = c_.observe.bin_width * c_.d_mean;
  auto cell_of = [&](std::size_t i) { return std::min(nc - 1, std::size_t(std::max(0.0, g.x[i] / cw))); };
  std::vector<double> ca(nc, 0), cna(nc, 0), cw_sum(nc, 0), cnw(nc, 0);
  double sa = 0, sam = 0, na = 0, sf = 0, nf = 0, sb = 0, nb = 0;
  for (std::size_t k = 0; k < s.layer.size(); ++k) {
    const std::size_t i = s.layer[k], c = cell_of(i);
    ca[c] += s.fa_Fv[k];
    cna[c] += 1;
    if (!in_bulk(g.x[i])) continue;
    sa += s.fa_Fv[k];
    sam += s.fa_mg[k];
    na += 1;
    if (g.z[i] <= 0.5 * c_.width) { sf += s.fa_Fv[k]; nf += 1; }
    else { sb += s.fa_Fv[k]; nb += 1; }
  }
  double sw = 0, nw = 0;
  for (std::size_t k = 0; k < s.touch.size(); ++k) {
    const std::size_t i = s.touch[k], c = cell_of(i);
    cw_sum[c] += s.fw_mg[k];
    cnw[c] += 1;
    if (!in_bulk(g.x[i])) continue;
    sw += s.fw_mg[k];
    nw += 1;
  }
  t_.push_back(sim.time());
  fa_.push_back(na > 0 ? sa / na : kNaN);
  fa_mg_.push_back(na > 0 ? sam / na : kNaN);
  fw_mg_.push_back(nw > 0 ? sw / nw : kNaN);
  fa_front_.push_back(nf > 0 ? sf / nf : kNaN);
  fa_back_.push_back(nb > 0 ? sb / nb : kNaN);
  n_layer_.push_back(na);
  n_touch_.push_back(nw);
  for (std::size_t c = 0; c < nc; ++c) {
    if (cna[c] > 0) { ca_bin_.push_back(double(c)); ca_val_.push_back(ca[c] / cna[c]); }
    if (cnw[c] > 0) { cw_bin_.push_back(double(c)); cw_val_.push_back(cw_sum[c] / cnw[c]); }
  }
  return s;
}

void Observer3d::sample_profiles(const Simulation& sim, double line_a, double line_b) {
  const Grains& g = sim.grains();
  const double d = c_.d_mean, W = c_.width, xc = c_.observe.profile_x * c_.length, hw = c_.observe.profile_halfwidth * d;
  const double ys = line_a + line_b * xc, h = c_.observe.layer_thickness * d;
  if (!(ys > 0)) return;
  // The surface layer's top is half a grain above the line through the surface grains' centres.
  const double s_hi = ys + 0.5 * d, s_lo = s_hi - h, b_lo = 0.5 * ys - 0.5 * h, b_hi = b_lo + h;
  const double dzb = c_.observe.width_bin * d;
  std::vector<double> vs(nz_, 0), vb(nz_, 0);
  std::vector<double> us(nzn_, 0), uns(nzn_, 0), ub(nzn_, 0), unb(nzn_, 0), uh(nh_, 0), uvx(nh_, 0), unh(nh_, 0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (std::fabs(g.x[i] - xc) > hw) continue;
    const bool surf = g.y[i] >= s_lo && g.y[i] < s_hi, bulk = g.y[i] >= b_lo && g.y[i] < b_hi;
    const double r = g.radius[i];
    if (surf || bulk) {
      const auto k0 = std::size_t(std::max(0.0, (g.z[i] - r) / dzb));
      for (std::size_t k = k0; k < nz_ && double(k) * dzb < g.z[i] + r; ++k) {
        const double v = sphere_slab_volume(g.z[i], r, double(k) * dzb, std::min(W, double(k + 1) * dzb));
        (surf ? vs : vb)[k] += v;
        if (surf && bulk) vb[k] += v;
      }
    }
    if (g.fixed[i]) continue;
    const double sp = std::sqrt(g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i]);
    const double span = W - 2.0 * r;
    const double zn = span > 0 ? std::clamp((g.z[i] - r) / span, 0.0, 1.0) : 0.5;
    const auto bz = std::min(nzn_ - 1, std::size_t(zn * double(nzn_)));
    if (surf) { us[bz] += sp; uns[bz] += 1; }
    if (bulk) { ub[bz] += sp; unb[bz] += 1; }
    if (std::fabs(g.z[i] - 0.5 * W) <= c_.observe.center_halfwidth * d) {
      const auto bh = std::min(nh_ - 1, std::size_t(std::max(0.0, g.y[i] / ys) * double(nh_)));
      uh[bh] += sp; uvx[bh] += g.vx[i]; unh[bh] += 1;
    }
  }
  for (std::size_t k = 0; k < nz_; ++k) {
    const double vol = 2.0 * hw * h * (std::min(W, double(k + 1) * dzb) - double(k) * dzb);
    vs_bin_.push_back(double(k)); vs_val_.push_back(vs[k] / vol);
    vb_bin_.push_back(double(k)); vb_val_.push_back(vb[k] / vol);
  }
  for (std::size_t k = 0; k < nzn_; ++k) {
    if (uns[k] > 0) { us_bin_.push_back(double(k)); us_val_.push_back(us[k] / uns[k]); }
    if (unb[k] > 0) { ub_bin_.push_back(double(k)); ub_val_.push_back(ub[k] / unb[k]); }
  }
  for (std::size_t k = 0; k < nh_; ++k)
    if (unh[k] > 0) { uh_bin_.push_back(double(k)); uh_val_.push_back(uh[k] / unh[k]); uh_vx_.push_back(uvx[k] / unh[k]); }
}

WallForces Observer3d::wall_forces() const {
  WallForces w;
  w.fa_Fv = finite_mean_sem(fa_);
  w.fa_mg = finite_mean_sem(fa_mg_);
  w.fw_mg = finite_mean_sem(fw_mg_);
  std::vector<double> fw_Fv(t_.size(), kNaN), sum_mg(t_.size()), sum_Fv(t_.size(), kNaN);
  for (std::size_t k = 0; k < t_.size(); ++k) {
    sum_mg[k] = fa_mg_[k] + fw_mg_[k];
    if (c_.R > 0) { fw_Fv[k] = fw_mg_[k] / c_.R; sum_Fv[k] = fa_[k] + fw_Fv[k]; }  // F_v = R m g
  }
  w.fw_Fv = finite_mean_sem(fw_Fv);
  w.sum_mg = finite_mean_sem(sum_mg);
  w.sum_Fv = finite_mean_sem(sum_Fv);
  w.n_layer = mean_sem(n_layer_);
  w.n_touch = mean_sem(n_touch_);
  return w;
}

nlohmann::json Observer3d::summary() const {
  const WallForces w = wall_forces();
  nlohmann::json j;
  auto put = [&](const std::string& key, const MeanSem& m) {
    j[key] = json_number(m.mean);
    j[key + "_sem"] = json_number(m.sem);
  };
  put("F_a_Fv", w.fa_Fv);
  put("F_a_mg", w.fa_mg);
  put("F_w_mg", w.fw_mg);
  put("F_w_Fv", w.fw_Fv);
  put("F_sum_Fv", w.sum_Fv);
  put("F_sum_mg", w.sum_mg);
  j["F_a_Fv_method"] = c_.R > 0 ? "dipole force" : "R -> 0 limit at the same configuration";
  j["wall_samples"] = t_.size();
  j["wall_layer_grains"] = json_number(w.n_layer.mean);
  j["wall_touching_grains"] = json_number(w.n_touch.mean);
  std::vector<double> m, e, n;
  per_bin(vb_bin_, vb_val_, nz_, m, e, n);
  double s = 0;
  for (double v : m) s += v;
  j["volume_fraction_bulk_mean"] = vb_bin_.empty() ? nlohmann::json(nullptr) : nlohmann::json(s / double(nz_));
  return j;
}

void Observer3d::write(H5Writer& w) const {
  const WallForces f = wall_forces();
  w.dataset("/walls/series/time", t_, "s", "sample times of the wall forces");
  w.dataset("/walls/series/F_a", fa_, "F_v",
            "mean F_a of the near-wall grains in the bulk of the box (positive towards the bulk; R = 0: the R -> 0 limit)");
  w.dataset("/walls/series/F_a_mg", fa_mg_, "m g", "the same F_a per m g of a mean grain (0 at R = 0)");
  w.dataset("/walls/series/F_w_mg", fw_mg_, "m g", "mean normal force of a wall-touching grain on the front/back wall");
  w.dataset("/walls/series/F_a_front", fa_front_, "F_v", "F_a of the front-wall layer (z = 0)");
  w.dataset("/walls/series/F_a_back", fa_back_, "F_v", "F_a of the back-wall layer (z = W)");
  w.dataset("/walls/series/n_layer", n_layer_, "1", "grains in the near-wall layers (bulk of the box)");
  w.dataset("/walls/series/n_touch", n_touch_, "1", "grains touching the front or back wall (bulk of the box)");
  const std::size_t nc = cells();
  std::vector<double> xc(nc);
  for (std::size_t c = 0; c < nc; ++c) xc[c] = std::min(c_.length, (double(c) + 0.5) * c_.observe.bin_width * c_.d_mean);
  w.dataset("/walls/cell_x", xc, "m", "cell centres along x (cells of observables.bin_width)");
  write_binned(w, "/walls/F_a", ca_bin_, ca_val_, nc, "F_v", "time-averaged F_a per cell (near-wall grains, positive towards the bulk)", "/walls/F_a_samples", "samples in which the cell held near-wall grains");
  write_binned(w, "/walls/F_w_mg", cw_bin_, cw_val_, nc, "m g", "time-averaged F_w per wall-touching grain, per cell", "/walls/F_w_samples", "samples in which the cell held wall-touching grains");
  auto put = [&](const std::string& key, const MeanSem& s) {
    w.attr("/walls", key, s.mean);
    w.attr("/walls", key + "_sem", s.sem);
  };
  put("F_a_Fv", f.fa_Fv);
  put("F_a_mg", f.fa_mg);
  put("F_w_mg", f.fw_mg);
  put("F_w_Fv", f.fw_Fv);
  put("F_sum_Fv", f.sum_Fv);
  put("F_sum_mg", f.sum_mg);
  w.attr("/walls", "F_a_Fv_method", c_.R > 0 ? "dipole force" : "R -> 0 limit at the same configuration");
  w.attr("/walls", "layer_m", c_.observe.wall_layer * c_.d_mean);
  w.attr("/walls", "bulk_x_min_m", x_lo_);
  w.attr("/walls", "bulk_x_max_m", x_hi_);
  w.attr("/walls", "F_v_N", c_.Fv);
  w.attr("/walls", "mg_N", c_.mass_of(c_.d_mean) * c_.g);

  const double dzb = c_.observe.width_bin * c_.d_mean;
  std::vector<double> z(nz_), zn(nzn_), hn(nh_);
  for (std::size_t k = 0; k < nz_; ++k) z[k] = 0.5 * (double(k) * dzb + std::min(c_.width, double(k + 1) * dzb));
  for (std::size_t k = 0; k < nzn_; ++k) zn[k] = (double(k) + 0.5) / double(nzn_);
  for (std::size_t k = 0; k < nh_; ++k) hn[k] = (double(k) + 0.5) / double(nh_);
  w.dataset("/profile3d/z", z, "m", "centres of the z bins (front wall z = 0)");
  write_binned(w, "/profile3d/volume_fraction_surface", vs_bin_, vs_val_, nz_, "1", "time-averaged volume fraction across the width, surface layer");
  write_binned(w, "/profile3d/volume_fraction_bulk", vb_bin_, vb_val_, nz_, "1", "time-averaged volume fraction across the width, bulk layer");
  w.dataset("/profile3d/z_norm", zn, "1", "normalised transverse position (0 touching the front wall, 1 the back wall)");
  write_binned(w, "/profile3d/speed_vs_z_surface", us_bin_, us_val_, nzn_, "m s^-1", "time-averaged speed against z_norm, surface layer");
  write_binned(w, "/profile3d/speed_vs_z_bulk", ub_bin_, ub_val_, nzn_, "m s^-1", "time-averaged speed against z_norm, bulk layer");
  w.dataset("/profile3d/height_norm", hn, "1", "normalised height (base 0, surface line 1), bin centres");
  write_binned(w, "/profile3d/speed_vs_height", uh_bin_, uh_val_, nh_, "m s^-1", "time-averaged speed against normalised height, central strip");
  write_binned(w, "/profile3d/vx_vs_height", uh_bin_, uh_vx_, nh_, "m s^-1", "time-averaged horizontal velocity against normalised height, central strip");
  w.attr("/profile3d", "x_m", c_.observe.profile_x * c_.length);
  w.attr("/profile3d", "halfwidth_m", c_.observe.profile_halfwidth * c_.d_mean);
  w.attr("/profile3d", "layer_thickness_m", c_.observe.layer_thickness * c_.d_mean);
  w.attr("/profile3d", "center_halfwidth_m", c_.observe.center_halfwidth * c_.d_mean);
  w.attr("/profile3d", "samples", std::int64_t(vs_bin_.size() / nz_));
}

std::vector<std::pair<std::string, std::vector<double>*>> Observer3d::fields() {
  return {{"t", &t_}, {"fa", &fa_}, {"fa_mg", &fa_mg_}, {"fw_mg", &fw_mg_}, {"fa_front", &fa_front_},
          {"fa_back", &fa_back_}, {"n_layer", &n_layer_}, {"n_touch", &n_touch_}, {"ca_bin", &ca_bin_},
          {"ca_val", &ca_val_}, {"cw_bin", &cw_bin_}, {"cw_val", &cw_val_}, {"vs_bin", &vs_bin_},
          {"vs_val", &vs_val_}, {"vb_bin", &vb_bin_}, {"vb_val", &vb_val_}, {"us_bin", &us_bin_},
          {"us_val", &us_val_}, {"ub_bin", &ub_bin_}, {"ub_val", &ub_val_}, {"uh_bin", &uh_bin_},
          {"uh_val", &uh_val_}, {"uh_vx", &uh_vx_}};
}

}  // namespace magpile::dem
