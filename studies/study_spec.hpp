// A study: one TOML file in studies/ that names a magpile run command, the parameters shared by all its
// runs, the sweep (a cartesian product), a fast mode for tests, what to aggregate, and the thesis's
// numbers to compare with. The file documents itself at its top (what it reproduces, expected run time).
//
//   [study]   name, title, reproduces, thesis, expected_runtime, command = ["dem", "run"], preset = "2d",
//             paired = true (also compare the runs with the calibrated continuum: coupling/paired.hpp)
//             initial = "<run name or path>": start the other runs from the /final pile of this one
//               (`magpile dem run --initial`): the name of one of the study's own runs (its file name
//               without .h5, e.g. "magnet.R_0"; it runs first, grown from empty, and the rest wait for it),
//               else a file in the study's output folder, else a path (relative to the current folder).
//               With it the R > 0 runs continue from one grown R = 0 pile instead of each growing from
//               empty, which saves the growth time of every run. Needs command = ["dem", "run"].
//             reuse = ["<study>", ...]: other studies (files beside this one) whose completed runs this one
//               shares: a run with the same command, preset and resolved parameters (the ids may differ),
//               that starts from the same pile (grown from empty, or continuing a base pile that is itself
//               shared with that study's), whose file exists in that study's output folder and records the
//               run's overrides in /parameters, is hard-linked into this study's folder instead of being run
//               again (fig4_13's runs are fig4_5's at R = 0, 1, 2, 5, 10; fig4_6_9's Hertz, viscous,
//               e = 0.95, mu = 0.5 column is fig4_5's realisations 0 and 1).
//   [set]     "key" = value              parameters for every run
//   [sweep]   "key" = [v1, v2, ...]      one run per combination
//   [[sweeps]] several such tables: the runs are the union of their products (e.g. Figs 4.6-4.9)
//             realisations = N: every sweep point is run N times, realisation k with sim.seed = seed0 + k
//               (seed0: [set] "sim.seed" if given, else 1); its runs are <point>.r<k>. The aggregate reports
//               the mean over realisations, their sd and sem beside the within-run error (docs/results.md).
//   [base]    set = {...}: with realisations, each realisation k first grows its own pile, base.r<k>, from
//             empty with the study's [set] and these overrides (e.g. R = 0 for 180 s, the thesis's protocol),
//             and every point of realisation k continues from base.r<k>'s /final pile (the cheaper protocol
//             of docs/results.md). Needs command = ["dem", "run"] and realisations.
//             per = ["key", ...]: one base pile per value of these swept keys (a pile grown with the point's
//             own contact law or container length): base_<key>_<value>.r<k>.
//             files = ["pile.r0.h5", ...] instead of set: realisation k continues the k-th of these grown
//             piles (kind dem.pile from `magpile dem keep`, or dem.run; paths relative to the study file),
//             none is grown. Needs at least as many files as realisations.
//   [fast]    set = {...}, sweep = {...} replacements in --fast mode; initial = "..." replaces (or, "",
//             removes) [study] initial there; realisations = N replaces [study] realisations; base_set =
//             {...} is merged over [base] set
//   [aggregate] x = "magnet.R", columns = ["/repose@alpha_mean_deg", "/series/roughness_d:mean", ...]
//             (group@attribute, a dataset's first element, or dataset:mean, the mean of its finite values)
//   [compare] "<column>" = {slope = 0.5, tolerance = 0.2, x_min = 2}  thesis numbers and tolerances;
//             group = "<swept key>" one slope per value of that key (slope may then be left out: no thesis
//             value), with trend = "decreasing"|"increasing" and law = "inverse" (studies/slope_fits.hpp);
//             figure = "Fig 4.5" names the thesis's figure in docs/results.md's index of figures;
//             minimum = 1.5 (with tolerance, group): where the column's minimum along x lies (studies/minimum_fits.hpp);
//             select = { "walls.mu" = 0.5 } compares only the points with those parameter values
//   [contrast.<name>] one model choice against another across the sweeps (studies/contrast.hpp)
//   [plot]    x_label, y_label, reference_x = [...], reference_y = [...] (the thesis's points to overlay);
//             script = "plot_<kind>.py" (a figure of another kind, drawn by that script beside the study file);
//             sweep_panels = ["contact.e:Fig 4.8", ...] (a study of contrasts: also alpha_r at R = 0 against each key)
#pragma once
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/contrast.hpp"

