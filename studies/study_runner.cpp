#include "studies/study_runner.hpp"

#include <mpi.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/progress.hpp"
#include "slipmodel/ensemble.hpp"
#include "slipmodel/fit_line.hpp"
#include "studies/ensemble_table.hpp"
#include "studies/study_ensemble.hpp"
#include "studies/ledger.hpp"
#include "studies/process.hpp"
#include "studies/run_command.hpp"
#include "studies/study_paired.hpp"

namespace fs = std::filesystem;

namespace magpile::studies {

namespace {

struct MpiWorld {
  int rank = 0, size = 1;
  bool active = false;
  MpiWorld() {
    // Only when launched by mpirun: a plain run stays a plain process.
    if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE")) return;
    int init = 0;
    MPI_Initialized(&init);
    if (!init) MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    active = true;
  }
  void barrier() const { if (active) MPI_Barrier(MPI_COMM_WORLD); }
  ~MpiWorld() {
    int fin = 0;
    if (active && (MPI_Finalized(&fin), !fin)) MPI_Finalize();
  }
};

// A shared run appears in this study's folder as a hard link (same file, no copy); a copy where the
// file system refuses links. Its JSON summary and log come along when they exist.
void link_run(const std::string& src, const std::string& dst) {
  auto one = [](const fs::path& a, const fs::path& b) {
    if (!fs::exists(a)) return;
    std::error_code ec;
    fs::create_hard_link(a, b, ec);
    if (ec) fs::copy_file(a, b, fs::copy_options::overwrite_existing);
  };
  const fs::path s(src), d(dst);
  for (const char* ext : {".json", ".log"}) one(fs::path(s).replace_extension(ext), fs::path(d).replace_extension(ext));
  one(s, d);  // last: the .h5 marks the run complete
}

fs::path study_dir(const StudySpec& s, const RunnerOptions& o) { return fs::path(o.out_dir) / (s.name + (o.fast ? "-fast" : "")); }

// "group@attr" reads an attribute; "/path" the first element of a dataset; "/path:mean" the mean of
// its finite values (a time series or a profile).
double read_column(const H5Reader& r, const std::string& col) {
  const auto at = col.find('@');
  if (at != std::string::npos) return r.attr_double(col.substr(0, at), col.substr(at + 1));
  if (col.size() > 5 && col.compare(col.size() - 5, 5, ":mean") == 0) {
    const auto v = r.doubles(col.substr(0, col.size() - 5));
    double s = 0;
    int n = 0;
    for (double x : v) if (std::isfinite(x)) { s += x; ++n; }
    return n ? s / n : NAN;
  }
  const auto v = r.doubles(col);
  if (v.empty()) throw InputError(r.path() + ": dataset " + col + " is empty");
  return v[0];
}

// A parameter's value as a number; a choice (e.g. contact.normal) becomes the index of its value in the
// order first met, recorded in `codes` so the summary can name it.
double param_value(const H5Reader& r, const std::string& key, std::map<std::string, std::vector<std::string>>& codes) {
  if (!r.attr_is_string("/parameters", key)) return r.attr_double("/parameters", key);
  const std::string v = r.attr_string("/parameters", key);
  auto& c = codes[key];
  const auto it = std::find(c.begin(), c.end(), v);
  if (it != c.end()) return static_cast<double>(it - c.begin());
  c.push_back(v);
  return static_cast<double>(c.size() - 1);
}

bool is_pile_study(const StudySpec& spec) { return spec.command == std::vector<std::string>{"dem", "run"}; }

// Each run's parameter hash (studies/ledger.hpp), every run resolved before any starts (an InputError
// names the run). A continued run's hash covers its base pile's.
std::map<std::string, std::string> run_hashes(const StudySpec& spec, const RunnerOptions& opts, const std::vector<RunPoint>& runs,
                                              const std::string& initial_hash) {
  std::map<std::string, std::string> h;
  if (!opts.resolve) return h;
  auto values = [&](const RunPoint& r) {
    try {
      return parameter_values(opts.resolve(spec.preset, r.overrides));
    } catch (const InputError& e) {
      throw InputError("study file '" + spec.path + "': run " + r.id + ": " + e.what());
    }
  };
  std::map<std::string, std::string> pile_hash;  // [base] files: each pile file's own parameter hash
  for (const auto& r : runs)
    if (!r.initial_file.empty() && !pile_hash.count(r.initial_file)) pile_hash[r.initial_file] = file_hash(r.initial_file);
  for (const auto& r : runs)
    if (r.base_id.empty()) h[r.id] = parameter_hash(values(r), r.initial_file.empty() ? initial_hash : pile_hash.at(r.initial_file));
  for (const auto& r : runs)
    if (!r.base_id.empty()) h[r.id] = parameter_hash(values(r), h.at(r.base_id));
  return h;
}

// The record describes this run as the study now defines it (see current_records).
bool record_is_current(const StudySpec& spec, const RunnerOptions& opts, const std::vector<RunPoint>& runs,
                       const std::map<std::string, std::string>& hashes, const Ledger& ledger, const RunPoint& run,
                       const nlohmann::json& rec) {
  if (rec.value("param_hash", std::string()) == hashes.at(run.id)) return true;
  if (!opts.resolve || !rec.contains("parameters")) return false;
  if (!same_parameters(rec["parameters"], parameter_values(opts.resolve(spec.preset, run.overrides)), run.overrides)) return false;
  if (run.base_id.empty()) return true;
  const auto base = std::find_if(runs.begin(), runs.end(), [&](const RunPoint& r) { return r.id == run.base_id; });
  const auto base_rec = ledger.find(spec.name, run.base_id);
  return base != runs.end() && base_rec && rec["protocol"].value("base_hash", std::string()) == base_rec->value("param_hash", std::string()) &&
         record_is_current(spec, opts, runs, hashes, ledger, *base, *base_rec);
}

}  // namespace

std::vector<nlohmann::json> current_records(const StudySpec& spec, const RunnerOptions& opts, std::size_t* stale) {
  const Ledger ledger(ledger_dir_for(spec, opts));
  const auto runs = expand(spec, opts.fast);
  const auto hashes = run_hashes(spec, opts, runs, "");
  std::vector<nlohmann::json> out;
  std::size_t old = 0;
  for (const auto& run : runs) {
    const auto rec = ledger.find(spec.name, run.id);
    if (!rec) continue;
    if (hashes.empty() || record_is_current(spec, opts, runs, hashes, ledger, run, *rec)) out.push_back(*rec);
    else ++old;
  }
  if (stale) *stale = old;
  return out;
}

std::string ledger_dir_for(const StudySpec& spec, const RunnerOptions& opts) {
  if (!opts.ledger_dir.empty()) return opts.ledger_dir;
  const fs::path folder = fs::absolute(fs::path(spec.path)).parent_path();
  if (!opts.fast && folder.filename() == "studies") return (folder.parent_path() / "results").string();
  return (study_dir(spec, opts) / "ledger").string();
}

nlohmann::json aggregate_study(const StudySpec& spec, const RunnerOptions& opts) {
  const fs::path dir = study_dir(spec, opts);
  const auto runs = expand(spec, opts.fast);
  std::vector<std::string> sweep_keys;
  for (const auto& [k, v] : (opts.fast && !spec.fast_sweep.empty() ? spec.fast_sweep : spec.sweep)) sweep_keys.push_back(k);
  for (const auto& [k, v] : spec.sweep)
    if (std::find(sweep_keys.begin(), sweep_keys.end(), k) == sweep_keys.end()) sweep_keys.push_back(k);
  for (const auto& sw : spec.sweeps)
    for (const auto& [k, v] : sw)
      if (std::find(sweep_keys.begin(), sweep_keys.end(), k) == sweep_keys.end()) sweep_keys.push_back(k);

  std::vector<std::string> files;
  std::map<std::string, std::vector<double>> table;  // column -> values, one per completed run
  std::map<std::string, std::vector<std::string>> codes;  // choice parameters: value names by index
  for (const auto& run : runs) {
    if (run.is_base) continue;  // base piles are the ensemble's "base" point, not a sweep point
    const fs::path f = dir / (run.id + ".h5");
    if (!fs::exists(f)) continue;
    H5Reader r(f.string());
    files.push_back(f.string());
    for (const auto& k : sweep_keys) table[k].push_back(param_value(r, k, codes));
    if (!spec.x.empty() && std::find(sweep_keys.begin(), sweep_keys.end(), spec.x) == sweep_keys.end())
      table[spec.x].push_back(param_value(r, spec.x, codes));
    for (const auto& c : spec.columns) table[c].push_back(read_column(r, c));
  }
  nlohmann::json out{{"study", spec.name}, {"runs_aggregated", files.size()}, {"runs_total", runs.size()}};
  if (files.empty()) return out;

  // Comparisons with the thesis: slopes (d column / d x, grouped by the other sweep keys) and means.
  nlohmann::json verdicts = nlohmann::json::array();
  const bool ensemble_study = realisations_of(spec, opts.fast) > 0;
  for (const auto& cmp : spec.compare) {
    if (ensemble_study && !table.count(cmp.column)) continue;  // an observable of the ensemble table (below)
    if (!table.count(cmp.column)) throw InputError(spec.path + ": compare." + cmp.column + " is not an aggregated column");
    std::map<std::string, std::vector<std::size_t>> groups;
    for (std::size_t i = 0; i < files.size(); ++i) {
      std::ostringstream g;
      for (const auto& k : sweep_keys) if (k != spec.x) g << k << "=" << table[k][i] << " ";
      groups[g.str()].push_back(i);
    }
    for (const auto& [g, idx] : groups) {
      nlohmann::json v{{"column", cmp.column}, {"group", g}, {"kind", cmp.kind}, {"thesis", cmp.expected}, {"tolerance", cmp.tolerance},
                       {"x_min", std::max(cmp.x_min, -1e300)}};
      // A "..._sem..." column beside a "..._mean..." one weights the slope fit (as the paired DEM slope is).
      auto sem_col = cmp.column;
      if (const auto at = sem_col.find("_mean"); at != std::string::npos) sem_col.replace(at, 5, "_sem");
      const bool weighted = sem_col != cmp.column && table.count(sem_col);
      std::vector<double> xs, ys, ss;
      for (auto i : idx) {
        const double x = spec.x.empty() ? 0.0 : table[spec.x][i];
        if (x < cmp.x_min || x > cmp.x_max) continue;
        xs.push_back(x);
        ys.push_back(table[cmp.column][i]);
        if (weighted) ss.push_back(table[sem_col][i]);
      }
      if (std::any_of(ss.begin(), ss.end(), [](double e) { return !(e > 0) || !std::isfinite(e); })) ss.clear();
      double value = NAN, err = NAN;
      if (cmp.kind == "slope" && xs.size() >= 3) {
        const auto fit = slip::fit_line(xs, ys, ss);
        v["weighted"] = !ss.empty();
        v["reduced_chi2"] = fit.reduced_chi2;
        v["p_value"] = fit.p_value;
        v["fit_uncertainty"] = fit.slope_err;
        value = fit.slope;
        err = slip::slope_err_with_scatter(fit);  // the runs' scatter about the line, where it exceeds their errors
      } else if (cmp.kind == "mean" && !ys.empty()) {
        const auto st = slip::ensemble(ys);  // the runs' mean and, with two or more, its standard error
        value = st.mean;
        err = st.sem;
      }
      v["value"] = value;
      v["uncertainty"] = err;
      v["points"] = xs.size();
      // Three outcomes (slipmodel/ensemble.hpp): without an error a comparison cannot agree.
      v["verdict"] = !std::isfinite(value) ? "too few runs" : std::isfinite(err) ? slip::verdict(value, err, cmp.expected, cmp.tolerance)
                                                                                 : "inconclusive (no error)";
      verdicts.push_back(v);
    }
  }
  out["comparisons"] = verdicts;
  if (ensemble_study && is_pile_study(spec)) {
    ensemble_part(spec, opts, dir, out, verdicts);
  }
  PairedPart paired;
  if (spec.paired && opts.base) {
    paired = paired_part(spec, opts, dir, files, sweep_keys, table, codes);
    out.update(paired.json);
  }

  // summary.h5, summary.csv, summary.md
  std::vector<std::string> cols = sweep_keys;
  if (!spec.x.empty() && std::find(cols.begin(), cols.end(), spec.x) == cols.end()) cols.insert(cols.begin(), spec.x);
  for (const auto& c : spec.columns) cols.push_back(c);
  {
    H5Writer w((dir / "summary.h5").string(), "study.summary", nullptr);
    w.group("/table");
    for (std::size_t j = 0; j < cols.size(); ++j) {
      w.dataset("/table/col" + std::to_string(j), table[cols[j]], "see the run files", cols[j]);
      w.attr("/table/col" + std::to_string(j), "name", cols[j]);
    }
    w.dataset_strings("/files", files, "run files aggregated, one per row");
    w.attr("/", "study", spec.name);
    w.attr("/", "title", spec.title);
    w.attr("/", "reproduces", spec.reproduces);
    w.attr("/", "thesis", spec.thesis);
    w.attr("/", "x", spec.x);
    w.attr("/", "fast", std::int64_t(opts.fast));
    w.attr("/", "grain_diameter_m", H5Reader(files.front()).attr_double("/parameters", "grain.diameter"));
    w.attr("/", "initial", opts.fast && spec.fast_initial_given ? spec.fast_initial : spec.initial);
    w.attr("/", "comparisons_json", verdicts.dump());
    w.attr("/", "codes_json", nlohmann::json(codes).dump());
    nlohmann::json plot(spec.plot);
    w.attr("/", "plot_json", plot.dump());
    if (!paired.groups.empty()) {
      coupling::write_groups(w, "/paired_groups", paired.group_key, paired.groups);
      w.attr("/paired_groups", "grain_diameter_m", paired.d);
    }
    w.commit();
  }
  {
    std::ofstream csv(dir / "summary.csv");
    for (std::size_t j = 0; j < cols.size(); ++j) csv << (j ? "," : "") << cols[j];
    csv << "\n";
    for (std::size_t i = 0; i < files.size(); ++i) {
      for (std::size_t j = 0; j < cols.size(); ++j) csv << (j ? "," : "") << table[cols[j]][i];
      csv << "\n";
    }
  }
  {
    std::ofstream md(dir / "summary.md");
    md << "# " << spec.name << ": " << spec.title << "\n\n" << "Reproduces: " << spec.reproduces << "\n\n"
       << "Thesis: " << spec.thesis << "\n\n";
    for (std::size_t j = 0; j < cols.size(); ++j) md << "| " << cols[j];
    md << " |\n";
    for (std::size_t j = 0; j < cols.size(); ++j) md << "|---";
    md << "|\n";
    for (std::size_t i = 0; i < files.size(); ++i) {
      for (std::size_t j = 0; j < cols.size(); ++j) md << "| " << table[cols[j]][i] << " ";
      md << "|\n";
    }
    if (!verdicts.empty()) {
      md << "\n| comparison | group | magpile | ± | thesis | tolerance | verdict |\n|---|---|---|---|---|---|---|\n";
      for (const auto& v : verdicts)
        if (v.contains("column"))
        md << "| " << v["kind"].get<std::string>() << " of " << v["column"].get<std::string>() << " | " << v["group"].get<std::string>()
           << " | " << v["value"] << " | " << v["uncertainty"] << " | " << v["thesis"] << " | " << v["tolerance"] << " | "
           << v["verdict"].get<std::string>() << " |\n";
    }
    if (!paired.groups.empty()) md << coupling::groups_markdown(paired.group_key, paired.groups);
  }
  if (!paired.groups.empty()) {
    coupling::write_groups_csv((dir / "paired_groups.csv").string(), paired.group_key, paired.groups);
    out["paired_groups_csv"] = (dir / "paired_groups.csv").string();
  }
  out["files"] = files;
  out["codes"] = codes;
  if (opts.plot) draw_figure(spec, "plot_study.py", (dir / "summary.h5").string(), (dir / (spec.name + ".png")).string(), "figure", out);
  out["summary_h5"] = (dir / "summary.h5").string();
  out["summary_csv"] = (dir / "summary.csv").string();
  out["summary_md"] = (dir / "summary.md").string();
  return out;
}

nlohmann::json run_study(const StudySpec& spec, const RunnerOptions& opts) {
  if (opts.jobs < 1) throw InputError("--jobs must be >= 1, got " + std::to_string(opts.jobs));
  const MpiWorld mpi;
  const fs::path dir = study_dir(spec, opts);
  {
    std::error_code ec;
    if (fs::exists(opts.out_dir, ec) && !fs::is_directory(opts.out_dir, ec))
      throw InputError("--out '" + opts.out_dir + "' is a file, not a folder");
  }
  const auto runs = expand(spec, opts.fast);
  const std::string exe = opts.exe.empty() ? self_exe() : opts.exe;
  {  // The run command must be one the binary has, before anything runs.
    std::string cmd = "'" + exe + "'";
    for (const auto& w : spec.command) cmd += " '" + w + "'";
    if (std::system((cmd + " --help >/dev/null 2>&1").c_str()) != 0) {
      std::string words;
      for (const auto& w : spec.command) words += (words.empty() ? "" : " ") + w;
      throw InputError("study file '" + spec.path + "': [study] command = '" + words + "' is not a magpile command (see magpile --help)");
    }
  }

  // A named initial pile: checked before anything runs; a run of the study that grows it runs first
  // (on rank 0) and the others start from its /final configuration once it is complete.
  const auto initial = resolve_initial(spec, opts.fast, dir.string());
  std::string initial_hash;
  if (initial && initial->run_id.empty()) initial_hash = file_hash(initial->path);
  // Every run's parameters resolved (so every sweep value checked) before the folder is made.
  auto hashes = run_hashes(spec, opts, runs, initial_hash);
  if (initial && !initial->run_id.empty() && !hashes.empty()) {  // runs continuing one of the study's own runs
    const auto grown = hashes.at(initial->run_id);
    hashes = run_hashes(spec, opts, runs, grown);
    hashes[initial->run_id] = grown;
  }
  {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw InputError("cannot create the study folder '" + dir.string() + "': " + ec.message());
  }
  // One runner per study folder at a time; the runs die with the runner, a signal stops them cleanly.
  const FolderLock lock(dir.string());
  const StopSignals signals;
  const bool use_ledger = is_pile_study(spec) && !hashes.empty();
  const Ledger ledger(use_ledger ? ledger_dir_for(spec, opts) : std::string());
  auto base_of = [&](const RunPoint& r) {
    if (!r.base_id.empty()) {
      // The hash the base pile's record carries (it may predate a parameter added since, see same_parameters).
      const auto rec = use_ledger ? ledger.find(spec.name, r.base_id) : std::nullopt;
      return std::make_pair(r.base_id, rec ? rec->value("param_hash", hashes.at(r.base_id)) : hashes.at(r.base_id));
    }
    if (!r.initial_file.empty()) return std::make_pair(r.initial_given, file_hash(r.initial_file));
    if (initial && r.id != initial->run_id) return std::make_pair(initial->run_id.empty() ? initial->path : initial->run_id, initial_hash.empty() && !initial->run_id.empty() ? hashes.at(initial->run_id) : initial_hash);
    return std::make_pair(std::string(), std::string());
  };
  // A record or a run file made with other parameters is never mixed in, nor silently replaced.
  std::vector<std::string> in_ledger, recorded;
  if (!hashes.empty()) {
    std::vector<std::string> clash;
    for (const auto& r : runs) {
      const auto rec = use_ledger ? ledger.find(spec.name, r.id) : std::nullopt;
      if (rec && !record_is_current(spec, opts, runs, hashes, ledger, r, *rec))
        clash.push_back("the ledger's record " + ledger.record_path(spec.name, r.id).string() + " has parameter hash " +
                        rec->value("param_hash", std::string("?")) + ", this study's run " + r.id + " has " + hashes.at(r.id));
      const fs::path f = dir / (r.id + ".h5");
      if (fs::exists(f)) {
        std::string fh;
        try {
          fh = file_hash(f.string(), base_of(r).second);
        } catch (const InputError&) {
          fh = "unreadable";
        }
        const bool same = fh == hashes.at(r.id) || (fh == "unreadable" && !use_ledger) ||
                          (fh != "unreadable" && same_parameters(parameter_values(nlohmann::json::parse(H5Reader(f.string()).attr_string("/parameters", "json"))),
                                                                 parameter_values(opts.resolve(spec.preset, r.overrides)), r.overrides));
        if (!same)
          clash.push_back("the run file " + f.string() + " was made with other parameters (hash " + fh + ", this study's run has " + hashes.at(r.id) + ")");
      }
    }
    if (!clash.empty()) {
      std::string msg = "study " + spec.name + ": " + std::to_string(clash.size()) + " run(s) exist with other parameters than the study now asks for: ";
      for (std::size_t i = 0; i < clash.size() && i < 3; ++i) msg += clash[i] + "; ";
      throw InputError(msg + "nothing was run. To keep both, give the changed study another name, or use --out and --ledger "
                             "folders of its own; to replace the old results, remove them deliberately (git rm the records).");
    }
    // Complete run files without a record (made before the ledger, or by a runner that was stopped between
    // the run and its record) get their records now.
    for (const auto& r : runs) {
      const fs::path f = dir / (r.id + ".h5");
      if (use_ledger && !ledger.find(spec.name, r.id) && fs::exists(f) && records_run(f.string(), r, "dem.run")) {
        const auto [bid, bh] = base_of(r);
        if (ledger.append(make_record(spec, r, f.string(), file_hash(f.string(), bh), bid, bh))) recorded.push_back(r.id);
      }
    }
  }
  if (opts.record_only)
    return {{"study", spec.name}, {"dir", dir.string()}, {"runs", runs.size()}, {"recorded", recorded},
            {"ledger", use_ledger ? ledger.dir().string() : std::string()}};
  // A base pile is needed as a file while a point of its realisation has still to run.
  std::set<std::string> bases_needed;
  for (const auto& r : runs)
    if (!r.base_id.empty() && !(use_ledger && ledger.find(spec.name, r.id)) && !fs::exists(dir / (r.id + ".h5"))) bases_needed.insert(r.base_id);
  std::vector<std::size_t> first, todo;
  std::size_t skipped = 0;
  std::vector<std::string> reused;  // "id <- source file"
  auto selected = [&](const RunPoint& r) {
    if (r.is_base) return true;
    for (const auto& [key, values] : opts.only) {
      const auto it = std::find_if(r.overrides.begin(), r.overrides.end(), [&](const auto& kv) { return kv.first == key; });
      if (it == r.overrides.end()) return false;
      if (std::none_of(values.begin(), values.end(), [&](const std::string& v) { return same_value(v, it->second); })) return false;
    }
    return true;
  };
  for (const auto& [key, values] : opts.only)
    if (std::none_of(runs.begin(), runs.end(), [&](const RunPoint& r) {
          return !r.is_base && std::any_of(r.overrides.begin(), r.overrides.end(), [&](const auto& kv) { return kv.first == key; });
        }))
      throw InputError("--only " + key + ": no run of study " + spec.name + " sets " + key);
  std::size_t not_selected = 0;
  for (std::size_t i = 0, k = 0, kb = 0; i < runs.size(); ++i) {
    if (!selected(runs[i])) {
      ++not_selected;
      continue;
    }
    const bool grows = (initial && runs[i].id == initial->run_id) || runs[i].is_base;
    const bool mine = grows ? (runs[i].is_base ? static_cast<int>(kb++ % static_cast<std::size_t>(mpi.size)) == mpi.rank : mpi.rank == 0)
                            : static_cast<int>(k++ % static_cast<std::size_t>(mpi.size)) == mpi.rank;
    if (!mine) continue;
    if (fs::exists(dir / (runs[i].id + ".h5"))) ++skipped;
    else if (use_ledger && ledger.find(spec.name, runs[i].id) && !bases_needed.count(runs[i].id)) in_ledger.push_back(runs[i].id);
    else if (const auto src = reusable_run(spec, runs[i], opts.fast, opts.out_dir)) {
      link_run(*src, (dir / (runs[i].id + ".h5")).string());
      reused.push_back(runs[i].id + " <- " + *src);
    } else (grows ? first : todo).push_back(i);
  }
  Progress progress("study " + spec.name + (mpi.active ? " rank " + std::to_string(mpi.rank) : ""),
                    static_cast<double>(first.size() + todo.size()), "runs", 5.0);
  std::vector<std::string> failed;
  std::size_t done = 0;
  std::vector<std::string> resumed;  // runs continued from the checkpoint of a killed study
  auto launch = [&](std::size_t i) {
    const auto& r = runs[i];
    // A run killed with the study continues from its checkpoint (studies/run_command.hpp).
    const auto ckpt = resumable_checkpoint(spec, r, dir);
    if (ckpt) resumed.push_back(r.id);
    return spawn(run_command_line(exe, spec, r, dir, initial, ckpt), (dir / (r.id + ".json")).string(),
                 (dir / (r.id + ".log")).string());
  };
  auto pool = [&](const std::vector<std::size_t>& list) {
    std::map<pid_t, std::size_t> running;
    std::size_t next = 0;
    while ((next < list.size() && !stop_signal()) || !running.empty()) {
      while (!stop_signal() && next < list.size() && static_cast<int>(running.size()) < opts.jobs) {
        const std::size_t i = list[next++];
        running[launch(i)] = i;
      }
      int code = 0;
      const pid_t pid = wait_any_for(code, 30.0);
      if (pid == 0) {  // every 30 s: where each active run stands, by its own log
        std::string line;
        for (const auto& [child, i] : running) {
          double f = 0;
          std::string eta;
          if (run_progress((dir / (runs[i].id + ".log")).string(), f, eta))
            line += " " + runs[i].id + " " + std::to_string(int(100 * f)) + "% (ETA " + eta + ");";
          else
            line += " " + runs[i].id + " starting;";
        }
        std::fprintf(stderr, "\nstudy %s: %zu of %zu runs done; running:%s\n", spec.name.c_str(), done, first.size() + todo.size(), line.c_str());
        continue;
      }
      if (pid < 0) {  // a stop signal: pass it on; each run writes its checkpoint and exits
        if (const int sig = stop_signal())
          for (const auto& [child, i] : running) kill(child, sig);
        continue;
      }
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      if (code != 0) failed.push_back(runs[it->second].id + " (exit " + std::to_string(code) + ", see " + (dir / (runs[it->second].id + ".log")).string() + ")");
      else if (use_ledger) {
        const RunPoint& r = runs[it->second];
        const std::string f = (dir / (r.id + ".h5")).string();
        const auto [bid, bh] = base_of(r);
        const auto ran = parameter_values(nlohmann::json::parse(H5Reader(f).attr_string("/parameters", "json")));
        if (ran != parameter_values(opts.resolve(spec.preset, r.overrides)))
          failed.push_back(r.id + " (its file records other parameters than the study resolved: not recorded)");
        else if (ledger.append(make_record(spec, r, f, file_hash(f, bh), bid, bh)))
          recorded.push_back(r.id);
      }
      running.erase(it);
      progress.update(static_cast<double>(++done));
    }
  };
  auto stopped = [&] {
    const int sig = stop_signal();
    if (!sig) return;
    std::fprintf(stderr, "magpile: study %s stopped by signal %d; the runs it stopped wrote checkpoints. Run the same command "
                         "again to resume.\n", spec.name.c_str(), sig);
    throw ExitCode{128 + sig};
  };
  pool(first);
  stopped();
  mpi.barrier();
  if (initial && !fs::exists(initial->path))
    throw RunError("the initial pile '" + initial->path + "' was not made" +
                   (failed.empty() ? std::string() : ": " + failed.front()) + "; the runs that start from it were not started");
  // A realisation whose base pile was not made cannot run its points: they are reported, the others run.
  std::vector<std::size_t> ready;
  for (auto i : todo) {
    if (!runs[i].base_id.empty() && !fs::exists(dir / (runs[i].base_id + ".h5"))) {
      failed.push_back(runs[i].id + " (not started: its base pile " + runs[i].base_id + " was not made)");
      continue;
    }
    ready.push_back(i);
  }
  pool(ready);
  stopped();
  mpi.barrier();
  nlohmann::json out{{"study", spec.name}, {"fast", opts.fast}, {"dir", dir.string()}, {"runs", runs.size()},
                     {"ran", first.size() + todo.size() - std::min(failed.size(), first.size() + todo.size())}, {"skipped_complete", skipped}, {"not_selected", not_selected}, {"in_ledger", in_ledger}, {"recorded", recorded},
                     {"ledger", use_ledger ? ledger.dir().string() : std::string()}, {"reused", reused}, {"resumed", resumed}, {"failed", failed}};
  if (mpi.rank == 0) {
    try {
      out["aggregate"] = aggregate_study(spec, opts);
    } catch (const InputError& e) {
      if (opts.only.empty()) throw;
      // A subset (--only) may lack what the whole study's aggregation needs (a zero-field run to calibrate from).
      out["aggregate"] = nlohmann::json{{"error", std::string("aggregation of the --only subset: ") + e.what()}};
    }
    // The paired comparison is part of the aggregation; its keys are lifted to the top level.
    for (const char* k : {"paired", "paired_h5", "paired_table", "paired_figure", "paired_groups", "paired_groups_csv", "figure",
                          "figure_error"})
      if (out["aggregate"].contains(k)) {
        out[k] = std::move(out["aggregate"][k]);
        out["aggregate"].erase(k);
      }
  }
  if (!failed.empty()) {
    std::string msg = std::to_string(failed.size()) + " run(s) failed: ";
    for (const auto& f : failed) msg += f + "; ";
    throw RunError(msg + "summary so far: " + out.dump());
  }
  return out;
}

}  // namespace magpile::studies
