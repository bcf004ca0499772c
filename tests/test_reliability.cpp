// [reliability] What a run leaves behind when things go wrong: a disk that refuses a write, a file
// corrupt in the middle, a second writer of the same output, a signal in the middle of a pile, a time
// step too long for the contacts, a grain that goes through the floor.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/output_file.hpp"
#include "core/stop_signals.hpp"
#include "particles/dem.hpp"
#include "particles/dem_io.hpp"
#include "particles/driver.hpp"
#include "test_dem_util.hpp"

using namespace magpile;
using namespace magpile::dem;
using magpile::dem::testing::config;
using magpile::dem::testing::params;
namespace fs = std::filesystem;

namespace {

// A fresh folder per test case, removed with everything in it.
struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / ("magpile-test-reliability-" + std::to_string(::getpid()) + "-" + name)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string operator/(const std::string& f) const { return (dir / f).string(); }
  std::size_t files() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator())); }
};

// Sets an environment variable for the lifetime of the object.
struct EnvVar {
  std::string name;
  EnvVar(std::string n, const std::string& v) : name(std::move(n)) { ::setenv(name.c_str(), v.c_str(), 1); }
  ~EnvVar() { ::unsetenv(name.c_str()); }
};

void write_sample(const std::string& path, std::size_t values) {
  H5Writer w(path, "test", nullptr);
  for (int g = 0; g < 8; ++g) w.dataset("/g" + std::to_string(g) + "/x", std::vector<double>(values, 1.0 + g), "1", "x");
  w.commit();
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a write the disk refuses is a RunError naming the path and errno, and leaves no file", "[reliability][h5]") {
  const Scratch s("diskfull");
  const std::string path = s / "out.h5";
  {
    const EnvVar full("MAGPILE_TEST_DISK_FULL_AFTER", "5000");
    const std::string msg = message_of([&] { write_sample(path, 20000); });
    CHECK_THAT(msg, Catch::Contains("'" + path + "'") && Catch::Contains("no space left on device"));
    CHECK_THROWS_AS(write_sample(path, 20000), RunError);
  }
  CHECK(s.files() == 0);  // neither the file nor its temporary
  write_sample(path, 20000);  // the same writer works once the disk has room
  CHECK(H5Reader(path).doubles("/g7/x").size() == 20000);
  CHECK(s.files() == 1);
}

TEST_CASE("an existing result is kept when its replacement cannot be written", "[reliability][h5]") {
  const Scratch s("keep");
  const std::string path = s / "out.h5";
  write_sample(path, 10);
  const auto before = fs::file_size(path);
  {
    const EnvVar full("MAGPILE_TEST_DISK_FULL_AFTER", "100");
    CHECK_THROWS_AS(write_sample(path, 20000), RunError);
  }
  CHECK(fs::file_size(path) == before);
  CHECK(H5Reader(path).doubles("/g0/x").size() == 10);
  CHECK(s.files() == 1);
}