namespace magpile::studies {

struct Comparison {
  std::string column;
  std::string kind;  // "slope" (of column against x over x >= x_min), "mean" (of the column) or "minimum" (its location along x)
  double expected = 0, tolerance = 0, x_min = -1e300, x_max = 1e300;  // expected NaN: no thesis value
  std::string group;  // slope: one fit per value of this swept key (studies/slope_fits.hpp)
  std::string trend;  // with group: "decreasing" or "increasing", the claimed change of the slope with the key
  std::string law;    // with group: "inverse", slope = A / key, tested against a constant
  std::string sign;   // mean without a thesis value: "negative" or "positive", the claimed sign (slip::sign_verdict)
  std::string figure; // the thesis's figure (or section) the comparison is of; default: the study's [study] reproduces
  std::vector<std::pair<std::string, std::string>> select;  // only the points with these parameter values
};

struct StudySpec {
  std::string path, name, title, reproduces, thesis, expected_runtime;
  std::vector<std::string> command;  // magpile subcommand words, e.g. {"dem", "run"}
  std::string preset = "2d";
  bool paired = false;
  double paired_R_min = 0;  // [study] paired_R_min: fit d alpha/dR over R >= this
  std::vector<std::string> reuse;  // [study] reuse: names of studies whose runs this one may share
  std::string campaign;  // [study] campaign: the full study this one shortens (its ledger values shown beside)
  std::string initial;      // [study] initial (empty: every run grows its pile from empty)
  bool fast_initial_given = false;
  std::string fast_initial; // [fast] initial
  std::vector<std::pair<std::string, std::string>> set;
  std::vector<std::pair<std::string, std::vector<std::string>>> sweep;
  std::vector<std::vector<std::pair<std::string, std::vector<std::string>>>> sweeps;  // [[sweeps]]: union
  std::vector<std::pair<std::string, std::string>> fast_set;
  std::vector<std::pair<std::string, std::vector<std::string>>> fast_sweep;
  int realisations = 0;       // [study] realisations (0: one run per point, no seed axis)
  int fast_realisations = 0;  // [fast] realisations (0: as in full mode)
  bool has_base = false;      // a [base] table: each realisation grows its own pile first
  std::vector<std::pair<std::string, std::string>> base_set, fast_base_set;
  std::vector<std::string> base_per;  // [base] per: swept keys whose values each get their own base pile
  std::vector<std::string> base_files, base_files_given;  // [base] files: resolved paths, and as written
  std::string x;                      // parameter key on the x axis of the summary
  std::vector<std::string> columns;   // values read from each run file
  std::vector<Comparison> compare;
  std::vector<Contrast> contrasts;  // [contrast.*]: studies/contrast.hpp
  std::map<std::string, std::string> plot;  // labels and reference series, passed to the plotter as text
};

StudySpec load_study(const std::string& path);  // InputError naming the file and key on bad input

// The script beside the study file that draws its ensemble figure: [plot] script where given, else one panel
// per contrast for a study of contrasts (its sweeps share no x axis), else the ensemble panels against x.
std::string ensemble_plot_script(const StudySpec& spec);
// Whether `script` names a figure script (plot_*.py, no folder) beside the study file at study_path.
bool is_plot_script_beside(const std::string& study_path, const std::string& script);

// One run: its overrides (set + one sweep point) and a file name derived from the sweep point.
struct RunPoint {
  std::vector<std::pair<std::string, std::string>> overrides;
  std::string id;
  std::string point;     // the sweep point's id (id without the realisation suffix; "base" for a base pile)
  int realisation = -1;  // k of <point>.r<k>; -1 in a study without realisations
  bool is_base = false;  // the pile of [base] that realisation k's points continue
  std::string base_id;   // for a point of a study with [base]: the id of the pile it continues
  std::string initial_file, initial_given;  // [base] files: the pile file this run continues (resolved, as written)
};
int realisations_of(const StudySpec& s, bool fast);
// "base" or "base_<key>_<value>...": the point of a base pile.
bool is_base_point(const std::string& point);
std::vector<RunPoint> expand(const StudySpec& s, bool fast);  // base piles (if any) first

// The pile the runs start from, if the study names one: its file and, if one of the study's own runs
// grows it, that run's id (the runner runs it first). InputError naming [study] initial and its value if it
// is neither a run of the study nor an existing file, or if the file is not a DEM pile run.
struct InitialPile {
  std::string path;
  std::string run_id;  // empty: an existing file
};
std::optional<InitialPile> resolve_initial(const StudySpec& s, bool fast, const std::string& study_dir);

// The file is of this kind (a "dem.run" result, a "dem.checkpoint") and records every override of
// the run in /parameters; false for an unreadable or truncated file.
// Two --set texts name the same value: equal as numbers where both are numbers, else equal as text.
bool same_value(const std::string& a, const std::string& b);

bool records_run(const std::string& file, const RunPoint& run, const std::string& kind);

// A run of another study that is the same run as one of this study's.
struct SharedRun {
  std::string study, run_id, file;
};
// Resolves a run's overrides to its full parameter values ({key: value}); empty: runs are the same when
// their override sets are.
using ParameterValues = std::function<nlohmann::json(const std::string& preset, const std::vector<std::pair<std::string, std::string>>& sets)>;
// The completed run of a study named in [study] reuse that is this run, or nothing: the same command and
// preset, the same parameters (resolved by `values`, else the same overrides), the same start (grown from
// empty, or continuing the other study's pile that this run's base pile is shared with: shared_bases maps
// this study's base ids to those runs), and a file that records the run's overrides. InputError if a named
// study has no file.
// The run of a study named in [study] reuse that is this run by the rule above, made or not (file: where
// its file would be). Several matching runs: the first.
std::optional<SharedRun> same_run_in(const StudySpec& s, const RunPoint& run, bool fast, const ParameterValues& values,
                                     const std::map<std::string, SharedRun>& shared_bases, const std::string& out_dir);
std::optional<SharedRun> reusable_run(const StudySpec& s, const RunPoint& run, bool fast, const std::string& out_dir,
                                      const ParameterValues& values = {},
                                      const std::map<std::string, SharedRun>& shared_bases = {});

}  // namespace magpile::studies
