// `magpile continuum ...` end to end: JSON on stdout, exit code 2 on bad input with the field named,
// and the HDF5 layout of a flow run (units, /events) as docs/hdf5-schema.md describes it.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "core/h5.hpp"

namespace {
struct Run {
  int code;
  std::string out;
};
Run run(const std::string& args) {
  const std::string cmd = std::string(MAGPILE_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}
}  // namespace

TEST_CASE("continuum CLI: failure and sweep-R JSON, bad input exits 2", "[continuum]") {
  const auto f = run("continuum failure --json --set magnet.R=5");
  REQUIRE(f.code == 0);
  const auto j = nlohmann::json::parse(f.out);
  // tan a_max = mu (1 + kappa R d / (H cos a_max)) with mu = 0.5, kappa = 0.4, d/H = 1/20
  const double a = j["alpha_max_deg"].get<double>() * std::numbers::pi / 180;
  CHECK(std::tan(a) == Approx(0.5 * (1 + 0.4 * 5 / 20 / std::cos(a))).epsilon(1e-6));
  CHECK(j["failure_location"] == "base");
  const auto s = run("continuum sweep-R --R 0:4:1 --json");
  REQUIRE(s.code == 0);
  const auto js = nlohmann::json::parse(s.out);
  CHECK(js["alpha_max_deg"].size() == 5);
  CHECK(js["dalpha_dR_deg"].get<double>() == Approx(0.51).margin(0.02));
  const auto bad = run("continuum failure --set continuum.height=-1");
  CHECK(bad.code == 2);
  CHECK(bad.out.find("continuum.height") != std::string::npos);
  CHECK(run("continuum flow --set continuum.rtol=0").code == 2);
  CHECK(run("continuum flow --set continuum.cells=0").code == 2);
  CHECK(run("continuum failure --set continuum.alpha=95").code == 2);
  CHECK(run("continuum sweep-R --R 3:1:1").code == 2);
}

TEST_CASE("continuum CLI: flow writes profiles and root-found events to HDF5", "[continuum]") {
  const auto path = (std::filesystem::temp_directory_path() / "magpile_test_continuum_flow.h5").string();
  std::filesystem::remove(path);
  const auto r = run("continuum flow -q --json --output " + path +
                     " --set magnet.R=2 --set continuum.alpha=20 --set continuum.tilt_rate=10 --set continuum.t_end=0.3"
                     " --set continuum.cells=40 --set continuum.outputs=3");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  REQUIRE(j["events"].size() >= 1);
  CHECK(j["events"][0]["kind"] == "failure_onset");
  magpile::H5Reader h(path);
  std::vector<std::size_t> dims;
  const auto v = h.doubles("/flow/v", &dims);
  REQUIRE(dims.size() == 2);
  CHECK(dims[0] == 4);
  CHECK(dims[1] == 40);
  CHECK(h.attr_string("/flow/v", "units") == "m s^-1");
  const auto t = h.doubles("/events/time");
  CHECK(t.size() == j["events"].size());
  CHECK(t[0] == Approx(j["events"][0]["t_s"].get<double>()));
  CHECK(h.attr_string("/events/depth", "units") == "m");
  CHECK(h.attr_string("/", "kind") == "continuum.flow");
  std::filesystem::remove(path);
}

TEST_CASE("slip CLI: bad input exits 2 naming the field", "[continuum]") {
  const std::pair<const char*, const char*> cases[] = {
      {"--set continuum.height=-1", "continuum.height"}, {"--set continuum.alpha=90", "continuum.alpha"},
      {"--set continuum.cells=0", "continuum.cells"},    {"--set continuum.rtol=0", "continuum.rtol"},
      {"--set continuum.atol=-1e-9", "continuum.atol"},  {"--set continuum.feed_rate=-1e-3", "continuum.feed_rate"},
      {"--sweep R=3:1:1", "--sweep"},                    {"--times 0.2,0.1", "--times"},
      {"--set continuum.feed_rate=1e-3 --set continuum.tilt_rate=1", "continuum.tilt_rate"}};
  const auto path = (std::filesystem::temp_directory_path() / "magpile_test_slip_bad.h5").string();
  std::filesystem::remove(path);
  for (const auto& [args, field] : cases) {
    INFO(args);
    const auto r = run(std::string("slip -q --out ") + path + " " + args);
    CHECK(r.code == 2);
    CHECK(r.out.find(field) != std::string::npos);
    CHECK(!std::filesystem::exists(path));  // nothing written
  }
}

TEST_CASE("slip CLI: a fed column's stick-slip cycle in JSON and HDF5", "[continuum]") {
  const auto path = (std::filesystem::temp_directory_path() / "magpile_test_slip.h5").string();
  std::filesystem::remove(path);
  const auto r = run("slip -q --json --out " + path +
                     " --set magnet.R=2 --set continuum.alpha=20 --set continuum.height=10e-3 --set continuum.feed_rate=2e-4"
                     " --set continuum.static_hold=true --set continuum.cells=20 --set continuum.t_end=22.6 --times 10,22.6");
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  REQUIRE(j["flow"]["cycles"].size() == 1);
  const auto& c = j["flow"]["cycles"][0];
  CHECK(c["alpha_m_deg"].get<double>() > c["alpha_r_deg"].get<double>());
  CHECK(j["alpha_r_deg"].get<double>() == Approx(c["alpha_r_deg"].get<double>()));
  CHECK(j["alpha_r_from"] == "cycles");
  // Static part at the initial height: tan a_max = mu (1 + kappa R d / (H cos a_max)), mu = 0.5, H = 12.5 d.
  const double a = j["alpha_max_deg"].get<double>() * std::numbers::pi / 180;
  CHECK(std::tan(a) == Approx(0.5 * (1 + 0.4 * 2 / 12.5 / std::cos(a))).epsilon(1e-6));
  magpile::H5Reader h(path);
  CHECK(h.attr_string("/", "kind") == "continuum.slip");
  CHECK(h.doubles("/flow/time").size() == 3);  // t = 0 and the two --times
  CHECK(h.doubles("/flow/time")[1] == Approx(10.0));
  CHECK(h.attr_string("/cycles/alpha_m", "units") == "deg");
  CHECK(h.doubles("/cycles/alpha_m")[0] == Approx(c["alpha_m_deg"].get<double>()));
  CHECK(h.attr_string("/events/height", "units") == "m");
  CHECK(h.doubles("/static/margin").size() == 21);
  std::filesystem::remove(path);
}
