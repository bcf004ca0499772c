// bench/dem_phases: where a DEM step's time goes, on a frozen configuration.
//
//   dem_phases <config.h5> [--reps K] [--steps N] [--steps-contact M] [--set key=value ...]
//
// Reads the /final configuration of a magpile file (written by `magpile dem settle`), then times
//   * forces:  K (or more, >= 0.2 s) calls of compute_forces() at fixed positions (valid lists): the force loops alone,
//              reported with R = 0 (contacts + gravity) and with the configured magnet.R (the
//              dipole part is the difference), per call, per particle and per listed/inside pair;
//   * rebuild: K calls of refresh() minus the force time: the cell-list / Verlet-list builds;
//   * steps:   N full steps (kick, drift, container, skin check, forces), M (default 10 N) for
//              the contacts-only case, which is cheaper per step;
//   * output:  writing the configuration with forces to an HDF5 file (H5Writer) once.
// CPU time of this process (std::clock) and wall time are both given: the benchmark machine is
// shared, and CPU time is the less noisy of the two. One JSON object on stdout.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_main.hpp"

#include "core/common_params.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/params.hpp"
#include "particles/dem.hpp"
#include "particles/dem_io.hpp"
#include "particles/dem_params.hpp"

namespace {

using namespace magpile;

struct Clock {
  std::clock_t c0 = std::clock();
  std::chrono::steady_clock::time_point w0 = std::chrono::steady_clock::now();
  double cpu() const { return double(std::clock() - c0) / CLOCKS_PER_SEC; }
  double wall() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(); }
};

struct Timing { double cpu, wall; };

// Repeats f at least `reps` times and until 0.2 s of CPU time have passed (short calls are
// below the resolution of the process clock otherwise).
template <class F>
Timing time_reps(long long reps, F&& f) {
  const Clock c;
  long long k = 0;
  while (k < reps || c.cpu() < 0.2) {
    f();
    ++k;
  }
  return {c.cpu() / double(k), c.wall() / double(k)};
}

dem::Simulation load(const Params& p, const std::string& path) {
  dem::Container box;
  box.insertion = false;
  dem::Simulation sim(dem::DemConfig::from(p), box);
  dem::read_configuration(H5Reader(path), "/final", sim);
  sim.refresh();
  return sim;
}

// Pairs whose centres are closer than the cutoff (the listed pairs include the skin).
long long pairs_inside(const dem::Simulation& sim) {
  const auto& g = sim.grains();
  const dem::HalfList l = sim.magnet_pair_list();
  const double rc2 = sim.config().cutoff * sim.config().cutoff;
  long long n = 0;
  for (std::size_t i = 0; i + 1 < l.start.size(); ++i)
    for (auto c = l.start[i]; c < l.start[i + 1]; ++c) {
      const double dx = g.x[l.j[c]] - g.x[i], dy = g.y[l.j[c]] - g.y[i];
      n += dx * dx + dy * dy < rc2 ? 1 : 0;
    }
  return n;
}

nlohmann::json phase(const Params& p, const std::string& path, long long reps, long long steps, const std::string& out) {
  dem::Simulation sim = load(p, path);
  const double n = double(sim.grains().size());
  const Timing f = time_reps(reps, [&] { sim.compute_forces(); });
  const Timing r = time_reps(reps, [&] { sim.refresh(); });
  nlohmann::json j{{"R", sim.config().R},
                   {"grains", sim.grains().size()},
                   {"contact_pairs_listed", sim.contact_list().pairs()},
                   {"forces_ms", {{"cpu", 1e3 * f.cpu}, {"wall", 1e3 * f.wall}}},
                   {"forces_ns_per_particle_cpu", 1e9 * f.cpu / n},
                   {"rebuild_ms", {{"cpu", 1e3 * (r.cpu - f.cpu)}, {"wall", 1e3 * (r.wall - f.wall)}}}};
  if (sim.config().R > 0) {
    j["magnet_pairs_listed"] = sim.magnet_pair_list().pairs();
    j["magnet_pairs_inside"] = pairs_inside(sim);
  }
  if (!out.empty()) {
    const Clock c;
    H5Writer w(out, "dem.forces", &p);
    dem::write_configuration(w, "/final", sim.grains(), true);
    w.commit();
    j["output_ms"] = {{"cpu", 1e3 * c.cpu()}, {"wall", 1e3 * c.wall()}};
    std::filesystem::remove(out);
  }
  if (steps > 0) {
    const auto cb0 = sim.contact_list().builds, mb0 = sim.magnet_list().builds;
    const Timing s = time_reps(steps, [&] { sim.step(); });
    j["step_ms"] = {{"cpu", 1e3 * s.cpu}, {"wall", 1e3 * s.wall}};
    j["step_ns_per_particle_cpu"] = 1e9 * s.cpu / n;
    j["steps"] = steps;
    j["contact_list_builds"] = sim.contact_list().builds - cb0;
    j["magnet_list_builds"] = sim.magnet_list().builds - mb0;
  }
  return j;
}

int run(int argc, char** argv) {
  if (argc < 2) throw InputError("usage: dem_phases <config.h5> [--reps K] [--steps N] [--steps-contact M] [--set key=value ...]");
  const std::string path = argv[1];
  long long reps = 20, steps = 0, steps_contact = -1;
  std::vector<std::string> sets;
  for (int a = 2; a < argc; ++a) {
    const std::string s = argv[a];
    if (a + 1 >= argc) throw InputError("option '" + s + "' needs a value");
    const std::string v = argv[++a];
    if (s == "--reps") reps = std::stoll(v);
    else if (s == "--steps") steps = std::stoll(v);
    else if (s == "--steps-contact") steps_contact = std::stoll(v);
    else if (s == "--set") sets.push_back(v);
    else throw InputError("unknown option '" + s + "'");
  }
  if (steps_contact < 0) steps_contact = 10 * steps;
  if (reps < 1) throw InputError("--reps = " + std::to_string(reps) + ": needs at least 1");
  ParamSchema schema;
  declare_common_parameters(schema);
  dem::declare_dem_parameters(schema);
  Params with = Params::resolve(schema, std::nullopt, std::nullopt, sets);
  Params without = with;
  without.set_text("magnet.R", "0", "dem_phases (contacts only)");
  const std::string out = path + ".phases-output.h5";
  nlohmann::json j{{"input", path}, {"reps", reps}};
  j["contacts_only"] = phase(without, path, reps, steps_contact, out);
  if (with.real("magnet.R") > 0) {
    auto d = phase(with, path, reps, steps, "");
    const double df = d["forces_ms"]["cpu"].get<double>() - j["contacts_only"]["forces_ms"]["cpu"].get<double>();
    d["dipole_part_ms_cpu"] = df;
    d["ns_per_dipole_pair_cpu"] = 1e6 * df / d["magnet_pairs_inside"].get<double>();
    j["with_dipoles"] = d;
  }
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return magpile::bench::guarded_main("dem_phases", argc, argv, run); }
