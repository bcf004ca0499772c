#include "studies/study_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "studies/compare_spec.hpp"
#include "studies/toml_text.hpp"

namespace magpile::studies {

namespace {

std::vector<std::pair<std::string, std::vector<std::string>>> read_sweep(const toml::table* t, const std::string& where) {
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  if (!t) return out;
  for (const auto& [k, v] : *t) {
    const std::string key(k.str());
    const auto* arr = v.as_array();
    if (!arr || arr->empty()) throw InputError(where + "." + key + ": a sweep needs a non-empty array of values");
    std::vector<std::string> vals;
    for (const auto& e : *arr) vals.push_back(node_text(e, where + "." + key));
    out.emplace_back(key, vals);
  }
  return out;
}

std::string sanitize(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return o;
}

// [base] files: grown piles shipped with the study, one per realisation, each checked now.
void read_base_files(const toml::table& b, StudySpec& s) {
  const std::string field = "study file '" + s.path + "': [base] files";
  const auto* files = b["files"].as_array();
  if (!files) throw InputError(field + " must be a list of pile files (strings)");
  if (b.contains("set") || b.contains("per")) throw InputError(field + " and [base] set/per cannot both be given (the piles are given, not grown)");
  if (s.command != std::vector<std::string>{"dem", "run"}) throw InputError(field + " needs command = [\"dem\", \"run\"]");
  if (!s.initial.empty()) throw InputError(field + " and [study] initial cannot both be given");
  const auto dir = std::filesystem::path(s.path).parent_path();
  for (const auto& e : *files) {
    const auto v = e.value<std::string>();
    if (!v) throw InputError(field + " must be a list of pile files (strings)");
    const auto f = std::filesystem::absolute(dir / *v);
    if (!std::filesystem::is_regular_file(f)) throw InputError(field + ": '" + *v + "' does not exist (looked for " + f.string() + ")");
    const H5Reader r(f.string());  // InputError if unreadable or truncated
    const std::string kind = r.has_attr("/", "kind") ? r.attr_string("/", "kind") : "";
    if ((kind != "dem.pile" && kind != "dem.run") || !r.exists("/final/x"))
      throw InputError(field + ": '" + *v + "' is not a grown pile (kind dem.pile or dem.run with /final): kind '" + kind + "'");
    s.base_files.push_back(f.lexically_normal().string());
    s.base_files_given.push_back(*v);
  }
  const int need = std::max(s.realisations, s.fast_realisations);
  if (s.realisations < 1) throw InputError(field + " needs [study] realisations (realisation k continues the k-th file)");
  if (int(s.base_files.size()) < need)
    throw InputError(field + " holds " + std::to_string(s.base_files.size()) + " piles but the study asks for " + std::to_string(need) +
                     " realisations");
}

}  // namespace

StudySpec load_study(const std::string& path) {
  std::ifstream probe(path);
  if (!probe) throw InputError("cannot read study file '" + path + "'");
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "study file '" << path << "' line " << e.source().begin.line << ": " << e.description();
    throw InputError(os.str());
  }
  static const std::vector<std::string> known = {"study", "set", "sweep", "sweeps", "fast", "base", "aggregate", "compare", "contrast", "plot"};
  for (const auto& [k, v] : t)
    if (std::find(known.begin(), known.end(), std::string(k.str())) == known.end())
      throw InputError("study file '" + path + "': unknown section '" + std::string(k.str()) +
                       "'; valid: study, set, sweep, sweeps, fast, base, aggregate, compare, contrast, plot");
  StudySpec s;
  s.path = path;
  const auto* st = t["study"].as_table();
  if (!st) throw InputError("study file '" + path + "' has no [study] section");
  // A misspelt key would silently do nothing (a misspelt [fast] entry would launch the full study).
  auto only_keys = [&](const toml::table* tab, const std::string& section, const std::vector<std::string>& valid) {
    if (!tab) return;
    for (const auto& [k, v] : *tab)
      if (std::find(valid.begin(), valid.end(), std::string(k.str())) == valid.end()) {
        std::string list;
        for (const auto& x : valid) list += (list.empty() ? "" : ", ") + x;
        throw InputError("study file '" + path + "': unknown key '" + std::string(k.str()) + "' in [" + section + "]; valid: " + list);
      }
  };
  only_keys(st, "study", {"name", "title", "reproduces", "thesis", "expected_runtime", "command", "preset", "paired", "paired_R_min",
                          "initial", "reuse", "realisations", "campaign"});
  only_keys(t["fast"].as_table(), "fast", {"set", "sweep", "initial", "realisations", "base_set"});
  only_keys(t["base"].as_table(), "base", {"set", "per", "files"});
  only_keys(t["aggregate"].as_table(), "aggregate", {"x", "columns"});
  only_keys(t["plot"].as_table(), "plot", {"x_label", "y_label", "reference_x", "reference_y", "reference_column", "reference_label",
                                          "script", "sweep_panels"});
  if (const auto* c = t["compare"].as_table())
    for (const auto& [k, v] : *c) only_keys(v.as_table(), "compare." + std::string(k.str()), {"slope", "mean", "sign", "minimum", "tolerance", "x_min", "x_max", "group", "trend", "law", "figure", "select"});
  s.name = (*st)["name"].value_or(std::string());
  if (s.name.empty()) throw InputError("study file '" + path + "': [study] name is required");
  s.title = (*st)["title"].value_or(std::string());
  s.reproduces = (*st)["reproduces"].value_or(std::string());
  s.thesis = (*st)["thesis"].value_or(std::string());
  s.expected_runtime = (*st)["expected_runtime"].value_or(std::string());
  s.preset = (*st)["preset"].value_or(std::string("2d"));
  s.paired = (*st)["paired"].value_or(false);
  s.paired_R_min = (*st)["paired_R_min"].value_or(0.0);
  if (const auto* n = st->get("initial")) {
    const auto v = n->value<std::string>();
    if (!v) throw InputError("study file '" + path + "': [study] initial must be a string (a run name or a path)");
    s.initial = *v;
  }
  if (const auto* n = st->get("reuse")) {
    const auto* arr = n->as_array();
    if (!arr) throw InputError("study file '" + path + "': [study] reuse must be a list of study names, e.g. [\"fig4_5\"]");
    for (const auto& e : *arr) {
      const auto v = e.value<std::string>();
      if (!v || v->empty()) throw InputError("study file '" + path + "': [study] reuse entries must be study names (strings)");
      if (*v == s.name) throw InputError("study file '" + path + "': [study] reuse names the study itself ('" + *v + "')");
      s.reuse.push_back(*v);
    }
  }
  if (const auto* n = st->get("campaign")) {
    const auto v = n->value<std::string>();
    if (!v || v->empty() || *v == s.name)
      throw InputError("study file '" + path + "': [study] campaign must name another study (the full one this study shortens)");
    s.campaign = *v;
  }
  auto read_count = [&](const toml::node* n, const std::string& field) {
    if (!n) return 0;
    const auto v = n->value<int64_t>();
    if (!n->is_integer() || !v || *v < 1 || *v > 10000)
      throw InputError("study file '" + path + "': " + field + " must be a whole number from 1 to 10000");
    return static_cast<int>(*v);
  };
  s.realisations = read_count(st->get("realisations"), "[study] realisations");
  if (const auto* cmd = (*st)["command"].as_array())
    for (const auto& e : *cmd) s.command.push_back(e.value_or(std::string()));
  if (s.command.empty()) throw InputError("study file '" + path + "': [study] command = [\"dem\", \"run\"] (for example) is required");
  s.set = read_set(t["set"].as_table(), path + ": set");
  s.sweep = read_sweep(t["sweep"].as_table(), path + ": sweep");
  if (const auto* arr = t["sweeps"].as_array())
    for (const auto& e : *arr) {
      if (!e.as_table()) throw InputError(path + ": [[sweeps]] entries must be tables");
      s.sweeps.push_back(read_sweep(e.as_table(), path + ": sweeps"));
    }
  if (const auto* f = t["fast"].as_table()) {
    s.fast_set = read_set((*f)["set"].as_table(), path + ": fast.set");
    s.fast_sweep = read_sweep((*f)["sweep"].as_table(), path + ": fast.sweep");
    s.fast_realisations = read_count(f->get("realisations"), "[fast] realisations");
    s.fast_base_set = read_set((*f)["base_set"].as_table(), path + ": fast.base_set");
    if (const auto* n = f->get("initial")) {
      const auto v = n->value<std::string>();
      if (!v) throw InputError("study file '" + path + "': [fast] initial must be a string (a run name, a path or \"\")");
      s.fast_initial_given = true;
      s.fast_initial = *v;
    }
  }
  if (const auto* b = t["base"].as_table(); b && b->contains("files")) {
    read_base_files(*b, s);
  } else if (b) {
    s.has_base = true;
    s.base_set = read_set((*b)["set"].as_table(), path + ": base.set");
    if (const auto* per = (*b)["per"].as_array())
      for (const auto& e : *per) {
        const auto v = e.value<std::string>();
        if (!v) throw InputError("study file '" + path + "': [base] per must be a list of swept keys (strings)");
        s.base_per.push_back(*v);
      }
    if (s.command != std::vector<std::string>{"dem", "run"})
      throw InputError("study file '" + path + "': [base] needs command = [\"dem\", \"run\"]");
    if (s.realisations < 1) throw InputError("study file '" + path + "': [base] needs [study] realisations (each realisation grows its own base pile)");
    if (!s.initial.empty()) throw InputError("study file '" + path + "': [base] and [study] initial cannot both be given");
  }
  if (const auto* a = t["aggregate"].as_table()) {
    s.x = (*a)["x"].value_or(std::string());
    if (const auto* cols = (*a)["columns"].as_array())
      for (const auto& e : *cols) s.columns.push_back(e.value_or(std::string()));
  }
  if (const auto* c = t["compare"].as_table())
    for (const auto& [k, v] : *c) {
      if (!v.as_table()) throw InputError(path + ": compare." + std::string(k.str()) + " must be a table");
      s.compare.push_back(read_comparison(*v.as_table(), std::string(k.str()), s, path));
    }
  if (const auto* p = t["plot"].as_table())
    for (const auto& [k, v] : *p) s.plot[std::string(k.str())] = node_text(v, path + ": plot");
  if (s.plot.contains("script")) {
    // A figure of another kind than the ensemble panels (e.g. profiles against height): a plotting script
    // beside the study file, reading the ensemble table as plot_ensemble.py does.
    const std::string& script = s.plot["script"];
    if (!is_plot_script_beside(path, script))
      throw InputError("study file '" + path + "': plot.script = '" + script + "' must name a plot_*.py file beside the study file");
  }
  s.contrasts = read_contrasts(path);
  return s;
}

