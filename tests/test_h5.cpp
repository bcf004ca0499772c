// HDF5 layer: round trip, units and parameter attributes, atomic writes, unreadable files.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/common_params.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"

using namespace magpile;

TEST_CASE("HDF5 files round-trip data, units and the full parameter set", "[h5]") {
  ParamSchema s;
  declare_common_parameters(s);
  Params p(s);
  p.set_text("magnet.R", "5");
  const std::string path = "test_h5_roundtrip.h5";
  {
    H5Writer w(path, "test", &p);
    w.dataset("/a/b/x", {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}, {2, 3}, "m", "a 2x3 array");
    w.dataset_int("/a/n", {7, 8}, {2}, "1", "counts");
    w.attr("/a", "note", "hello");
    CHECK_FALSE(std::filesystem::exists(path));  // nothing under the final name before commit
    w.commit();
  }
  REQUIRE(std::filesystem::exists(path));
  H5Reader r(path);
  std::vector<std::size_t> dims;
  const auto x = r.doubles("/a/b/x", &dims);
  CHECK(dims == std::vector<std::size_t>{2, 3});
  CHECK(x[5] == 6.0);
  CHECK(r.ints("/a/n")[1] == 8);
  CHECK(r.attr_string("/a/b/x", "units") == "m");
  CHECK(r.attr_string("/a", "note") == "hello");
  CHECK(r.attr_int("/", "schema_version") == kHdf5SchemaVersion);
  CHECK(r.attr_string("/", "kind") == "test");
  CHECK(r.attr_double("/parameters", "magnet.R") == 5.0);
  CHECK(r.attr_double("/parameters", "grain.diameter") == 0.8e-3);
  CHECK(r.attr_string("/parameters/units", "grain.diameter") == "m");
  CHECK(r.attr_string("/parameters", "walls.model") == "none");
  CHECK(r.parameters_json()["grain.density"]["value"] == 7500.0);
  CHECK_FALSE(r.exists("/a/missing"));
  CHECK_THROWS_AS(r.doubles("/a/missing"), InputError);
  std::remove(path.c_str());
}

TEST_CASE("an uncommitted writer leaves nothing behind, unreadable files are input errors", "[h5]") {
  const std::string path = "test_h5_abandoned.h5";
  {
    H5Writer w(path, "test", nullptr);
    w.dataset("/x", {1.0}, "1", "x");
  }  // destroyed without commit, as after an exception
  CHECK_FALSE(std::filesystem::exists(path));
  for (const auto& e : std::filesystem::directory_iterator("."))
    CHECK(e.path().filename().string().rfind("test_h5_abandoned.h5.tmp", 0) != 0);

  CHECK_THROWS_AS(H5Reader("does_not_exist.h5"), InputError);
  {
    std::ofstream f("test_h5_garbage.h5");
    f << "not an hdf5 file";
  }
  CHECK_THROWS_AS(H5Reader("test_h5_garbage.h5"), InputError);
  std::remove("test_h5_garbage.h5");
  // A truncated real file.
  {
    H5Writer w("test_h5_trunc.h5", "test", nullptr);
    w.dataset("/x", std::vector<double>(20000, 1.0), "1", "x");
    w.commit();
  }
  std::filesystem::resize_file("test_h5_trunc.h5", 4000);
  CHECK_THROWS_AS(([] { H5Reader r("test_h5_trunc.h5"); r.doubles("/x"); })(), InputError);
  std::remove("test_h5_trunc.h5");
  CHECK_THROWS_AS(H5Writer("/nonexistent-dir/x.h5", "test", nullptr), InputError);
}
