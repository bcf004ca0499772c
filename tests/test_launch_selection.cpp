// --only selects the points by the value each run has (studies/launch_helpers.hpp): a key that the study's
// [set] sets and a sweep sets again has the sweep's value, as the command line's later --set wins.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "studies/launch_helpers.hpp"

using namespace magpile::studies;

TEST_CASE("study run --only selects a point by its last setting of the key, not the study's [set] value", "[study]") {
  RunPoint r;
  r.overrides = {{"magnet.R", "5"}, {"container.width", "0.008"}, {"magnet.R", "1.5"}, {"magnet.mts_every", "1"}};
  RunnerOptions o;
  o.only = {{"magnet.R", {"1.5"}}};
  CHECK(detail::selected(o, r));
  o.only = {{"magnet.R", {"5"}}};
  CHECK_FALSE(detail::selected(o, r));
  o.only = {{"magnet.R", {"0", "1.5"}}, {"container.width", {"8e-3"}}};
  CHECK(detail::selected(o, r));
  o.only = {{"walls.mu", {"0.5"}}};  // a key the run does not set
  CHECK_FALSE(detail::selected(o, r));
  r.is_base = true;  // base piles are selected through the points that continue them
  CHECK(detail::selected(o, r));
}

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
  fs::remove_all(dir);
}