bool is_plot_script_beside(const std::string& study_path, const std::string& script) {
  const bool plain = script.starts_with("plot_") && script.ends_with(".py") && script.find('/') == std::string::npos;
  return plain && std::filesystem::is_regular_file(std::filesystem::path(study_path).parent_path() / script);
}

std::string ensemble_plot_script(const StudySpec& spec) {
  if (const auto it = spec.plot.find("script"); it != spec.plot.end()) return it->second;
  return spec.contrasts.empty() ? "plot_ensemble.py" : "plot_contrasts.py";
}

namespace {
void merge_set(std::vector<std::pair<std::string, std::string>>& set, const std::vector<std::pair<std::string, std::string>>& over) {
  for (const auto& [k, v] : over) {
    bool replaced = false;
    for (auto& e : set) if (e.first == k) { e.second = v; replaced = true; }
    if (!replaced) set.emplace_back(k, v);
  }
}

std::vector<RunPoint> expand_points(const StudySpec& s, bool fast);
}  // namespace

bool is_base_point(const std::string& point) { return point == "base" || point.rfind("base_", 0) == 0; }

int realisations_of(const StudySpec& s, bool fast) { return fast && s.fast_realisations > 0 ? s.fast_realisations : s.realisations; }

std::vector<RunPoint> expand(const StudySpec& s, bool fast) {
  auto points = expand_points(s, fast);
  const int n = realisations_of(s, fast);
  if (n < 1) {
    for (auto& p : points) p.point = p.id;
    return points;
  }
  // seed0: the study's own sim.seed if it sets one (fast mode's if that does), else 1.
  long long seed0 = 1;
  auto set = s.set;
  if (fast) merge_set(set, s.fast_set);
  for (const auto& [k, v] : set)
    if (k == "sim.seed") seed0 = std::atoll(v.c_str());
  std::vector<RunPoint> out;
  auto with_seed = [&](RunPoint r, int k) {
    r.realisation = k;
    bool replaced = false;
    for (auto& e : r.overrides) if (e.first == "sim.seed") { e.second = std::to_string(seed0 + k); replaced = true; }
    if (!replaced) r.overrides.emplace_back("sim.seed", std::to_string(seed0 + k));
    r.id = r.point + ".r" + std::to_string(k);
    return r;
  };
  // The base pile of a point: "base", or with [base] per its values of those keys ("base_<key>_<value>").
  auto base_overrides = [&](const RunPoint& p) {
    std::vector<std::pair<std::string, std::string>> combo;
    for (const auto& key : s.base_per)
      for (const auto& [k, v] : p.overrides)
        if (k == key) combo.emplace_back(k, v);
    std::string name = "base";
    for (const auto& [k, v] : combo) name += "_" + sanitize(k + "=" + v);
    return std::make_pair(name, combo);
  };
  if (s.has_base) {
    std::vector<std::string> seen;
    for (const auto& p : points) {
      const auto [name, combo] = base_overrides(p);
      if (std::find(seen.begin(), seen.end(), name) != seen.end()) continue;
      seen.push_back(name);
      auto bset = set;
      merge_set(bset, combo);
      merge_set(bset, s.base_set);
      if (fast) merge_set(bset, s.fast_base_set);
      for (int k = 0; k < n; ++k) out.push_back(with_seed(RunPoint{bset, "", name, -1, true, "", "", ""}, k));
    }
  }
  for (int k = 0; k < n; ++k)
    for (const auto& p : points) {
      RunPoint r = p;
      r.point = p.id;
      r = with_seed(r, k);
      if (s.has_base) r.base_id = base_overrides(p).first + ".r" + std::to_string(k);
      if (!s.base_files.empty()) {
        r.initial_file = s.base_files[std::size_t(k)];
        r.initial_given = s.base_files_given[std::size_t(k)];
      }
      out.push_back(r);
    }
  return out;
}

