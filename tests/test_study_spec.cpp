// Study files (studies/study_spec.hpp): the initial pile a study's runs start from — a run of the study
// (which then runs first), a file in the output folder or a path — and the errors that name the field
// and value when it is none of those; the runner refuses before starting anything.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <sys/wait.h>

#include <algorithm>
#include <csignal>

#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/errors.hpp"
#include "core/common_params.hpp"
#include "core/h5.hpp"
#include "core/params.hpp"
#include "particles/dem_params.hpp"
#include "studies/study_spec.hpp"

using namespace magpile;
namespace fs = std::filesystem;

namespace {

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("magpile-test-study-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string write_study(const fs::path& dir, const std::string& study_extra, const std::string& fast_extra = "") {
  const fs::path f = dir / "s.toml";
  std::ofstream(f) << "[study]\nname = \"s\"\ncommand = [\"dem\", \"run\"]\n" << study_extra
                   << "\n[sweep]\n\"magnet.R\" = [0, 5]\n[fast]\nsweep = { \"magnet.R\" = [0, 2] }\n" << fast_extra << "\n";
  return f.string();
}

// A minimal file of the given kind, with or without a final configuration.
void write_pile(const fs::path& f, const std::string& kind, bool with_final) {
  H5Writer w(f.string(), kind, nullptr);
  if (with_final) w.dataset("/final/x", {1e-3, 2e-3}, "m", "x");
  else w.dataset("/other", {1.0}, "1", "x");
  w.commit();
}

int run_cli(const std::string& args, std::string& err) {
  const std::string err_file = "test_study_spec." + std::to_string(::getpid()) + ".stderr";
  const int st = std::system((std::string(MAGPILE_BINARY) + " " + args + " >/dev/null 2>" + err_file).c_str());
  std::ifstream e(err_file);
  std::stringstream ss;
  ss << e.rdbuf();
  err = ss.str();
  std::remove(err_file.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// A study file of dem-run piles with one realisation, loaded; and a stand-in run file with the given
// resolved parameters and one grain (what reuse looks at).
studies::StudySpec pile_study(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / (name + ".toml")) << "[study]\nname = \"" << name << "\"\ncommand = [\"dem\", \"run\"]\nrealisations = 1\n" << text;
  return studies::load_study((dir / (name + ".toml")).string());
}

std::string stand_in_run(const fs::path& out, const std::string& study, const std::string& id, const nlohmann::json& values) {
  fs::create_directories(out / study);
  const fs::path f = out / study / (id + ".h5");
  H5Writer w(f.string(), "dem.run", nullptr);
  w.group("/parameters");
  for (const auto& [k, v] : values.items())
    if (v.is_string()) w.attr("/parameters", k, v.get<std::string>());
    else w.attr("/parameters", k, v.get<double>());
  w.dataset("/final/x", {1e-3}, "m", "x");
  w.commit();
  return f.string();
}

const studies::RunPoint& run_named(const std::vector<studies::RunPoint>& rs, const std::string& id) {
  return *std::find_if(rs.begin(), rs.end(), [&](const auto& x) { return x.id == id; });
}

}  // namespace

TEST_CASE("study initial pile: one of the study's runs, a file in the output folder, or a path", "[study]") {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  fs::create_directories(out);

  SECTION("a run of the study: it grows the pile, the others start from its file") {
    const auto s = studies::load_study(write_study(dir, "initial = \"magnet.R_0\""));
    CHECK(s.initial == "magnet.R_0");
    const auto ini = studies::resolve_initial(s, false, out.string());
    REQUIRE(ini);
    CHECK(ini->run_id == "magnet.R_0");
    CHECK(ini->path == (out / "magnet.R_0.h5").string());
    // The fast mode's runs have the same id for R = 0; ".h5" may be written.
    const auto s2 = studies::load_study(write_study(dir, "initial = \"magnet.R_0.h5\""));
    CHECK(studies::resolve_initial(s2, true, out.string())->run_id == "magnet.R_0");
  }
  SECTION("[fast] initial replaces it; an empty one removes it") {
    const auto s = studies::load_study(write_study(dir, "initial = \"magnet.R_0\"", "initial = \"\""));
    CHECK(s.fast_initial_given);
    CHECK_FALSE(studies::resolve_initial(s, true, out.string()));
    CHECK(studies::resolve_initial(s, false, out.string()));
  }
  SECTION("no initial: none") {
    CHECK_FALSE(studies::resolve_initial(studies::load_study(write_study(dir, "")), false, out.string()));
  }
  SECTION("a file in the output folder, with or without .h5, or a path") {
    write_pile(out / "grown.h5", "dem.run", true);
    auto s = studies::load_study(write_study(dir, "initial = \"grown\""));
    auto ini = studies::resolve_initial(s, false, out.string());
    REQUIRE(ini);
    CHECK(ini->run_id.empty());
    CHECK(fs::equivalent(ini->path, out / "grown.h5"));
    CHECK(fs::path(ini->path).is_absolute());
    s = studies::load_study(write_study(dir, "initial = \"" + (out / "grown.h5").string() + "\""));
    CHECK(fs::equivalent(studies::resolve_initial(s, false, (dir / "elsewhere").string())->path, out / "grown.h5"));
  }
  SECTION("a missing file: InputError naming the field, the value and where it looked") {
    const auto s = studies::load_study(write_study(dir, "initial = \"grown-pile.h5\""));
    try {
      studies::resolve_initial(s, false, out.string());
      FAIL("no error");
    } catch (const InputError& e) {
      const std::string m = e.what();
      CHECK(m.find("[study] initial = 'grown-pile.h5'") != std::string::npos);
      CHECK(m.find("neither a run of this study") != std::string::npos);
      CHECK(m.find((out / "grown-pile.h5").string()) != std::string::npos);
    }
  }
  SECTION("a file that is not a DEM pile run") {
    write_pile(out / "notpile.h5", "coupling.paired", true);
    write_pile(out / "nofinal.h5", "dem.run", false);
    for (const char* n : {"notpile", "nofinal"}) {
      const auto s = studies::load_study(write_study(dir, std::string("initial = \"") + n + "\""));
      CHECK_THROWS_WITH(studies::resolve_initial(s, false, out.string()), Catch::Contains("is not a DEM pile run"));
    }
  }
  SECTION("not a string, or a command other than dem run") {
    CHECK_THROWS_WITH(studies::load_study(write_study(dir, "initial = 3")), Catch::Contains("[study] initial must be a string"));
    const fs::path f = dir / "c.toml";
    std::ofstream(f) << "[study]\nname = \"c\"\ncommand = [\"continuum\", \"sweep-R\"]\ninitial = \"x\"\n";
    CHECK_THROWS_WITH(studies::resolve_initial(studies::load_study(f.string()), false, out.string()),
                      Catch::Contains("needs command = [\"dem\", \"run\"]"));
  }
  SECTION("the runner stops before any run: exit 2, the field named") {
    const auto file = write_study(dir, "initial = \"no-such-pile\"");
    std::string err;
    CHECK(run_cli("study run '" + file + "' --no-plot --out '" + out.string() + "'", err) == 2);
    CHECK(err.find("initial = 'no-such-pile'") != std::string::npos);
    CHECK_FALSE(fs::exists(out / "s" / "magnet.R_0.h5"));
    CHECK_FALSE(fs::exists(out / "s" / "magnet.R_0.log"));
  }
  fs::remove_all(dir);
}

TEST_CASE("study plot script: a plot_*.py file beside the study file, or a refusal that names it", "[study]") {
  const fs::path dir = scratch() / "plot";
  fs::create_directories(dir);
  std::ofstream(dir / "plot_mine.py") << "# draws nothing\n";
  const auto s = studies::load_study(write_study(dir, "", "[plot]\nscript = \"plot_mine.py\""));
  CHECK(s.plot.at("script") == "plot_mine.py");
  for (const char* bad : {"plot_absent.py", "../plot_mine.py", "mine.py", "plot_mine.sh"})
    CHECK_THROWS_WITH(studies::load_study(write_study(dir, "", std::string("[plot]\nscript = \"") + bad + "\"")),
                      Catch::Contains(std::string("plot.script = '") + bad + "'"));
  fs::remove_all(dir);
}

TEST_CASE("study initial pile end to end: the R = 0 run grows the pile, the R > 0 run continues from it", "[study]") {
  const fs::path dir = scratch();
  const fs::path f = dir / "grow.toml";
  std::ofstream(f) << "[study]\nname = \"grow\"\ncommand = [\"dem\", \"run\"]\ninitial = \"magnet.R_0\"\n"
                   << "[set]\n\"container.length\" = 10e-3\n\"time.duration\" = 0.5\n\"insert.interval\" = 1000\n"
                   << "[sweep]\n\"magnet.R\" = [0, 2]\n[aggregate]\nx = \"magnet.R\"\ncolumns = [\"/repose@alpha_mean_deg\"]\n";
  std::string err;
  REQUIRE(run_cli("study run '" + f.string() + "' --jobs 2 --no-plot --out '" + dir.string() + "'", err) == 0);
  const fs::path d = dir / "grow";
  auto grains = [](const fs::path& p, double& in_minus_out) {
    const H5Reader r(p.string());
    in_minus_out = double(r.attr_int("/summary", "inserted") - r.attr_int("/summary", "removed"));
    return double(r.doubles("/final/x").size());
  };
  double net0 = 0, net2 = 0;
  const double n0 = grains(d / "magnet.R_0.h5", net0), n2 = grains(d / "magnet.R_2.h5", net2);
  // Grown from empty: every grain present was inserted. Continued: the grown pile's grains come on top.
  CHECK(n0 == net0);
  CHECK(n2 > net2 + 0.5 * n0);
  const H5Reader s((d / "summary.h5").string());
  CHECK(s.attr_string("/", "initial") == "magnet.R_0");
  fs::remove_all(dir);
}

TEST_CASE("study reuse: a run completed by another study with the same parameters is linked, not run", "[study]") {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  auto study = [&](const std::string& name, const std::string& extra, const std::string& duration, const std::string& sweep) {
    const fs::path f = dir / (name + ".toml");
    std::ofstream(f) << "[study]\nname = \"" << name << "\"\ncommand = [\"dem\", \"run\"]\n" << extra
                     << "\n[set]\n\"time.duration\" = " << duration << "\n[sweep]\n\"magnet.R\" = " << sweep << "\n";
    return f.string();
  };
  // What `magpile dem run` records: the kind and every parameter under /parameters.
  auto pile = [&](const std::string& study_name, const std::string& id, double R, double duration) {
    fs::create_directories(out / study_name);
    const fs::path f = out / study_name / (id + ".h5");
    H5Writer w(f.string(), "dem.run", nullptr);
    w.group("/parameters");
    w.attr("/parameters", "magnet.R", R);
    w.attr("/parameters", "time.duration", duration);
    w.attr("/parameters", "grain.diameter", 0.8e-3);  // the summary records the grain size
    w.dataset("/final/x", {1e-3}, "m", "x");
    w.commit();
    return f.string();
  };
  study("a", "", "0.5", "[0, 5]");
  const auto b = studies::load_study(study("b", "reuse = [\"a\"]", "5e-1", "[0, 2]"));
  REQUIRE(b.reuse == std::vector<std::string>{"a"});
  const auto runs = studies::expand(b, false);
  REQUIRE(runs.size() == 2);
  CHECK_FALSE(studies::reusable_run(b, runs[0], false, out.string()));  // a has not run yet
  const std::string made = pile("a", "magnet.R_0", 0.0, 0.5);
  CHECK(studies::reusable_run(b, runs[0], false, out.string())->file == made);  // 0.5 and 5e-1 are the same number
  CHECK_FALSE(studies::reusable_run(b, runs[1], false, out.string()));   // R = 2 is not a run of a
  CHECK_FALSE(studies::reusable_run(b, runs[0], true, out.string()));    // the fast mode looks in a-fast

  // A file made by an older a (another duration) is not this run.
  pile("a", "magnet.R_0", 0.0, 0.6);
  CHECK_FALSE(studies::reusable_run(b, runs[0], false, out.string()));
  pile("a", "magnet.R_0", 0.0, 0.5);
  // Different shared parameters, or a continued pile, make different runs.
  const auto c = studies::load_study(study("c", "reuse = [\"a\"]", "0.7", "[0]"));
  CHECK_FALSE(studies::reusable_run(c, studies::expand(c, false)[0], false, out.string()));
  const auto d = studies::load_study(study("d", "reuse = [\"a\"]\ninitial = \"magnet.R_0\"", "0.5", "[0]"));
  CHECK_FALSE(studies::reusable_run(d, studies::expand(d, false)[0], false, out.string()));

  // Errors name the field and value.
  const auto e = studies::load_study(study("e", "reuse = [\"nosuch\"]", "0.5", "[0]"));
  CHECK_THROWS_WITH(studies::reusable_run(e, studies::expand(e, false)[0], false, out.string()),
                    Catch::Contains("reuse = 'nosuch'") && Catch::Contains("nosuch.toml"));
  CHECK_THROWS_WITH(studies::load_study(study("f", "reuse = [\"f\"]", "0.5", "[0]")), Catch::Contains("the study itself"));
  CHECK_THROWS_WITH(studies::load_study(study("g", "reuse = \"a\"", "0.5", "[0]")), Catch::Contains("[study] reuse must be a list"));

  // Through the runner: b's R = 0 run is linked (the same file), only R = 2 would run; with the sweep
  // narrowed to R = 0 nothing runs.
  const std::string b0 = study("b", "reuse = [\"a\"]", "0.5", "[0]");
  std::string err;
  const int rc = run_cli("study run '" + b0 + "' --no-plot --out '" + out.string() + "'", err);
  INFO(err);
  REQUIRE(rc == 0);
  CHECK(fs::equivalent(out / "b" / "magnet.R_0.h5", out / "a" / "magnet.R_0.h5"));
  fs::remove_all(dir);
}

// The parameters a run resolves to, as `magpile` resolves them: the preset's defaults under the overrides.
nlohmann::json resolved(const std::string& /*preset*/, const std::vector<std::pair<std::string, std::string>>& sets) {
  nlohmann::json v{{"contact.normal", "hertz"}, {"magnet.R", 0.0}, {"time.duration", 1.0}, {"sim.seed", 1.0}};
  for (const auto& [k, x] : sets) v[k] = k == "contact.normal" ? nlohmann::json(x) : nlohmann::json(std::stod(x));
  return v;
}

TEST_CASE("study reuse: a base pile and the points continuing it are shared by their parameters, not their ids", "[study]") {
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  auto write = [&](const std::string& name, const std::string& text) { return pile_study(dir, name, text); };
  // p: one base pile grown at R = 0, continued at R = 0 and 2 (fig4_5's shape). q: a base pile per contact law
  // (fig4_6_9's shape): its Hertz base pile and points are p's under other ids.
  const auto p = write("p", "[base]\nset = { \"time.duration\" = 3.0 }\n[sweep]\n\"magnet.R\" = [0, 2]\n");
  const auto q = write("q", "reuse = [\"p\"]\n[base]\nper = [\"contact.normal\"]\nset = { \"time.duration\" = 3.0 }\n"
                            "[sweep]\n\"contact.normal\" = [\"hertz\", \"linear\"]\n\"magnet.R\" = [2]\n");
  auto pile = [&](const std::string& id, const nlohmann::json& values) { return stand_in_run(out, "p", id, values); };
  const auto prun = studies::expand(p, false), qrun = studies::expand(q, false);
  const auto& find = run_named;
  const auto pbase = find(prun, "base.r0"), p2 = find(prun, "magnet.R_2.r0");
  const auto qhertz = find(qrun, "base_contact.normal_hertz.r0"), qlinear = find(qrun, "base_contact.normal_linear.r0");
  const auto q2 = find(qrun, "contact.normal_hertz_magnet.R_2.r0"), q2lin = find(qrun, "contact.normal_linear_magnet.R_2.r0");
  const std::string base_file = pile("base.r0", resolved("", pbase.overrides)), point_file = pile("magnet.R_2.r0", resolved("", p2.overrides));

  // The Hertz base pile is p's (Hertz is the default p leaves unset); the linear one is no run of p.
  const auto shared = studies::reusable_run(q, qhertz, false, out.string(), resolved);
  REQUIRE(shared);
  CHECK(shared->study == "p");
  CHECK(shared->run_id == "base.r0");
  CHECK(shared->file == base_file);
  CHECK_FALSE(studies::reusable_run(q, qlinear, false, out.string(), resolved));
  // Without the resolved parameters only equal override sets are the same run: q names contact.normal, p does not.
  CHECK_FALSE(studies::reusable_run(q, qhertz, false, out.string()));
  // A point is shared only where its base pile is: it continues that pile.
  CHECK_FALSE(studies::reusable_run(q, q2, false, out.string(), resolved));
  const std::map<std::string, studies::SharedRun> bases{{qhertz.id, studies::SharedRun(*shared)}};
  const auto point = studies::reusable_run(q, q2, false, out.string(), resolved, bases);
  REQUIRE(point);
  CHECK(point->file == point_file);
  CHECK_FALSE(studies::reusable_run(q, q2lin, false, out.string(), resolved, bases));
  // A base pile shared with another of p's runs (here its R = 2 point, which is no base) does not make q's
  // point p's.
  const std::map<std::string, studies::SharedRun> wrong{{qhertz.id, studies::SharedRun{"p", "magnet.R_0.r0", base_file}}};
  CHECK_FALSE(studies::reusable_run(q, q2, false, out.string(), resolved, wrong));
  fs::remove_all(dir);
}

TEST_CASE("study reuse: a point is shared from a study that shares the same base pile from a third", "[study]") {
  // p grows the base pile (mts3d_check's shape); q shares it under its own id and continues it at R = 2
  // (horizontal_field's); r shares the base from p and finds its R = 2 point in q (dip3d's).
  const fs::path dir = scratch();
  const fs::path out = dir / "out";
  auto write = [&](const std::string& name, const std::string& text) { return pile_study(dir, name, text); };
  const auto p = write("p", "[base]\nset = { \"time.duration\" = 3.0 }\n[sweep]\n\"magnet.R\" = [0]\n");
  const auto q = write("q", "reuse = [\"p\"]\n[base]\nper = [\"contact.normal\"]\nset = { \"time.duration\" = 3.0 }\n"
                            "[sweep]\n\"contact.normal\" = [\"hertz\"]\n\"magnet.R\" = [2]\n");
  const auto r = write("r", "reuse = [\"p\", \"q\"]\n[base]\nset = { \"time.duration\" = 3.0 }\n[sweep]\n\"magnet.R\" = [2]\n");
  auto pile = [&](const std::string& study, const std::string& id, const nlohmann::json& values) { return stand_in_run(out, study, id, values); };
  const auto& find = run_named;
  const auto prun = studies::expand(p, false), qrun = studies::expand(q, false), rrun = studies::expand(r, false);
  const std::string base_file = pile("p", "base.r0", resolved("", find(prun, "base.r0").overrides));
  fs::create_directories(out / "q");
  fs::create_hard_link(base_file, out / "q" / "base_contact.normal_hertz.r0.h5");  // q's base is p's pile
  const auto q2 = find(qrun, "contact.normal_hertz_magnet.R_2.r0");
  const std::string q_point = pile("q", q2.id, resolved("", q2.overrides));
  const auto rbase = find(rrun, "base.r0"), r2 = find(rrun, "magnet.R_2.r0");
  const std::map<std::string, studies::SharedRun> bases{{rbase.id, studies::SharedRun{"p", "base.r0", base_file}}};
  const auto shared = studies::reusable_run(r, r2, false, out.string(), resolved, bases);
  REQUIRE(shared);
  CHECK(shared->study == "q");
  CHECK(shared->file == q_point);
  // q's base a pile of its own (another file, same parameters): q's point continues another pile, not shared.
  fs::remove(out / "q" / "base_contact.normal_hertz.r0.h5");
  pile("q", "base_contact.normal_hertz.r0", resolved("", find(prun, "base.r0").overrides));
  CHECK_FALSE(studies::reusable_run(r, r2, false, out.string(), resolved, bases));
  fs::remove_all(dir);
}

TEST_CASE("study files: a vector parameter (the field direction) of a run or checkpoint is its sweep value", "[study]") {
  ParamSchema schema;
  declare_common_parameters(schema);
  dem::declare_dem_parameters(schema);
  const Params p = Params::resolve(schema, std::string("3d"), std::nullopt, {"magnet.field_direction=1,0,0", "magnet.R=1.5"});
  const std::string f = (scratch() / "field.h5").string();
  {
    H5Writer w(f, "dem.checkpoint", &p);
    w.commit();
  }
  studies::RunPoint run;
  run.overrides = {{"magnet.field_direction", "1,0,0"}, {"magnet.R", "1.5"}};
  CHECK(studies::records_run(f, run, "dem.checkpoint"));
  run.overrides[0].second = "0,0,1";
  CHECK_FALSE(studies::records_run(f, run, "dem.checkpoint"));
  // Read as one number, a vector attribute is refused (it would overrun the number).
  CHECK_THROWS_AS(H5Reader(f).attr_double("/parameters", "magnet.field_direction"), InputError);
  CHECK(H5Reader(f).attr_doubles("/parameters", "magnet.field_direction") == std::vector<double>{1, 0, 0});
  fs::remove_all(scratch());
}

namespace {
// `magpile study run <study> --no-plot --out <out> [extra]` in its own process group, killed (runner and run)
// once `ckpt` exists (at most 2 minutes); whether it does.
bool run_study_until_checkpoint(const fs::path& study, const fs::path& out, const fs::path& ckpt, const std::vector<std::string>& extra = {}) {
  const pid_t pid = ::fork();
  if (pid < 0) return false;
  if (pid == 0) {
    ::setsid();
    const std::string bin = MAGPILE_BINARY;
    std::vector<std::string> args{bin, "study", "run", study.string(), "--no-plot", "--out", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
  for (int i = 0; i < 12000 && !fs::exists(ckpt); ++i) ::usleep(10000);
  ::kill(-pid, SIGKILL);
  int st = 0;
  ::waitpid(pid, &st, 0);
  return fs::exists(ckpt);
}

// What a second `study run` (to completion, --json) printed.
std::string run_study_json(const fs::path& study, const fs::path& out, const fs::path& json, const std::string& extra = "") {
  const std::string cmd = std::string(MAGPILE_BINARY) + " study run '" + study.string() + "' --no-plot --json --out '" + out.string() +
                          "'" + extra + " > '" + json.string() + "' 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) return "";
  std::ifstream in(json);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("study resume: a run killed with its study continues from its checkpoint", "[study]") {
  const fs::path dir = scratch();
  const fs::path f = dir / "k.toml";
  std::ofstream(f) << "[study]\nname = \"k\"\ncommand = [\"dem\", \"run\"]\n"
                   << "[set]\n\"container.length\" = 10e-3\n\"time.duration\" = 1.5\n\"insert.interval\" = 1000\n"
                   << "\"checkpoint.every\" = 20000\n[sweep]\n\"magnet.R\" = [0]\n";
  const fs::path out = dir / "out", ckpt = out / "k" / "magnet.R_0.h5.ckpt.h5";
  REQUIRE(run_study_until_checkpoint(f, out, ckpt));
  REQUIRE_FALSE(fs::exists(out / "k" / "magnet.R_0.h5"));  // 300 000 steps: far from done at the first checkpoint
  CHECK_THAT(run_study_json(f, out, dir / "second.json"), Catch::Contains("\"resumed\":[\"magnet.R_0\"]"));
  const H5Reader r((out / "k" / "magnet.R_0.h5").string());
  CHECK(r.attr_int("/summary", "steps") == 300000);
  fs::remove_all(dir);
}

TEST_CASE("study resume: a continued point's checkpoint resumes without its base pile's file", "[study]") {
  // A checkpoint carried to another machine (scripts/campaign.sh carry) comes without the base pile it
  // was continued from: the base is in the ledger, so the point resumes and the base is not grown again.
  const fs::path dir = scratch();
  const fs::path f = dir / "c.toml";
  std::ofstream(f) << "[study]\nname = \"c\"\ncommand = [\"dem\", \"run\"]\nrealisations = 1\n"
                   << "[base]\nset = { \"magnet.R\" = 0, \"time.duration\" = 0.3 }\n"
                   << "[set]\n\"container.length\" = 10e-3\n\"time.duration\" = 1.5\n\"insert.interval\" = 1000\n"
                   << "\"checkpoint.every\" = 20000\n\"observables.wait_for_outflow\" = false\n[sweep]\n\"magnet.R\" = [2]\n";
  const fs::path out = dir / "out", ledger = dir / "ledger", ckpt = out / "c" / "magnet.R_2.r0.h5.ckpt.h5";
  REQUIRE(run_study_until_checkpoint(f, out, ckpt, {"--ledger", ledger.string()}));
  REQUIRE(fs::exists(ledger / "c" / "base.r0.json"));
  REQUIRE_FALSE(fs::exists(out / "c" / "magnet.R_2.r0.h5"));
  // The other machine: the checkpoint alone.
  for (const auto& e : fs::directory_iterator(out / "c"))
    if (e.path() != ckpt) fs::remove_all(e.path());
  CHECK_THAT(run_study_json(f, out, dir / "second.json", " --ledger '" + ledger.string() + "'"),
             Catch::Contains("\"resumed\":[\"magnet.R_2.r0\"]"));
  CHECK_FALSE(fs::exists(out / "c" / "base.r0.h5"));
  // Its record names both processes that stepped it.
  std::ifstream rec_in(ledger / "c" / "magnet.R_2.r0.json");
  const auto rec = nlohmann::json::parse(rec_in);
  REQUIRE(rec["provenance"]["segments"].size() == 2);
  CHECK(rec["provenance"]["segments"][1]["from_step"] == rec["provenance"]["segments"][0]["to_step"]);
  fs::remove_all(dir);
}

TEST_CASE("study files: a [compare] sign claims negative or positive, anything else is refused naming it", "[study]") {
  const fs::path dir = scratch();
  const auto ok = pile_study(dir, "ok", "[sweep]\n\"magnet.R\" = [0, 1]\n[compare]\n\"wall_attraction_Fa_Fv#w\" = { sign = \"negative\", x_min = 1 }\n");
  REQUIRE(ok.compare.size() == 1);
  CHECK(ok.compare[0].kind == "mean");
  CHECK(ok.compare[0].sign == "negative");
  CHECK(std::isnan(ok.compare[0].expected));
  CHECK_THROWS_WITH(pile_study(dir, "bad", "[sweep]\n\"magnet.R\" = [0, 1]\n[compare]\n\"alpha_r_deg\" = { sign = \"sideways\" }\n"),
                    Catch::Contains("sign: 'sideways' is not one of negative, positive"));
  fs::remove_all(dir);
}
