#include "coupling/fed_avalanches.hpp"

#include <cmath>
#include <cstdio>
#include <utility>
#include <numbers>
#include <sstream>

#include "core/json_number.hpp"
#include "continuum/feeding.hpp"
#include "continuum/petsc_session.hpp"
#include "continuum/procedures.hpp"
#include "core/errors.hpp"
#include "slipmodel/ensemble.hpp"

namespace magpile::coupling {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct FedRow {
  FedPilePoint dem;
  double feed_rate = 0, foot = 0;  // m/s of column height; m
  double dem_share = NAN;
  FedColumnRun column;
  std::string rate_verdict, drop_verdict;
  double critical_feed = NAN;      // m/s; R = 0 rows only (NaN: not sought, or sticks at every feed tried)
};

constexpr double kLongestRun = 300;  // s: the longest column run of the critical feed's search

double tan_deg(double a) { return std::tan(a * kDeg); }

// The foot of the surface plane at the open edge: the plane through (L/4, H) at alpha_r.
double foot_height(const FedPilePoint& p) { return std::max(0.0, p.height - 0.75 * p.length * tan_deg(p.alpha_r_deg)); }

// The fed, held column of one point, with the group's R = 0 calibration and feed `feed` [m/s], fed for t_end.
std::vector<continuum::Cycle> column_cycles(const FedPilePoint& p, double feed, double mu_s, double mu_start, const Params& base,
                                            const FedOptions& o, double t_end, double* alpha_end_deg = nullptr) {
  Params q = base;
  auto set = [&](const char* k, const ParamValue& v) { q.set_value(k, v, "fed avalanche comparison"); };
  set("container.length", p.length);
  set("grain.diameter", p.d);
  set("grain.density", p.rho);
  set("magnet.R", p.R);
  set("friction.mu", mu_start);
  set("continuum.fluidity.mu_s", mu_s);
  set("continuum.alpha", p.alpha_r_deg);
  set("continuum.height", p.height);
  set("continuum.foot_height", foot_height(p));
  set("continuum.phi", p.phi);
  if (p.R > 0) set("continuum.kappa", p.kappa);
  set("continuum.feed_rate", feed);
  set("continuum.static_hold", true);
  set("continuum.t_end", t_end);
  set("continuum.cells", static_cast<long long>(o.cells));
  set("continuum.integrator", std::string("cvode"));
  set("continuum.outputs", 1LL);
  const auto run = continuum::run_flow(q, false);
  if (alpha_end_deg && !run.res.alpha.empty()) *alpha_end_deg = run.res.alpha.back() / kDeg;
  return continuum::stick_slip_cycles(run.res.events);
}

FedColumnRun run_column(const FedPilePoint& p, double feed, double mu_s, double mu_start, const Params& base, const FedOptions& o) {
  FedColumnRun c;
  double drop = 0, dur = 0, dh = 0;
  for (const auto& cy : column_cycles(p, feed, mu_s, mu_start, base, o, o.t_end, &c.alpha_end_deg)) {
    if (cy.t_fail < o.t_skip) continue;
    ++c.cycles;
    drop += cy.alpha_m - cy.alpha_r;
    dur += cy.duration;
    dh += cy.height_m - cy.height_r;
  }
  const double window = o.t_end - o.t_skip;
  c.rate_hz = c.cycles / window;
  if (c.cycles > 0) {
    c.drop_deg = drop / c.cycles;
    c.duration_s = dur / c.cycles;
    c.share = (dh / window) / feed;  // the height the cycles shed per second over the height fed per second
  }
  return c;
}

// Whether the column sticks and slips at `feed`: it arrests again after its second failure. A slow feed takes
// long to reload the height the first avalanche shed, so the run is made long enough for a second cycle.
// (R = 0 only: the first failure at tan alpha* = mu_start, H* = h_f + lever tan alpha*, reached at (H* - H0) / feed.)
bool sticks(const FedPilePoint& p, double feed, double mu_s, double mu_start, const Params& base, const FedOptions& o) {
  const auto g = continuum::feed_geometry(p.height, p.alpha_r_deg * kDeg, p.length, foot_height(p));
  const double first_failure = std::max(0.0, (g.foot + g.lever * mu_start - p.height) / feed);
  const double t_end = std::min(std::max(o.t_end, first_failure + o.t_end), kLongestRun);
  auto cycles = column_cycles(p, feed, mu_s, mu_start, base, o, t_end);
  if (cycles.size() != 1) return cycles.size() >= 2;
  const auto& c = cycles.front();
  const double needed = c.t_arrest + 1.5 * (c.height_m - c.height_r) / feed + 2 * c.duration;
  if (needed <= t_end) return false;  // reloaded in time, failed again and flows on
  return column_cycles(p, feed, mu_s, mu_start, base, o, std::min(needed, kLongestRun)).size() >= 2;
}

double critical_feed(const FedPilePoint& p, double feed, double mu_s, double mu_start, const Params& base, const FedOptions& o) {
  if (sticks(p, feed, mu_s, mu_start, base, o)) return NAN;  // sticks at the DEM's feed already
  double lo = std::log(feed / 64), hi = std::log(feed);
  if (!sticks(p, std::exp(lo), mu_s, mu_start, base, o)) return NAN;  // flows at every feed tried
  for (int k = 0; k < o.bisections; ++k) {
    const double mid = 0.5 * (lo + hi);
    (sticks(p, std::exp(mid), mu_s, mu_start, base, o) ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

std::string verdict_of(const FedColumnRun& c, double col, const Measured& dem, double tol) {
  if (!std::isfinite(dem.value)) return "no data";
  if (c.cycles == 0) return std::isfinite(dem.err) && dem.value - 2 * dem.err > 0 ? "differs" : "inconclusive";
  return slip::verdict(col, dem.err, dem.value, tol * std::fabs(dem.value));
}

nlohmann::json measured(const Measured& m) { return {{"value", json_number(m.value)}, {"err", json_number(m.err)}}; }

}  // namespace

double fed_area_rate(const FedPilePoint& p) {
  const double disc = std::numbers::pi * p.d * p.d / 4;
  return p.grains_per_s * disc / (1.5 * p.phi);
}

double column_feed_rate(const FedPilePoint& p) {
  const auto g = continuum::feed_geometry(p.height, p.alpha_r_deg * kDeg, p.length, foot_height(p));
  return fed_area_rate(p) / g.upstream;
}

double dem_avalanche_share(const FedPilePoint& p) {
  if (!(p.rate_hz.value > 0) || !std::isfinite(p.drop_deg.value)) return NAN;
  const double a = p.alpha_r_deg, h = 0.5 * p.drop_deg.value;
  const double dtan = tan_deg(a + h) - tan_deg(a - h);
  return p.rate_hz.value * dtan * 0.5 * p.length * p.length / fed_area_rate(p);
}

nlohmann::json fed_avalanche_report(const std::vector<FedPilePoint>& points, const Params& base, const FedOptions& o) {
  if (!(o.t_end > o.t_skip) || o.t_skip < 0)
    throw InputError("fed avalanches: t_end must exceed t_skip >= 0 (t_end = " + std::to_string(o.t_end) + " s, t_skip = " +
                     std::to_string(o.t_skip) + " s)");
  continuum::ensure_petsc();
  std::vector<std::pair<std::string, std::vector<const FedPilePoint*>>> groups;  // in the points' order
  for (const auto& p : points) {
    if (groups.empty() || groups.back().first != p.label) groups.push_back({p.label, {}});
    groups.back().second.push_back(&p);
  }
  nlohmann::json out{{"tolerance", o.tolerance}, {"t_end_s", o.t_end}, {"t_skip_s", o.t_skip}, {"cells", o.cells},
                     {"groups", nlohmann::json::array()}};
  for (const auto& [label, pts] : groups) {
    nlohmann::json g{{"group", label}, {"rows", nlohmann::json::array()}};
    const FedPilePoint* zero = nullptr;
    for (const auto* p : pts)
      if (p->R == 0) zero = p;
    // The static friction is the angle before an avalanche: it needs avalanches that lower the angle at R = 0.
    if (!zero || !(zero->drop_deg.value > 0)) {
      g["error"] = zero ? "its R = 0 point's mean avalanche drop (" + std::to_string(zero->drop_deg.value) +
                              " deg) is not positive: no static/dynamic hysteresis to calibrate the static friction with"
                        : "no R = 0 point to calibrate at";
      out["groups"].push_back(g);
      continue;
    }
    const double mu_s = tan_deg(zero->alpha_r_deg), mu_start = tan_deg(zero->alpha_r_deg + zero->drop_deg.value);
    g["mu_s"] = mu_s;
    g["mu_start"] = mu_start;
    for (const auto* p : pts) {
      FedRow r;
      r.dem = *p;
      r.feed_rate = column_feed_rate(*p);
      r.foot = foot_height(*p);
      r.dem_share = dem_avalanche_share(*p);
      r.column = run_column(*p, r.feed_rate, mu_s, mu_start, base, o);
      r.rate_verdict = verdict_of(r.column, r.column.rate_hz, p->rate_hz, o.tolerance);
      r.drop_verdict = verdict_of(r.column, r.column.drop_deg, p->drop_deg, o.tolerance);
      if (p == zero) r.critical_feed = critical_feed(*p, r.feed_rate, mu_s, mu_start, base, o);
      g["rows"].push_back({{"R", p->R}, {"n", p->n}, {"alpha_r_deg", p->alpha_r_deg}, {"feed_rate_m_s", r.feed_rate},
                           {"foot_height_m", r.foot}, {"kappa", json_number(p->R > 0 ? p->kappa : NAN)},
                           {"dem", {{"events", p->events}, {"rate_hz", measured(p->rate_hz)}, {"drop_deg", measured(p->drop_deg)},
                                    {"duration_s", measured(p->duration_s)}, {"depth_d", measured(p->depth_d)},
                                    {"share", json_number(r.dem_share)}}},
                           {"column", {{"cycles", r.column.cycles}, {"rate_hz", r.column.rate_hz}, {"drop_deg", json_number(r.column.drop_deg)},
                                       {"duration_s", json_number(r.column.duration_s)}, {"share", r.column.share},
                                       {"alpha_end_deg", json_number(r.column.alpha_end_deg)}}},
                           {"rate_verdict", r.rate_verdict}, {"drop_verdict", r.drop_verdict},
                           {"critical_feed_m_s", json_number(r.critical_feed)}});
    }
    out["groups"].push_back(g);
  }
  return out;
}

namespace {
std::string f(const nlohmann::json& v, const char* fmt) {
  if (!v.is_number()) return "-";
  char b[64];
  std::snprintf(b, sizeof b, fmt, v.get<double>());
  return b;
}
std::string pm(const nlohmann::json& m, const char* fmt) { return f(m["value"], fmt) + " ± " + f(m["err"], fmt); }
}  // namespace

std::string fed_avalanche_markdown(const nlohmann::json& rep) {
  std::ostringstream s;
  for (const auto& g : rep["groups"]) {
    const std::string label = g["group"].get<std::string>();
    s << "\n**" << (label.empty() ? "the sweep" : label) << "**";
    if (g.contains("error")) {
      s << ": not compared (" << g["error"].get<std::string>() << ").\n";
      continue;
    }
    s << " (mu_s = " << f(g["mu_s"], "%.4f") << ", friction.mu = " << f(g["mu_start"], "%.4f") << "):\n\n"
      << "| R | n | DEM's avalanches | feed [mm/s] | rate DEM / column [Hz] | verdict | drop DEM / column [deg] | verdict | duration DEM / column [s] "
         "| depth DEM [d] | share of the feed DEM / column | alpha_r DEM / column at t_end [deg] | critical feed [mm/s] |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : g["rows"]) {
      const auto &d = r["dem"], &c = r["column"];
      const nlohmann::json cf = r["critical_feed_m_s"].is_number() ? nlohmann::json(1e3 * r["critical_feed_m_s"].get<double>()) : nlohmann::json();
      s << "| " << f(r["R"], "%g") << " | " << r["n"].get<int>() << " | " << d["events"].get<std::string>() << " | " << f(nlohmann::json(1e3 * r["feed_rate_m_s"].get<double>()), "%.2f")
        << " | " << pm(d["rate_hz"], "%.2f") << " / " << f(c["rate_hz"], "%.2f") << " | " << r["rate_verdict"].get<std::string>()
        << " | " << pm(d["drop_deg"], "%.2f") << " / " << f(c["drop_deg"], "%.2f") << " | " << r["drop_verdict"].get<std::string>()
        << " | " << pm(d["duration_s"], "%.3f") << " / " << f(c["duration_s"], "%.3f") << " | " << pm(d["depth_d"], "%.1f") << " | "
        << f(d["share"], "%.2f") << " / " << f(c["share"], "%.2f") << " | " << f(r["alpha_r_deg"], "%.2f") << " / "
        << f(c["alpha_end_deg"], "%.2f") << " | "
        << (r["R"].get<double>() == 0 ? f(cf, "%.2f") : std::string("")) << " |\n";
    }
  }
  return s.str();
}

}  // namespace magpile::coupling