namespace {
std::vector<RunPoint> expand_points(const StudySpec& s, bool fast) {
  auto set = s.set;
  auto sweep = s.sweep;
  if (fast) {
    for (const auto& [k, v] : s.fast_set) {
      bool replaced = false;
      for (auto& e : set) if (e.first == k) { e.second = v; replaced = true; }
      if (!replaced) set.emplace_back(k, v);
    }
    for (const auto& [k, v] : s.fast_sweep) {
      bool replaced = false;
      for (auto& e : sweep) if (e.first == k) { e.second = v; replaced = true; }
      if (!replaced) sweep.emplace_back(k, v);
    }
  }
  auto product = [&](const std::vector<std::pair<std::string, std::vector<std::string>>>& sw) {
    std::vector<RunPoint> runs{RunPoint{set, "", "", -1, false, "", "", ""}};
    for (const auto& [key, values] : sw) {
      std::vector<RunPoint> next;
      for (const auto& r : runs)
        for (const auto& v : values) {
          RunPoint n = r;
          // A key the study's [set] sets too takes the sweep's value in place: one setting per key, so that
          // what a run's overrides say is what it runs (the checkpoint and --only checks read them).
          const auto same = std::find_if(n.overrides.begin(), n.overrides.end(), [&](const auto& kv) { return kv.first == key; });
          if (same != n.overrides.end()) same->second = v;
          else n.overrides.emplace_back(key, v);
          n.id += (n.id.empty() ? "" : "_") + sanitize(key + "=" + v);
          next.push_back(n);
        }
      runs = next;
    }
    if (runs.size() == 1 && runs[0].id.empty()) runs[0].id = "single";
    return runs;
  };
  if (s.sweeps.empty() || (fast && !s.fast_sweep.empty())) return product(sweep);
  // Union of the [[sweeps]] products (each combined with [sweep]); the same point twice runs once.
  std::vector<RunPoint> all;
  for (auto sw : s.sweeps) {
    for (const auto& e : sweep)
      if (std::none_of(sw.begin(), sw.end(), [&](const auto& x) { return x.first == e.first; })) sw.push_back(e);
    for (auto& r : product(sw))
      if (std::none_of(all.begin(), all.end(), [&](const RunPoint& a) { return a.id == r.id; })) all.push_back(r);
  }
  return all;
}
}  // namespace

