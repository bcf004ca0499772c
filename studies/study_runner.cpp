#include "studies/study_runner.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "slipmodel/ensemble.hpp"
#include "slipmodel/fit_line.hpp"
#include "studies/ensemble_table.hpp"
#include "studies/study_ensemble.hpp"
#include "studies/ledger.hpp"
#include "studies/runner_internal.hpp"
#include "studies/study_paired.hpp"

namespace fs = std::filesystem;

namespace magpile::studies {

namespace detail {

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
bool is_bed_study(const StudySpec& spec) { return spec.command == std::vector<std::string>{"dem", "bed"}; }
bool records_in_ledger(const StudySpec& spec) { return is_pile_study(spec) || is_bed_study(spec); }
std::string run_file_kind(const StudySpec& spec) { return is_bed_study(spec) ? "dem.bed" : "dem.run"; }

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

}  // namespace detail

using namespace detail;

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
      v["verdict"] = !std::isfinite(value) ? "too few runs"
                     : !std::isfinite(err) ? "inconclusive (no error)"
                     : cmp.sign.empty()    ? slip::verdict(value, err, cmp.expected, cmp.tolerance)
                                           : slip::sign_verdict(value, err, cmp.sign == "negative" ? -1 : 1);
      verdicts.push_back(v);
    }
  }
  out["comparisons"] = verdicts;
  if (ensemble_study && records_in_ledger(spec)) {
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
    if (paired.json.contains("prediction")) {
      const auto& f = paired.json["prediction"];
      md << "\n## The continuum's forecast, calibrated at R = 0 (coupling/predict.hpp)\n\n"
         << (f.contains("markdown") ? f["markdown"].get<std::string>() : "Not possible: " + f.value("error", std::string("?")) + "\n");
    }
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

}  // namespace magpile::studies
