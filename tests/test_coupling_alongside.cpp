// Alongside mode with kappa fed live (coupling/alongside.hpp, coupling/kappa_probe.hpp): a tiny magnetic
// pile (L = 12.5 d, R = 5, 1 s) run with the continuum column following it. The kappa each avalanche's
// column used, and the running value at the end, must lie within the range of the bulk F_net/F_v the DEM
// itself writes (the height bins of 0.2-0.8 of /magnetic/F_net, widened by twice their standard errors),
// and the final running value must agree with the DEM's own bulk kappa (coupling/dem_run.cpp).
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "continuum/continuum_params.hpp"
#include "core/common_params.hpp"
#include "core/h5.hpp"
#include "core/params.hpp"
#include "coupling/alongside.hpp"
#include "coupling/dem_run.hpp"
#include "particles/dem_params.hpp"
#include "particles/dem.hpp"
#include "particles/driver.hpp"
#include "particles/observables.hpp"

using namespace magpile;

namespace {
const ParamSchema& schema() {
  static const ParamSchema s = [] {
    ParamSchema x;
    declare_common_parameters(x);
    dem::declare_dem_parameters(x);
    continuum::declare_continuum_parameters(x);
    return x;
  }();
  return s;
}
}  // namespace

TEST_CASE("alongside: kappa fed from the DEM's F_net/F_v lies in the range the DEM's own F_net gives", "[coupling]") {
  const std::string stem = (std::filesystem::temp_directory_path() / ("magpile-along-" + std::to_string(::getpid()))).string();
  const std::string out = stem + ".h5";
  const Params p = Params::resolve(schema(), std::string("2d"), std::nullopt,
                                   {"container.length=10e-3", "time.duration=1.0", "insert.interval=1000", "magnet.R=5",
                                    "continuum.kappa=0.4"});
  coupling::Alongside along(p, 0.4);
  // The DEM's avalanche detector finds the events of a young pile, before its slope has formed (docs/coupling.md),
  // so a second column is also asked, at every 10th insertion once the DEM averages, what it predicts: the
  // avalanche starts it sees there are synthetic, the pile and its measured kappa are the DEM's.
  coupling::Alongside probe(p, 0.4);
  dem::Observer synthetic(dem::DemConfig::from(p));
  int inserts = 0;
  dem::RunOptions ro;
  ro.output = out;
  ro.progress = false;
  ro.on_event = [&](const dem::Simulation& sim, const dem::Observer& obs, std::size_t k) {
    along.on_event(sim, obs, k);
    if (!std::holds_alternative<dem::InsertEvent>(obs.events()[k]) || !obs.averaging() || ++inserts % 10 != 0) return;
    const double a = dem::fit_surface(sim.grains().x, sim.grains().y, sim.config()).alpha_deg;
    for (const dem::Event& e : {dem::Event(dem::AvalancheStart{sim.time(), a, NAN, NAN}),
                                dem::Event(dem::AvalancheStop{sim.time(), a, a, NAN, NAN})}) {
      synthetic.record(e);
      probe.on_event(sim, synthetic, synthetic.events().size() - 1);
    }
  };
  dem::run_pile(p, ro);

  const H5Reader r(out);
  const auto h = r.doubles("/magnetic/height_norm"), f = r.doubles("/magnetic/F_net"), e = r.doubles("/magnetic/F_net_sem");
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (h[i] < 0.2 || h[i] > 0.8 || !std::isfinite(f[i])) continue;
    const double s = std::isfinite(e[i]) ? 2 * e[i] : 0.0;
    lo = std::min(lo, std::abs(f[i]) - s);
    hi = std::max(hi, std::abs(f[i]) + s);
  }
  REQUIRE(hi > lo);
  INFO("DEM bulk |F_net|/F_v range " << lo << " .. " << hi);
  // Partial cancellation (§4.2.6: F_net ~ 0.4 F_v in the bulk) on the DEM side.
  CHECK(lo > 0.05);
  CHECK(hi < 1.5);

  const auto& series = along.kappa_series();
  REQUIRE(series.size() > 20);
  const double final_kappa = series.back().kappa_running;
  INFO("alongside running kappa at the end " << final_kappa << " over " << series.size() << " samples");
  CHECK(final_kappa >= lo);
  CHECK(final_kappa <= hi);
  const double dem_kappa = coupling::read_dem_run(out).kappa;
  CHECK(final_kappa == Approx(dem_kappa).epsilon(0.25));

  // The real avalanches (a young pile's) used continuum.kappa until the probe had a sample, the DEM's after.
  for (const auto& rec : along.records()) {
    INFO("avalanche at t = " << rec.t_start << " s used kappa = " << rec.kappa);
    if (!rec.kappa_measured) CHECK(rec.kappa == 0.4);
    else CHECK((rec.kappa >= lo && rec.kappa <= hi));
  }
  // The columns asked once the DEM averages all used the DEM's kappa: the running bulk value of the
  // samples taken so far. Those of the run's second half, when the pile has grown, lie within the
  // DEM's own final range; an earlier one rests on a few samples of a younger pile (at t = 0.25 s it
  // was 1.12 against the final 0.46-1.09 on a build without -march=native, whose rounding gives
  // another chaotic pile).
  REQUIRE(probe.records().size() >= 3);
  std::size_t late = 0;
  for (const auto& rec : probe.records()) {
    INFO("column at t = " << rec.t_start << " s used kappa = " << rec.kappa);
    CHECK(rec.kappa_measured);
    double running = NAN;
    for (const auto& smp : probe.kappa_series())
      if (smp.t <= rec.t_start) running = smp.kappa_running;
    CHECK(rec.kappa == Approx(std::min(running, 10.0)).epsilon(1e-12));
    if (rec.t_start >= 0.5) {
      ++late;
      CHECK(rec.kappa >= lo);
      CHECK(rec.kappa <= hi);
    }
    CHECK(rec.cont_alpha_max_deg > std::atan(0.4) * 180 / 3.141592653589793);  // cohesion raises alpha_max
  }
  CHECK(late >= 2);

  // The alongside file records kappa per avalanche and per sampled event.
  const std::string ap = stem + ".alongside.h5";
  {
    H5Writer w(ap, "coupling.alongside", &p);
    along.write(w);
    w.commit();
  }
  const H5Reader a(ap);
  CHECK(a.doubles("/alongside/kappa").size() == along.records().size());
  CHECK(a.doubles("/alongside/kappa_series/kappa_running").size() == series.size());
  CHECK(a.attr_string("/alongside/kappa", "units") == "1");
  for (const auto& x : {out, ap}) std::remove(x.c_str());
}

TEST_CASE("the cohesion factor kappa = -F_net / F_v is signed: positive for attraction, negative for repulsion", "[coupling]") {
  // Bins 0.1 ... 0.9 of the height; only 0.2-0.8 count.
  const std::vector<double> h{0.1, 0.3, 0.5, 0.7, 0.9};
  CHECK(coupling::bulk_kappa(h, {-9.0, -0.4, -0.5, -0.6, -9.0}) == Approx(0.5));  // a 2D pile's attraction (Fig 4.12)
  CHECK(coupling::bulk_kappa(h, {9.0, 0.1, 0.2, 0.3, 9.0}) == Approx(-0.2));       // contacts beside the field repel
  CHECK(std::isnan(coupling::bulk_kappa({0.1, 0.9}, {-1.0, -1.0})));
}