std::optional<InitialPile> resolve_initial(const StudySpec& s, bool fast, const std::string& study_dir) {
  const std::string name = fast && s.fast_initial_given ? s.fast_initial : s.initial;
  if (name.empty()) return std::nullopt;
  const std::string field = std::string(fast && s.fast_initial_given ? "[fast]" : "[study]") + " initial = '" + name + "'";
  if (s.command != std::vector<std::string>{"dem", "run"})
    throw InputError("study file '" + s.path + "': " + field + " needs command = [\"dem\", \"run\"]");
  const std::string id = name.size() > 3 && name.ends_with(".h5") ? name.substr(0, name.size() - 3) : name;
  for (const auto& r : expand(s, fast))
    if (r.id == id) return InitialPile{(std::filesystem::path(study_dir) / (id + ".h5")).string(), id};
  std::vector<std::filesystem::path> tried{std::filesystem::path(study_dir) / name,
                                           std::filesystem::path(study_dir) / (name + ".h5"), std::filesystem::path(name)};
  for (const auto& f : tried) {
    if (!std::filesystem::is_regular_file(f)) continue;
    const H5Reader r(f.string());  // InputError if unreadable or truncated
    const std::string kind = r.has_attr("/", "kind") ? r.attr_string("/", "kind") : "";
    if ((kind != "dem.run" && kind != "dem.pile") || !r.exists("/final/x"))
      throw InputError("study file '" + s.path + "': " + field + ": '" + f.string() + "' is not a DEM pile run (kind dem.run, or dem.pile from `magpile dem keep`, with /final)");
    return InitialPile{std::filesystem::absolute(f).string(), ""};
  }
  throw InputError("study file '" + s.path + "': " + field + " is neither a run of this study (" +
                   (fast ? "fast mode" : "full mode") + ") nor a file: tried " + tried[0].string() + ", " +
                   tried[1].string() + " and " + tried[2].string());
}

