// `magpile dem ...`: the DEM pile simulator, 2D (thesis §2.5, §4.2) and 3D (§2.6, §4.3).
//   dem run     the pile protocol: grains inserted at the left, observables to HDF5, checkpoints,
//               --resume, progress on stderr
//   dem settle  fast mode: a block of grains collapses into a heap (tests, benchmark configurations)
//   dem bed     3D static bed (§4.3.3): grains fall from a grid and settle; F_a and F_w (kind dem.bed)
//   dem forces  one force evaluation (and optionally N timed steps) on a frozen configuration
//   pile        the run command under its protocol's name: `dem run` under another name (same
//               options, same function)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "app/command.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/output_file.hpp"
#include "core/stop_signals.hpp"
#include "particles/dem_io.hpp"
#include "particles/dem_params.hpp"
#include "particles/driver.hpp"
#include "particles/static_bed.hpp"

namespace magpile::app {
namespace {

const RegisterSchema reg_schema(30, dem::declare_dem_parameters);

struct RunOpts {
  ParamOptions p;
  std::string output = "dem-run.h5";
  std::optional<std::string> checkpoint, resume, initial;
  bool json = false, quiet = false, force = false;
  std::string command;  // "dem run" or "pile", for the resume hint
};

// The keys a resumed run may change: they steer the run, not the physics, so the file that records the
// whole run still says what ran.
const std::vector<std::string> kResumableKeys = {"time.duration", "time.progress_every", "checkpoint.every"};

// The checkpoint's parameters with the --set values on top, refusing any that would change the run.
Params resumed_params(const RunOpts& o) {
  if (o.p.config || o.p.preset) throw InputError("--resume takes its parameters from the checkpoint; use --set only");
  if (o.initial) throw InputError("--resume and --initial exclude each other: a checkpoint holds the whole state");
  const H5Reader checkpoint(*o.resume);
  const Params recorded = dem::params_from_file(checkpoint, full_schema());
  Params p = recorded;
  std::string allowed;
  for (const auto& k : kResumableKeys) allowed += (allowed.empty() ? "" : ", ") + k;
  for (const auto& s : o.p.sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--set expects key=value, got '" + s + "'");
    const std::string key = s.substr(0, eq);
    p.set_text(key, s.substr(eq + 1));
    if (p.value_string(key) != recorded.value_string(key) &&
        std::find(kResumableKeys.begin(), kResumableKeys.end(), key) == kResumableKeys.end())
      throw InputError("--resume " + *o.resume + ": --set " + s + " would change the run (the checkpoint has " + key + " = " +
                       recorded.value_string(key) + "); a resumed run may change only " + allowed);
  }
  // A run cut shorter than its checkpoint would record a duration it went past.
  // Compared in steps, as the run counts them (llround(duration / dt), dem_params.cpp): a checkpoint written at
  // the run's last step has step dt = duration up to rounding, and resuming it only writes the output.
  if (checkpoint.has_attr("/state", "step")) {
    const auto step = checkpoint.attr_int("/state", "step");
    const double reached = double(step) * p.real("time.dt");
    if (std::llround(p.real("time.duration") / p.real("time.dt")) < step)
      throw InputError("--resume " + *o.resume + ": time.duration = " + p.value_string("time.duration") +
                       " s ends before the checkpoint's t = " + std::to_string(reached) + " s");
  }
  return p;
}

// Whether `path` is a checkpoint of a run with exactly these parameters (one the user may mean to resume).
bool is_checkpoint_of(const std::string& path, const Params& p) {
  try {
    const H5Reader r(path);
    if (r.attr_string("/", "kind") != "dem.checkpoint") return false;
    const Params recorded = dem::params_from_file(r, full_schema());
    for (const auto& s : full_schema().specs())
      if (recorded.value_string(s.key) != p.value_string(s.key)) return false;
    return true;
  } catch (const InputError&) {
    return false;  // unreadable: nothing worth keeping
  }
}

// The file checks made under the locks: the output is new (or --force) and not an input, and the
// checkpoint is not the state of this very run, which a fresh start would throw away.
void check_run_files(const RunOpts& o, const Params& p, const std::string& checkpoint) {
  require_writable_output("--out", o.output, o.force);
  for (const auto& in : {o.resume, o.initial})
    if (in) require_not_input("--out", o.output, *in);
  if (checkpoint == o.output) throw InputError("--checkpoint '" + checkpoint + "' is the output file; give another name");
  std::error_code ec;
  if (!o.resume && !o.force && std::filesystem::exists(checkpoint, ec) && is_checkpoint_of(checkpoint, p))
    throw InputError("checkpoint '" + checkpoint + "' holds an unfinished run with these parameters; continue it with --resume " +
                     checkpoint + ", or pass --force to start over");
  remove_stale_temporaries(o.output);
  remove_stale_temporaries(checkpoint);
}

std::string resume_hint(const RunOpts& o, const std::string& checkpoint) {
  std::string hint = "magpile " + o.command + " --resume " + checkpoint;
  if (checkpoint != o.output + ".ckpt.h5") hint += " --checkpoint " + checkpoint;
  return hint + " --out " + o.output;
}

void run(const RunOpts& o) {
  // From the start: a signal that comes while the run is being set up still ends in a checkpoint.
  const StopSignals stop_politely;
  const Params p = o.resume ? resumed_params(o) : resolve(o.p);
  dem::require_stable_time_step(dem::DemConfig::from(p));
  dem::RunOptions ro;
  ro.output = o.output;
  ro.checkpoint = o.checkpoint ? *o.checkpoint : o.output + ".ckpt.h5";
  ro.resume = o.resume;
  ro.initial = o.initial;
  ro.progress = !o.quiet;
  // Where the files go first (a lock file cannot be made where the output cannot), then the locks,
  // then what is there: with another run holding the output, its checkpoint is not ours to judge.
  require_writable_output("--out", ro.output, true);
  require_writable_output("--checkpoint", ro.checkpoint, true);
  const OutputLock output_lock(ro.output), checkpoint_lock(ro.checkpoint);
  check_run_files(o, p, ro.checkpoint);
  nlohmann::json j;
  try {
    j = dem::run_pile(p, ro);
  } catch (const Interrupted& e) {
    throw Interrupted(e.signo(), std::string(e.what()) + "\nresume with: " + resume_hint(o, ro.checkpoint));
  }
  j["output"] = o.output;
  if (o.json) print_json(j);
  else
    std::cout << "alpha_r = " << j["alpha_mean_deg"] << " +- " << j["alpha_sem_deg"] << " deg over "
              << j["alpha_samples"] << " samples; " << j["steps"] << " steps, " << j["ms_per_step"]
              << " ms/step; wrote " << o.output << "\n";
}

struct SettleOpts {
  ParamOptions p;
  std::string output = "dem-settle.h5";
  bool json = false, quiet = false, force = false;
};

struct ForceOpts {
  ParamOptions p;
  std::string input;
  std::optional<std::string> output;
  long long steps = 0;
  bool json = false, force = false;
};

struct KeepOpts {
  std::string input, output;
  bool force = false, json = false;
};

// `dem keep RUN -o PILE`: the grown pile of a run as a small file (kind dem.pile): its final configuration
// and its full parameter set, no observables. Studies continue such piles ([base] files) instead of
// growing their own, which is how the main job starts from piles shipped in the repository.
void keep(const KeepOpts& o) {
  require_writable_output("--output", o.output, o.force);
  require_not_input("--output", o.output, o.input);
  const H5Reader r(o.input);  // InputError if missing or unreadable
  const std::string kind = r.has_attr("/", "kind") ? r.attr_string("/", "kind") : "";
  if ((kind != "dem.run" && kind != "dem.pile") || !r.exists("/final/x"))
    throw InputError("'" + o.input + "' is not a DEM pile run (kind dem.run with /final): kind '" + kind + "'");
  const Params p = dem::params_from_file(r, full_schema());
  dem::Container box;
  box.insertion = false;
  dem::Simulation sim(dem::DemConfig::from(p), box);
  dem::read_configuration(r, "/final", sim);
  H5Writer w(o.output, "dem.pile", &p);
  dem::write_configuration(w, "/final", sim.grains());
  const double t = r.has_attr("/summary", "time_s") ? r.attr_double("/summary", "time_s") : NAN;
  w.attr("/final", "time_s", t);
  w.attr("/", "grown_in", o.input.substr(o.input.find_last_of('/') + 1));
  w.attr("/", "grown_commit", r.has_attr("/", "git_commit") ? r.attr_string("/", "git_commit") : std::string("unknown"));
  w.commit();
  const nlohmann::json j{{"output", o.output}, {"grains", sim.grains().size()}, {"time_s", t}, {"kind", "dem.pile"}};
  if (o.json) print_json(j);
  else std::cout << "kept the pile of " << o.input << " (" << sim.grains().size() << " grains at t = " << t << " s) in " << o.output << "\n";
}

void forces(const ForceOpts& o) {
  const Params p = resolve(o.p);
  const auto cfg = dem::DemConfig::from(p);
  if (o.steps < 0) throw InputError("--steps must be >= 0, got " + std::to_string(o.steps));
  if (o.steps > 0) dem::require_stable_time_step(cfg);
  if (o.output) {
    require_writable_output("--output", *o.output, o.force);
    require_not_input("--output", *o.output, o.input);
  }
  dem::Container box;
  box.insertion = false;
  dem::Simulation sim(cfg, box);
  dem::read_configuration(H5Reader(o.input), "/final", sim);
  const auto t0 = std::chrono::steady_clock::now();
  sim.refresh();
  const double t_force = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& g = sim.grains();
  nlohmann::json j{{"grains", g.size()},
                   {"contact_pairs_listed", sim.contact_list().pairs()},
                   {"magnet_pairs_listed", sim.magnet_pair_list().pairs()},
                   {"first_call_ms", 1e3 * t_force}};
  if (o.output) {
    H5Writer w(*o.output, "dem.forces", &p);
    dem::write_configuration(w, "/final", g, true);
    w.commit();
  }
  if (o.steps > 0) {
    const auto t1 = std::chrono::steady_clock::now();
    for (long long s = 0; s < o.steps; ++s) sim.step();
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    j["steps"] = o.steps;
    j["ms_per_step"] = 1e3 * el / double(o.steps);
    j["contact_list_builds"] = sim.contact_list().builds;
    j["magnet_list_builds"] = sim.magnet_list().builds;
  }
  if (o.json) print_json(j);
  else std::cout << j.dump(2) << "\n";
}

// The options and callback of the pile run, shared by `dem run` and `pile`.
void add_run_command(CLI::App* parent, const std::string& name, const std::string& help) {
  auto ro = std::make_shared<RunOpts>();
  auto* run_cmd = parent->add_subcommand(name, help);
  add_param_options(run_cmd, ro->p);
  run_cmd->add_option("--output,--out,-o", ro->output, "output HDF5 file (kind dem.run)")->capture_default_str();
  run_cmd->add_option("--checkpoint", ro->checkpoint, "checkpoint file (default <output>.ckpt.h5)");
  run_cmd->add_option("--resume", ro->resume, "continue from this checkpoint");
  run_cmd->add_option("--initial", ro->initial, "start from the /final configuration of this HDF5 file");
  run_cmd->add_flag("--json", ro->json, "one JSON summary on stdout");
  run_cmd->add_flag("--quiet,-q", ro->quiet, "no progress on stderr");
  run_cmd->add_flag("--force", ro->force, "replace an existing output file (and start over from scratch)");
  ro->command = parent->get_parent() ? parent->get_name() + " " + name : name;
  run_cmd->callback([ro] { run(*ro); });
}

const RegisterCommand reg("dem", [](CLI::App& root) {
  auto* dem_cmd = root.add_subcommand("dem", "DEM pile simulator, 2D (thesis §2.5, §4.2) or 3D between front and back walls (§2.6, §4.3)");
  dem_cmd->require_subcommand(1);

  add_run_command(dem_cmd, "run", "build a pile by inserting grains; observables to HDF5");
  add_run_command(&root, "pile", "DEM pile run, 2D or 3D (thesis §2.5.4, §4.2, §4.3): the same as `magpile dem run`");

  auto so = std::make_shared<SettleOpts>();
  auto* settle_cmd = dem_cmd->add_subcommand("settle", "fast mode: release a block of grains and let it settle");
  add_param_options(settle_cmd, so->p);
  settle_cmd->add_option("--output,-o", so->output, "output HDF5 file (kind dem.settle)")->capture_default_str();
  settle_cmd->add_flag("--json", so->json, "one JSON summary on stdout");
  settle_cmd->add_flag("--quiet,-q", so->quiet, "no progress on stderr");
  settle_cmd->add_flag("--force", so->force, "replace an existing output file");
  settle_cmd->callback([so] {
    const Params p = resolve(so->p);
    dem::require_stable_time_step(dem::DemConfig::from(p));
    require_writable_output("--output", so->output, so->force);
    auto j = dem::settle_block(p, so->output, !so->quiet);
    j["output"] = so->output;
    if (so->json) print_json(j);
    else std::cout << "settled heap: alpha = " << j["alpha_final_deg"] << " deg, " << j["grains"] << " grains, "
                   << j["ms_per_step"] << " ms/step; wrote " << so->output << "\n";
  });

  // `dem bed`: the 3D static bed of §4.3.3 (particles/static_bed.hpp).
  auto bo = std::make_shared<SettleOpts>();
  bo->output = "dem-bed.h5";
  auto* bed_cmd = dem_cmd->add_subcommand("bed", "3D static bed (§4.3.3): grains fall from a grid, settle; F_a and F_w");
  add_param_options(bed_cmd, bo->p);
  bed_cmd->add_option("--output,-o", bo->output, "output HDF5 file (kind dem.bed)")->capture_default_str();
  bed_cmd->add_flag("--json", bo->json, "one JSON summary on stdout");
  bed_cmd->add_flag("--quiet,-q", bo->quiet, "no progress on stderr");
  bed_cmd->add_flag("--force", bo->force, "replace an existing output file");
  bed_cmd->callback([bo] {
    const Params p = resolve(bo->p);
    dem::require_stable_time_step(dem::DemConfig::from(p));
    require_writable_output("--output", bo->output, bo->force);
    auto j = dem::run_static_bed(p, bo->output, !bo->quiet);
    j["output"] = bo->output;
    if (bo->json) print_json(j);
    else {
      auto num = [&](const char* k) { return j[k].is_null() ? std::string("n/a") : std::to_string(j[k].get<double>()); };
      std::cout << "static bed (R = " << num("R") << ", W = " << num("width_d") << " d): F_a = " << num("F_a_Fv")
                << " F_v = " << num("F_a_mg") << " m g, F_w = " << num("F_w_mg") << " m g, F_a + F_w = " << num("F_sum_mg")
                << " m g; settled " << j["settled"] << " at " << num("settle_time_s") << " s; wrote " << bo->output << "\n";
    }
  });

  auto ko = std::make_shared<KeepOpts>();
  auto* k_cmd = dem_cmd->add_subcommand("keep", "keep the grown pile of a run (final configuration and parameters, kind dem.pile) to continue it later");
  k_cmd->add_option("input", ko->input, "DEM run file (kind dem.run)")->required();
  k_cmd->add_option("--output,-o", ko->output, "the pile file to write (kind dem.pile)")->required();
  k_cmd->add_flag("--json", ko->json, "one JSON object on stdout");
  k_cmd->add_flag("--force", ko->force, "replace an existing output file");
  k_cmd->callback([ko] { keep(*ko); });

  auto fo = std::make_shared<ForceOpts>();
  auto* f_cmd = dem_cmd->add_subcommand("forces", "forces on a frozen configuration (and timed steps)");
  add_param_options(f_cmd, fo->p);
  f_cmd->add_option("--input,-i", fo->input, "HDF5 file with a /final configuration")->required();
  f_cmd->add_option("--output,-o", fo->output, "write positions and forces to this HDF5 file");
  f_cmd->add_option("--steps", fo->steps, "also time this many steps (no insertion)");
  f_cmd->add_flag("--json", fo->json, "one JSON object on stdout");
  f_cmd->add_flag("--force", fo->force, "replace an existing output file");
  f_cmd->callback([fo] { forces(*fo); });
});

}  // namespace
}  // namespace magpile::app
