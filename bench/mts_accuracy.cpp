// bench/mts_accuracy: the force error of multiple time stepping against k.
//
//   mts_accuracy <run.h5> [--steps N] [--k 1,2,5,10,20,50] [--set key=value ...]
//
// Starts from the /final configuration of a magpile file, velocities included (a flowing pile
// shows the error best), and for each k runs N steps of impulse r-RESPA (magnet.mts_every = k).
// At every step it evaluates the far dipole force at the current positions and compares it with
// the far force the integrator is using (the one of the last far evaluation, up to k - 1 steps
// old): the rms over grains and steps of |F_far(now) - F_far(used)|, relative to the rms of
// |F_far(now)|. Also the positions after N steps against k = 1 (rms, in
// d). One JSON object per k on stdout. The extra far evaluations make it slow; it is a benchmark.
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_main.hpp"

#include "core/common_params.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"
#include "particles/dem.hpp"
#include "particles/dem_io.hpp"

namespace {
using namespace magpile;

struct Result { std::vector<double> x, y; double rel_err = 0; };

Result run_k(Params p, const std::string& path, int k, long long steps) {
  p.set_text("magnet.mts_every", std::to_string(k));
  dem::Container box;
  box.insertion = false;
  dem::Simulation sim(dem::DemConfig::from(p), box);
  dem::read_configuration(H5Reader(path), "/final", sim);
  sim.refresh();
  dem::Grains& g = sim.grains();
  double e2 = 0, f2 = 0;
  for (long long s = 0; s < steps; ++s) {
    sim.step();
    if (k == 1) continue;
    // The far force in use, then the exact one now (compute_far_forces overwrites it: put it back).
    const std::vector<double> ux = g.ffx, uy = g.ffy;
    sim.compute_far_forces();
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (g.fixed[i]) continue;
      const double ex = g.ffx[i] - ux[i], ey = g.ffy[i] - uy[i];
      e2 += ex * ex + ey * ey;
      f2 += g.ffx[i] * g.ffx[i] + g.ffy[i] * g.ffy[i];
    }
    g.ffx = ux;
    g.ffy = uy;
  }
  Result r{g.x, g.y, f2 > 0 ? std::sqrt(e2 / f2) : 0.0};
  return r;
}

int run(int argc, char** argv) {
  if (argc < 2) throw InputError("usage: mts_accuracy <run.h5> [--steps N] [--k 1,2,5,...] [--set key=value ...]");
  const std::string path = argv[1];
  long long steps = 2000;
  std::vector<int> ks{1, 2, 5, 10, 20, 50};
  std::vector<std::string> sets;
  for (int a = 2; a < argc; ++a) {
    const std::string s = argv[a];
    if (a + 1 >= argc) throw InputError("option '" + s + "' needs a value");
    const std::string v = argv[++a];
    if (s == "--steps") steps = std::stoll(v);
    else if (s == "--set") sets.push_back(v);
    else if (s == "--k") {
      ks.clear();
      std::stringstream in(v);
      for (std::string t; std::getline(in, t, ',');) ks.push_back(std::stoi(t));
    } else throw InputError("unknown option '" + s + "'");
  }
  if (steps < 1) throw InputError("--steps = " + std::to_string(steps) + ": needs at least 1");
  ParamSchema schema;
  declare_common_parameters(schema);
  dem::declare_dem_parameters(schema);
  // The run's own parameters (R, container, laws), then --set on top.
  Params base = dem::params_from_file(H5Reader(path), schema);
  for (const auto& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw InputError("--set '" + s + "': expected key=value");
    base.set_text(s.substr(0, eq), s.substr(eq + 1));
  }
  const Result ref = run_k(base, path, 1, steps);
  for (int k : ks) {
    const Result r = k == 1 ? ref : run_k(base, path, k, steps);
    double dx2 = 0;
    for (std::size_t i = 0; i < r.x.size() && i < ref.x.size(); ++i)
      dx2 += (r.x[i] - ref.x[i]) * (r.x[i] - ref.x[i]) + (r.y[i] - ref.y[i]) * (r.y[i] - ref.y[i]);
    const double d = base.real("grain.diameter");
    nlohmann::json j{{"k", k}, {"steps", steps}, {"far_force_rel_rms_error", r.rel_err},
                     {"position_rms_vs_k1_d", std::sqrt(dx2 / double(std::max<std::size_t>(1, r.x.size()))) / d},
                     {"grains", r.x.size()}, {"grains_k1", ref.x.size()}};
    std::cout << j.dump() << std::endl;
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv) { return magpile::bench::guarded_main("mts_accuracy", argc, argv, run); }