// Two --set texts name the same value: equal as numbers where both are numbers, else equal as text.
bool same_value(const std::string& a, const std::string& b) {
  char* ea = nullptr;
  char* eb = nullptr;
  const double x = std::strtod(a.c_str(), &ea), y = std::strtod(b.c_str(), &eb);
  const bool num_a = !a.empty() && *ea == '\0', num_b = !b.empty() && *eb == '\0';
  if (num_a && num_b) return x == y;
  return a == b;
}

bool records_run(const std::string& file, const RunPoint& run, const std::string& kind) {
  try {
    const H5Reader r(file);
    if (!r.has_attr("/", "kind") || r.attr_string("/", "kind") != kind) return false;
    for (const auto& [k, v] : run.overrides) {
      if (!r.has_attr("/parameters", k)) return false;
      if (r.attr_is_string("/parameters", k)) {
        if (r.attr_string("/parameters", k) != v) return false;
        continue;
      }
      if (v.find(',') != std::string::npos) {  // a vector (magnet.field_direction = "1,0,0"), stored as numbers
        std::vector<double> want;
        for (std::size_t i = 0; i <= v.size();) {
          const std::size_t j = std::min(v.find(',', i), v.size());
          want.push_back(std::strtod(v.substr(i, j - i).c_str(), nullptr));
          i = j + 1;
        }
        const auto got = r.attr_doubles("/parameters", k);
        if (got.size() != want.size()) return false;
        for (std::size_t i = 0; i < got.size(); ++i)
          if (std::abs(got[i] - want[i]) > 1e-12 * std::max(std::abs(want[i]), 1e-300)) return false;
        continue;
      }
      char* end = nullptr;
      const double want = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0') {
        // Booleans are stored as integers.
        if (v == "true" || v == "false") {
          if (r.attr_double("/parameters", k) != (v == "true" ? 1.0 : 0.0)) return false;
          continue;
        }
        return false;
      }
      const double got = r.attr_double("/parameters", k);
      if (std::abs(got - want) > 1e-12 * std::max(std::abs(want), 1e-300)) return false;
    }
    return true;
  } catch (const InputError&) {
    return false;  // unreadable or truncated: not this run (it is made again)
  }
}

