// [dem] the `magpile dem` CLI end to end: a small pile built by the insertion protocol (a few
// hundred grains, a few seconds), its HDF5 layout and JSON summary, and exit codes on bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/h5.hpp"

using magpile::H5Reader;

namespace {
std::string tmp(const std::string& name) { return "/tmp/magpile-test-demcli-" + std::to_string(::getpid()) + "-" + name; }

int run(const std::string& args, std::string* out = nullptr) {
  const std::string o = tmp("stdout.txt");
  const int rc = std::system((std::string(MAGPILE_BINARY) + " " + args + " > " + o + " 2>/dev/null").c_str());
  if (out) {
    std::ifstream f(o);
    std::stringstream s;
    s << f.rdbuf();
    *out = s.str();
  }
  std::remove(o.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
}  // namespace

TEST_CASE("dem run: a small pile by insertion has a sensible angle and the documented layout", "[dem]") {
  // L = 15 d, one grain due every 600 steps (five times the thesis's rate; a release waits while
  // the previous grain still occupies the release point), 3 s: ~280 inserted.
  const std::string h5 = tmp("pile.h5");
  std::string out;
  REQUIRE(run("dem run -q --json -o " + h5 +
                  " --set container.length=12e-3 --set insert.interval=600 --set time.duration=3"
                  " --set observables.skip_left=2 --set observables.skip_right=1 --set observables.profile_every=400",
              &out) == 0);
  const auto j = nlohmann::json::parse(out);
  INFO(out);
  CHECK(int(j["removed"]) > 50);  // the pile spans the container: grains leave at the edge
  const double a = j["alpha_mean_deg"];
  CHECK(a > 10.0);  // non-cohesive 2D piles with mu = 0.5: around 20 degrees
  CHECK(a < 35.0);
  CHECK(double(j["alpha_sem_deg"]) > 0.0);
  CHECK(double(j["alpha_sem_deg"]) < 3.0);
  CHECK(int(j["events"]["insert"]) == int(j["inserted"]));
  H5Reader r(h5);
  CHECK(r.attr_string("/", "kind") == "dem.run");
  CHECK(r.attr_double("/repose", "alpha_mean_deg") == Approx(a));
  CHECK(r.attr_string("/profile/depth", "units") == "d");
  CHECK(r.attr_string("/profile/speed", "units") == "m s^-1");
  for (const char* k : {"/profile/depth", "/profile/speed", "/profile/vx", "/profile/speed_sem", "/profile/height_norm",
                        "/profile/speed_vs_height", "/repose/time", "/repose/alpha_deg", "/events/time", "/final/x"})
    CHECK(r.exists(k));
  CHECK(r.doubles("/profile/depth").size() == r.doubles("/profile/speed").size());
  CHECK(r.doubles("/repose/time").size() == r.doubles("/repose/alpha_deg").size());
  // events share the continuum's columns; every stop has a positive duration
  const auto et = r.doubles("/events/time"), ed = r.doubles("/events/duration");
  REQUIRE(et.size() == ed.size());
  CHECK(r.doubles("/events/alpha").size() == et.size());
  for (double v : ed) CHECK((v >= 0 || std::isnan(v)));
  // the surface layer moves faster than the bulk (first depth bin against the fifth)
  const auto sp = r.doubles("/profile/speed");
  CHECK(sp[0] > sp[4]);
  // one force evaluation on the frozen final configuration
  REQUIRE(run("dem forces --json -i " + h5 + " --set container.length=12e-3", &out) == 0);
  CHECK(nlohmann::json::parse(out)["grains"] == r.doubles("/final/x").size());
  std::remove(h5.c_str());
}

TEST_CASE("dem run: snapshots with an XDMF index, R > 0 writes the magnetic profile", "[dem]") {
  const std::string h5 = tmp("snap.h5"), snap = tmp("snap.snap/000002.h5"), xmf = tmp("snap.snap.xmf");
  std::string out;
  REQUIRE(run("dem run -q --json -o " + h5 +
                  " --set container.length=8e-3 --set insert.interval=600 --set time.duration=0.3 --set magnet.R=2"
                  " --set observables.skip_left=1 --set observables.skip_right=1 --set observables.wait_for_outflow=false"
                  " --set observables.profile_every=200 --set observables.snapshot_every=20000",
              &out) == 0);
  INFO(out);
  CHECK(nlohmann::json::parse(out)["snapshots"] == 3);
  {
    H5Reader s(snap);
    CHECK(s.attr_string("/", "kind") == "dem.snapshot");
    CHECK(s.attr_double("/", "time_s") == Approx(0.3));
    CHECK(s.doubles("/xyz").size() == 3 * s.doubles("/radius").size());
    CHECK(s.doubles("/velocity").size() == s.doubles("/xyz").size());
  }
  std::ifstream x(xmf);
  std::stringstream ss;
  ss << x.rdbuf();
  CHECK(ss.str().find("CollectionType=\"Temporal\"") != std::string::npos);
  CHECK(ss.str().find("snap.snap/000002.h5:/F_net</DataItem>") != std::string::npos);
  CHECK(ss.str().find("Name=\"velocity\" AttributeType=\"Vector\"") != std::string::npos);
  // The LAMMPS-style dump beside it: the header OVITO reads, then one line per grain.
  std::ifstream dump(tmp("snap.snap/000002.dump"));
  std::string line;
  std::getline(dump, line);
  CHECK(line == "ITEM: TIMESTEP");
  std::getline(dump, line);
  CHECK(line == "60000");  // 0.3 s at 5 us
  std::getline(dump, line);
  std::getline(dump, line);
  const auto atoms = std::stoul(line);
  CHECK(3 * atoms == H5Reader(snap).doubles("/xyz").size());
  std::size_t rows = 0;
  bool in_atoms = false;
  while (std::getline(dump, line)) {
    if (in_atoms && !line.empty()) ++rows;
    if (line.rfind("ITEM: ATOMS id type x y z", 0) == 0) in_atoms = true;
  }
  CHECK(rows == atoms);
  H5Reader r(h5);
  // F_total in the pile is attractive (negative) and of order F_v (thesis: -1.76 F_v in the bulk)
  const auto ft = r.doubles("/magnetic/F_total");
  double lo = 0;
  for (double v : ft) if (std::isfinite(v)) lo = std::min(lo, v);
  CHECK(lo < -0.3);
  CHECK(lo > -4.0);
  std::filesystem::remove_all(tmp("snap.snap"));
  for (const auto& f : {h5, xmf}) std::remove(f.c_str());
}

TEST_CASE("dem run: bad input exits 2 and writes nothing", "[dem]") {
  const std::string h5 = tmp("bad.h5");
  CHECK(run("dem run -q -o " + h5 + " --set contact.normal=spring") == 2);
  CHECK(run("dem run -q -o " + h5 + " --set walls.p=1.5") == 2);
  CHECK(run("dem run -q -o " + h5 + " --set time.dt=0") == 2);
  CHECK(run("dem run -q -o " + h5 + " --set container.length=0.5e-3") == 2);
  CHECK(run("dem run -q -o " + h5 + " --resume /nonexistent.h5") == 2);
  CHECK_FALSE(std::ifstream(h5).good());
}