TEST_CASE("a file corrupt in the middle is an input error that says so", "[reliability][h5]") {
  const Scratch s("corrupt");
  const std::string path = s / "c.h5";
  write_sample(path, 3000);
  // Break the signatures of the group structures (symbol-table nodes, B-trees, local heaps) in the
  // second half of the file, as a bad sector or a half-copied file would.
  std::string bytes;
  {
    std::ifstream f(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  int broken = 0;
  for (const char* sig : {"SNOD", "TREE", "HEAP"})
    for (auto at = bytes.find(sig, bytes.size() / 2); at != std::string::npos; at = bytes.find(sig, at + 4)) {
      bytes.replace(at, 4, "XXXX");
      ++broken;
    }
  REQUIRE(broken > 0);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  const std::string msg = message_of([&] {
    const H5Reader r(path);
    for (int g = 0; g < 8; ++g) r.doubles("/g" + std::to_string(g) + "/x");
  });
  CHECK_THAT(msg, Catch::Contains("corrupt") && Catch::Contains(path));
  CHECK_THROWS_AS(([&] {
                    const H5Reader r(path);
                    for (int g = 0; g < 8; ++g) r.doubles("/g" + std::to_string(g) + "/x");
                  })(),
                  InputError);
}

TEST_CASE("outputs are checked before the work: folder, existing file, unwritable place", "[reliability]") {
  const Scratch s("outputs");
  CHECK_THAT(message_of([&] { require_writable_output("--out", s.dir.string(), false); }), Catch::Contains("is a folder"));
  CHECK_THAT(message_of([&] { require_writable_output("--out", s / "none/x.h5", false); }), Catch::Contains("does not exist"));
  std::ofstream(s / "old.h5") << "a result";
  CHECK_THAT(message_of([&] { require_writable_output("--out", s / "old.h5", false); }), Catch::Contains("--force"));
  CHECK_NOTHROW(require_writable_output("--out", s / "old.h5", true));
  CHECK_NOTHROW(require_writable_output("--out", s / "new.h5", false));
  CHECK_THROWS_AS(require_writable_output("--out", "/sys/magpile-test.h5", false), InputError);  // no one may create files there
  CHECK_THAT(message_of([&] { require_not_input("--write", s / "old.h5", s / "old.h5"); }), Catch::Contains("is the input"));
  CHECK(s.files() == 1);  // the probes are gone
}

TEST_CASE("a second writer of the same output is refused while the first holds it", "[reliability]") {
  const Scratch s("lock");
  const std::string out = s / "run.h5";
  {
    const OutputLock first(out);
    CHECK_THAT(message_of([&] { const OutputLock second(out); }),
               Catch::Contains("being written by another magpile run") && Catch::Contains(std::to_string(::getpid())));
    // Another process is refused as well (flock locks belong to the open file, not the thread).
    const pid_t child = ::fork();
    if (child == 0) {
      try {
        const OutputLock second(out);
        ::_exit(0);
      } catch (const InputError&) {
        ::_exit(7);
      }
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    CHECK(WEXITSTATUS(status) == 7);
  }
  CHECK_FALSE(fs::exists(out + ".lock"));
  CHECK_NOTHROW(OutputLock(out));
}

TEST_CASE("temporaries of writers that died are removed, a live writer's kept", "[reliability]") {
  const Scratch s("stale");
  const std::string out = s / "run.h5.ckpt.h5";
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  std::ofstream(out + ".tmp-" + std::to_string(dead)) << "left by a killed run";
  std::ofstream(out + ".tmp-" + std::to_string(::getpid())) << "ours";
  std::ofstream(out + ".tmp-notapid") << "not a temporary of ours";
  remove_stale_temporaries(out);
  CHECK_FALSE(fs::exists(out + ".tmp-" + std::to_string(dead)));
  CHECK(fs::exists(out + ".tmp-" + std::to_string(::getpid())));
  CHECK(fs::exists(out + ".tmp-notapid"));
}

TEST_CASE("time steps above 0.4 of the contact time are refused, naming time.dt and the limit", "[reliability][timestep]") {
  // Table 2.1's step passes with room for both laws (2D Hertz, 3D linear).
  for (const char* preset : {"2d", "3d"}) {
    const auto c = DemConfig::from(params({}, preset));
    CHECK_NOTHROW(require_stable_time_step(c));
    CHECK(c.dt < 0.5 * time_step_limit(c).limit_s);
  }
  const std::string msg = message_of([] { require_stable_time_step(config({"time.dt=1e-2"})); });
  CHECK_THAT(msg, Catch::Contains("time.dt = 0.01 s") && Catch::Contains("1.69e-05 s") && Catch::Contains("Rayleigh"));
  // §4.2.5: the linear law was unstable at 1.3e-5 s, Hertz at 5e-5 s: both refused.
  CHECK_THROWS_WITH(require_stable_time_step(DemConfig::from(params({"time.dt=1.3e-5"}, "3d"))), Catch::Contains("pi sqrt(m*/k)"));
  CHECK_THROWS_AS(require_stable_time_step(config({"time.dt=5e-5"})), InputError);
  // Stiffer contacts shorten the limit: E 100x higher, T_R 10x shorter.
  CHECK_THROWS_AS(require_stable_time_step(config({"contact.E=1.5e9"})), InputError);
  CHECK_THROWS_WITH(run_pile(params({"time.dt=1"}), RunOptions{}), Catch::Contains("time.dt"));
}

TEST_CASE("a grain that goes through the floor is a blow-up naming the step and the grain", "[reliability][dem]") {
  auto cfg = config({"grain.diameter_sigma=0"});
  Container box;
  box.insertion = false;
  const double d = cfg.d_mean;
  {
    Simulation sim(cfg, box);
    sim.add_grain(10 * d, 0.6 * d, d);
    sim.grains().vy[0] = -100.0;  // 0.6 d per step: from 0.1 d above the floor to half a diameter below it
    sim.refresh();
    CHECK_THROWS_WITH(sim.step(), Catch::Contains("step 1") && Catch::Contains("grain id 0") && Catch::Contains("through the base"));
  }
  {
    Simulation sim(cfg, box);  // at a falling grain's speed it sticks where it lands
    sim.add_grain(10 * d, 0.6 * d, d);
    sim.grains().vy[0] = -1.0;
    sim.refresh();
    for (int k = 0; k < 100; ++k) sim.step();
    CHECK(sim.grains().fixed[0] == 1);
    CHECK(sim.grains().y[0] > 0.45 * d);
  }
}

TEST_CASE("a pile stopped by SIGTERM checkpoints a state that resumes bit for bit", "[reliability][dem]") {
  const std::string mts = GENERATE(as<std::string>{}, "magnet.mts_every=1", "magnet.mts_every=4");
  INFO(mts);
  const Scratch s("signal");
  const Params p = params({"container.length=8e-3", "insert.interval=150", "time.duration=0.03", "magnet.R=2",
                           "contact.tangential=static", "observables.every=100", "observables.skip_left=1",
                           "observables.skip_right=1", "observables.wait_for_outflow=false", "observables.snapshot_every=1000",
                           mts});
  RunOptions whole;
  whole.output = s / "whole.h5";
  whole.progress = false;
  run_pile(p, whole);

  RunOptions stopped = whole;
  stopped.output = s / "stopped.h5";
  stopped.checkpoint = s / "stopped.ckpt.h5";
  bool sent = false;  // once: a second SIGTERM takes its default action
  stopped.on_event = [&sent](const Simulation& sim, const Observer&, std::size_t) {
    if (sim.steps() > 2000 && !std::exchange(sent, true)) std::raise(SIGTERM);
  };
  int signo = 0;
  {
    const StopSignals polite;
    try {
      run_pile(p, stopped);
    } catch (const Interrupted& e) {
      signo = e.signo();
      CHECK_THAT(e.what(), Catch::Contains("SIGTERM") && Catch::Contains(stopped.checkpoint));
    }
  }
  CHECK(signo == SIGTERM);
  CHECK(Interrupted(SIGTERM, "").exit_code() == 143);
  REQUIRE(fs::exists(stopped.checkpoint));
  CHECK_FALSE(fs::exists(stopped.output));
  // Snapshots are written as they are taken: the stopped run kept the ones it reached (steps 1000, 2000).
  CHECK(fs::exists(s / "stopped.snap/000001.h5"));
  CHECK(fs::exists(s / "stopped.snap/000001.dump"));
  CHECK(fs::exists(s / "stopped.snap.xmf"));

  RunOptions resumed = stopped;
  resumed.on_event = nullptr;
  resumed.resume = stopped.checkpoint;
  run_pile(params_from_file(H5Reader(stopped.checkpoint), magpile::dem::testing::schema()), resumed);
  const H5Reader a(whole.output), b(resumed.output);
  CHECK(b.attr_int("/summary", "steps") == a.attr_int("/summary", "steps"));
  for (const char* k : {"/final/x", "/final/y", "/final/vx", "/final/omega", "/series/kinetic_energy"}) {
    INFO(k);
    const auto va = a.doubles(k), vb = b.doubles(k);
    REQUIRE(va.size() == vb.size());
    bool same = true;
    for (std::size_t i = 0; i < va.size(); ++i) same &= (va[i] == vb[i]) || (std::isnan(va[i]) && std::isnan(vb[i]));
    CHECK(same);
  }
  // Six snapshots (every 1000 of 6000 steps), each the same grains as the unbroken run's.
  CHECK_FALSE(fs::exists(s / "stopped.snap/000006.h5"));
  for (const char* k : {"000000.h5", "000002.h5", "000005.h5"}) {
    INFO(k);
    CHECK(H5Reader(s / ("whole.snap/" + std::string(k))).doubles("/xyz") == H5Reader(s / ("stopped.snap/" + std::string(k))).doubles("/xyz"));
  }
}