std::optional<SharedRun> same_run_in(const StudySpec& s, const RunPoint& run, bool fast, const ParameterValues& values,
                                     const std::map<std::string, SharedRun>& shared_bases, const std::string& out_dir) {
  // A run that starts from a named initial pile or a shipped pile file is not shared; a point continuing a
  // base pile is, when its base pile is shared with the other study's and the other run continues that one.
  auto has_initial = [fast](const StudySpec& x) { return !(fast && x.fast_initial_given ? x.fast_initial : x.initial).empty(); };
  if (has_initial(s) || !run.initial_file.empty()) return std::nullopt;
  const SharedRun* base = nullptr;
  if (!run.base_id.empty()) {
    const auto it = shared_bases.find(run.base_id);
    if (it == shared_bases.end()) return std::nullopt;
    base = &it->second;
  }
  const nlohmann::json want = values ? values(s.preset, run.overrides) : nlohmann::json();
  auto same_overrides = [&](const RunPoint& r) {
    return r.overrides.size() == run.overrides.size() &&
           std::all_of(run.overrides.begin(), run.overrides.end(), [&](const auto& kv) {
             return std::any_of(r.overrides.begin(), r.overrides.end(),
                                [&](const auto& ov) { return ov.first == kv.first && same_value(ov.second, kv.second); });
           });
  };
  for (const auto& name : s.reuse) {
    const auto other_path = std::filesystem::path(s.path).parent_path() / (name + ".toml");
    if (!std::filesystem::exists(other_path))
      throw InputError("study file '" + s.path + "': [study] reuse = '" + name + "': no study file " + other_path.string());
    const StudySpec o = load_study(other_path.string());
    if (o.command != s.command || o.preset != s.preset || has_initial(o)) continue;
    const auto o_dir = std::filesystem::path(out_dir) / (o.name + (fast ? "-fast" : ""));
    // The other run continues the same base pile: the one this run's base is shared from, or that pile
    // under the other study's own name (it shares it too, from a third study): the same file.
    auto same_base = [&](const RunPoint& r) {
      if (!base) return r.base_id.empty();
      if (r.base_id.empty()) return false;
      if (o.name == base->study) return r.base_id == base->run_id;
      std::error_code ec;
      const auto f = o_dir / (r.base_id + ".h5");
      return std::filesystem::exists(f, ec) && std::filesystem::equivalent(f, base->file, ec);
    };
    for (const auto& r : expand(o, fast)) {
      if (!r.initial_file.empty() || !same_base(r)) continue;
      if (values ? values(o.preset, r.overrides) != want : !same_overrides(r)) continue;
      return SharedRun{o.name, r.id, (o_dir / (r.id + ".h5")).string()};
    }
  }
  return std::nullopt;
}

std::optional<SharedRun> reusable_run(const StudySpec& s, const RunPoint& run, bool fast, const std::string& out_dir,
                                      const ParameterValues& values, const std::map<std::string, SharedRun>& shared_bases) {
  auto same = same_run_in(s, run, fast, values, shared_bases, out_dir);
  if (!same || !std::filesystem::is_regular_file(same->file) || !records_run(same->file, run, "dem.run")) return std::nullopt;
  return same;
}

}  // namespace magpile::studies
