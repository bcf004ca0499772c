// A key that the study's [set] sets and a sweep sets again has one setting, the sweep's (studies/study_spec.hpp
// expand), and --only (studies/launch_helpers.hpp) selects by it.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "studies/launch_helpers.hpp"

using namespace magpile::studies;

TEST_CASE("study expand: a swept key that [set] sets too has one setting, the sweep's", "[study]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("magpile_expand_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto path = (dir / "s.toml").string();
  std::ofstream(path) << "[study]\nname = \"s\"\ncommand = [\"dem\", \"run\"]\npreset = \"3d\"\n"
                         "[set]\n\"magnet.R\" = 5\n\"time.duration\" = 1.0\n"
                         "[[sweeps]]\n\"magnet.mts_every\" = [1, 20]\n"
                         "[[sweeps]]\n\"magnet.R\" = [1.5]\n\"magnet.mts_every\" = [1]\n";
  const auto runs = expand(load_study(path), false);
  bool seen = false;
  for (const auto& r : runs) {
    std::size_t n = 0;
    std::string value;
    for (const auto& [k, v] : r.overrides)
      if (k == "magnet.R") {
        ++n;
        value = v;
      }
    CHECK(n == 1);
    if (r.id.find("magnet.R") != std::string::npos) {
      CHECK(value == "1.5");
      seen = true;
    } else {
      CHECK(value == "5");
    }
  }
  CHECK(seen);
  // --only selects by the value each run has: R = 1.5 picks the second sweep's point, R = 5 the first sweep's.
  RunnerOptions o;
  auto chosen = [&](const std::string& R) {
    o.only = {{"magnet.R", {R}}};
    std::size_t n = 0;
    for (const auto& r : runs)
      if (!r.is_base && detail::selected(o, r)) ++n;
    return n;
  };
  CHECK(chosen("1.5") == 1);
  CHECK(chosen("5") == 2);
  o.only = {{"walls.mu", {"0.5"}}};  // a key no run sets
  CHECK_FALSE(detail::selected(o, runs.front()));
  fs::remove_all(dir);
}
