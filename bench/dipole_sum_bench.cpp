// bench/dipole_sum_bench: the dipole sum alone (DipoleSum, 2D or 3D), on a frozen configuration.
//
//   dipole_sum_bench <config.h5> [--part all|near|far] [--reps N] [--set key=value ...]
//
// Reads the /final configuration of a magpile file as dem_phases does, builds the window list of one
// part of the sum the way Simulation does (all, far: the magnetic list, magnet.cutoff +
// neighbour.magnet_skin; near: magnet.mts_split + neighbour.near_skin) and times add_forces at fixed
// positions: the best of 5 rounds of N calls, wall clock (one thread unless OMP_NUM_THREADS says
// otherwise). It times what dem_phases's dipole_part_ms leaves mixed with the contacts; rebuilt
// against an altered copy of the block kernel (particles/dipole_block.cpp), it shows what a chunk's time is made of
// (docs/benchmarks.md, "What bounds the dipole kernel"). One JSON object on stdout: us per call, pairs computed, chunks,
// ns per chunk, and the sum of |F| over the grains (a check that the variants computed something).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench_main.hpp"

#include "core/common_params.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/simd.hpp"
#include "particles/dem.hpp"
#include "particles/dem_io.hpp"
#include "particles/dipole_kernel.hpp"
#include "particles/dipole_sum.hpp"

namespace {
using namespace magpile;

int run(int argc, char** argv) {
  if (argc < 2) throw InputError("usage: dipole_sum_bench <config.h5> [--part all|near|far] [--reps N] [--set key=value ...]");
  const std::string path = argv[1];
  std::string part = "near";
  long long reps = 2000;
  std::vector<std::string> sets;
  for (int a = 2; a < argc; ++a) {
    const std::string s = argv[a];
    if (a + 1 >= argc) throw InputError("option '" + s + "' needs a value");
    const std::string v = argv[++a];
    if (s == "--part") part = v;
    else if (s == "--reps") reps = std::stoll(v);
    else if (s == "--set") sets.push_back(v);
    else throw InputError("unknown option '" + s + "'");
  }
  if (part != "all" && part != "near" && part != "far")
    throw InputError("--part = '" + part + "': valid parts are all, near, far");
  if (reps < 1) throw InputError("--reps = " + std::to_string(reps) + ": needs at least 1");
  ParamSchema schema;
  declare_common_parameters(schema);
  dem::declare_dem_parameters(schema);
  const Params p = Params::resolve(schema, std::nullopt, std::nullopt, sets);
  const dem::DemConfig cfg = dem::DemConfig::from(p);
  if (cfg.R <= 0) throw InputError("magnet.R = " + p.value_string("magnet.R") + ": the dipole sum needs R > 0");
  dem::Container box;
  box.insertion = false;
  dem::Simulation sim(cfg, box);
  dem::read_configuration(H5Reader(path), "/final", sim);
  const dem::Grains& g = sim.grains();
  const bool near = part == "near";
  dem::HalfList list;
  const bool d3 = cfg.dim == 3;
  const std::vector<double>* z = d3 ? &g.z : nullptr;
  if (near) list.anchor(g.x, g.y, z, cfg.mts_split, cfg.near_skin * cfg.d_mean);
  else list.anchor(g.x, g.y, z, cfg.cutoff, cfg.magnet_skin * cfg.d_mean);
  dem::DipoleSum sum;
  sum.prepare(list, g.size());
  const dem::DipoleSplit split =
      dem::split_of(cfg, part == "all" ? dem::DipolePart::All : near ? dem::DipolePart::Near : dem::DipolePart::Far);
  const double rc = near ? cfg.mts_split : cfg.cutoff;
  std::vector<double> fx(g.size()), fy(g.size()), fz(g.size());
  const double b[3] = {cfg.field_dir.x, cfg.field_dir.y, cfg.field_dir.z};
  double best = 1e300;
  for (int round = 0; round < 5; ++round) {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    std::fill(fz.begin(), fz.end(), 0.0);
    const auto t0 = std::chrono::steady_clock::now();
    for (long long r = 0; r < reps; ++r)
      if (d3)
        sum.add_forces_3d(g.x.data(), g.y.data(), g.z.data(), g.moment.data(), dipole::prefactor(1.0, 1.0), b, rc * rc, fx.data(),
                          fy.data(), fz.data(), split);
      else
        sum.add_forces(g.x.data(), g.y.data(), g.moment.data(), dipole::prefactor(1.0, 1.0), cfg.field_dir.x,
                       cfg.field_dir.y, rc * rc, fx.data(), fy.data(), split);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count() / double(reps));
  }
  double total = 0;
  for (std::size_t i = 0; i < g.size(); ++i) total += std::hypot(fx[i], fy[i], fz[i]) / double(reps);
  const nlohmann::json j{{"input", path},
                         {"part", part},
                         {"grains", g.size()},
                         {"reps", reps},
                         {"us_per_call", 1e6 * best},
                         {"pairs_computed", sum.computed_pairs()},
                         {"chunks", sum.chunks()},
                         {"ns_per_chunk", sum.chunks() > 0 ? 1e9 * best / double(sum.chunks()) : 0.0},
                         {"sum_abs_force_N", total},
                         {"simd_target", simd::target()}};
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return magpile::bench::guarded_main("dipole_sum_bench", argc, argv, run); }
