// The results ledger (studies/ledger.hpp): parameter hashes, atomic appends that never replace a record,
// and `study run` end to end on a tiny study with realisations and base piles: every completed run gets a
// record, a rerun skips what the ledger holds (even with its run files gone), and a study whose parameters
// changed is refused before anything runs.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "studies/ledger.hpp"

using namespace magpile;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("magpile-test-ledger-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

int run_cli(const std::string& args, std::string& out, std::string& err) {
  const std::string base = "test_ledger." + std::to_string(::getpid());
  const int st = std::system((std::string(MAGPILE_BINARY) + " " + args + " >" + base + ".out 2>" + base + ".err").c_str());
  auto slurp = [](const std::string& f) {
    std::ifstream e(f);
    std::stringstream ss;
    ss << e.rdbuf();
    std::remove(f.c_str());
    return ss.str();
  };
  out = slurp(base + ".out");
  err = slurp(base + ".err");
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::size_t count_records(const fs::path& dir) {
  std::size_t n = 0;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".json";
  return n;
}

void write_study(const fs::path& f, double duration) {
  std::ofstream(f) << "[study]\nname = \"tiny\"\ncommand = [\"dem\", \"run\"]\nrealisations = 2\n"
                   << "[base]\nset = { \"time.duration\" = 0.4 }\n"
                   << "[set]\n\"container.length\" = 8e-3\n\"time.duration\" = " << duration << "\n\"insert.interval\" = 1000\n"
                   << "\"observables.wait_for_outflow\" = false\n"
                   << "[sweep]\n\"magnet.R\" = [0, 3]\n[aggregate]\nx = \"magnet.R\"\ncolumns = [\"/repose@alpha_mean_deg\"]\n";
}

}  // namespace

TEST_CASE("ledger: parameter hashes name the values, not the docs", "[ledger]") {
  const nlohmann::json a = {{"magnet.R", {{"value", 5.0}, {"unit", ""}, {"doc", "cohesion"}}}, {"time.dt", {{"value", 5e-6}}}};
  nlohmann::json b = a;
  b["magnet.R"]["doc"] = "reworded";
  CHECK(studies::parameter_hash(studies::parameter_values(a)) == studies::parameter_hash(studies::parameter_values(b)));
  b["magnet.R"]["value"] = 5.5;
  CHECK(studies::parameter_hash(studies::parameter_values(a)) != studies::parameter_hash(studies::parameter_values(b)));
  // A continued run's hash depends on the pile it continues.
  const auto v = studies::parameter_values(a);
  CHECK(studies::parameter_hash(v, "1111") != studies::parameter_hash(v, "2222"));
  CHECK(studies::parameter_hash(v).size() == 16);
}

TEST_CASE("ledger: a parameter added since a record was made matches only where the run leaves it at its default", "[ledger]") {
  const nlohmann::json recorded = {{"magnet.R", 5.0}};
  const nlohmann::json now = {{"magnet.R", 5.0}, {"rolling.mu", 0.0}};
  CHECK(studies::same_parameters(recorded, now, {{"magnet.R", "5"}}));
  CHECK_FALSE(studies::same_parameters(recorded, now, {{"magnet.R", "5"}, {"rolling.mu", "0"}}));
  CHECK_FALSE(studies::same_parameters({{"magnet.R", 4.0}}, now, {}));
}

TEST_CASE("ledger: appends are atomic and never replace a record", "[ledger]") {
  const fs::path d = scratch("append");
  const studies::Ledger L(d);
  const nlohmann::json rec = {{"study", "s"}, {"run_id", "magnet.R_1.r0"}, {"param_hash", "abc"}, {"value", 1}};
  CHECK(L.append(rec));
  nlohmann::json other = rec;
  other["value"] = 2;
  CHECK_FALSE(L.append(other));  // the first record stays
  REQUIRE(L.find("s", "magnet.R_1.r0"));
  CHECK((*L.find("s", "magnet.R_1.r0"))["value"] == 1);
  CHECK(L.append({{"study", "s"}, {"run_id", "magnet.R_0.r0"}, {"param_hash", "abd"}}));
  const auto all = L.records("s");
  REQUIRE(all.size() == 2);
  CHECK(all[0]["run_id"] == "magnet.R_0.r0");  // sorted by run id
  for (const auto& e : fs::directory_iterator(d / "s")) CHECK(e.path().string().find(".tmp-") == std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("ledger: study run records, skips and refuses", "[ledger][study]") {
  const fs::path dir = scratch("study");
  const fs::path f = dir / "tiny.toml";
  write_study(f, 0.3);
  const fs::path ledger = dir / "ledger";
  const std::string args = "study run '" + f.string() + "' --jobs 2 --no-plot --json --out '" + dir.string() + "' --ledger '" + ledger.string() + "'";
  std::string out, err;
  REQUIRE(run_cli(args, out, err) == 0);
  auto j = nlohmann::json::parse(out);
  CHECK(j["recorded"].size() == 6);  // 2 base piles + 2 points x 2 realisations
  CHECK(count_records(ledger / "tiny") == 6);
  const auto rec = studies::Ledger(ledger).find("tiny", "magnet.R_3.r1");
  REQUIRE(rec);
  CHECK((*rec)["protocol"]["kind"] == "continued");
  CHECK((*rec)["protocol"]["base_run"] == "base.r1");
  CHECK((*rec)["seed"] == 2);  // seed0 = 1, realisation 1
  CHECK((*rec)["swept"]["magnet.R"] == 3.0);
  CHECK((*rec)["provenance"]["git_commit"].is_string());
  CHECK((*rec)["observables"].contains("alpha_r_deg"));
  CHECK((*rec)["profiles"]["depth_d"].is_array());
  CHECK((*rec)["cost"]["cpu_s"].get<double>() > 0);
  // The ensemble of the aggregate: two realisations per point.
  bool found = false;
  for (const auto& p : j["aggregate"]["ensemble"]["points"])
    if (p["point"] == "magnet.R_3") {
      found = true;
      CHECK(p["realisations"] == 2);
    }
  CHECK(found);

  // Rerun: nothing runs, nothing is recorded twice.
  REQUIRE(run_cli(args, out, err) == 0);
  j = nlohmann::json::parse(out);
  CHECK(j["ran"] == 0);
  CHECK(j["recorded"].empty());
  // With the run files gone the ledger alone says the runs are done.
  for (const char* id : {"magnet.R_0.r0", "magnet.R_3.r0", "magnet.R_0.r1", "magnet.R_3.r1"}) fs::remove(dir / "tiny" / (std::string(id) + ".h5"));
  REQUIRE(run_cli(args, out, err) == 0);
  j = nlohmann::json::parse(out);
  CHECK(j["ran"] == 0);
  CHECK(j["in_ledger"].size() == 4);

  // A changed duration: refused before anything runs, naming the record and both hashes.
  write_study(f, 0.35);
  CHECK(run_cli(args, out, err) == 2);
  CHECK(err.find("other parameters") != std::string::npos);
  CHECK(err.find("nothing was run") != std::string::npos);
  CHECK(count_records(ledger / "tiny") == 6);
  fs::remove_all(dir);
}

TEST_CASE("study run: one job runs realisation by realisation, each base pile's points before the next base pile", "[ledger][study]") {
  const fs::path dir = scratch("order");
  const fs::path f = dir / "tiny.toml";
  write_study(f, 0.2);
  const fs::path ledger = dir / "ledger";
  std::string out, err;
  REQUIRE(run_cli("study run '" + f.string() + "' --jobs 1 --no-plot --json --out '" + dir.string() + "' --ledger '" + ledger.string() + "'", out,
                  err) == 0);
  const auto j = nlohmann::json::parse(out);
  // recorded lists the runs as they finished: with one job, the order they ran in.
  const std::vector<std::string> order = j["recorded"].get<std::vector<std::string>>();
  CHECK(order == std::vector<std::string>{"base.r0", "magnet.R_0.r0", "magnet.R_3.r0", "base.r1", "magnet.R_0.r1", "magnet.R_3.r1"});
  fs::remove_all(dir);
}
