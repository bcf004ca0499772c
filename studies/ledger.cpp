#include "studies/ledger.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "coupling/run_summary.hpp"

namespace fs = std::filesystem;

namespace magpile::studies {

nlohmann::json parameter_values(const nlohmann::json& params_json) {
  nlohmann::json v = nlohmann::json::object();
  for (const auto& [k, e] : params_json.items()) v[k] = e.is_object() && e.contains("value") ? e["value"] : e;
  return v;
}

std::string parameter_hash(const nlohmann::json& values, const std::string& base_hash) {
  std::string text = values.dump();  // nlohmann's objects are ordered by key: a canonical text
  if (!base_hash.empty()) text += "|continues:" + base_hash;
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

std::string file_hash(const std::string& run_file, const std::string& base_hash) {
  const H5Reader r(run_file);
  return parameter_hash(parameter_values(nlohmann::json::parse(r.attr_string("/parameters", "json"))), base_hash);
}

bool same_parameters(const nlohmann::json& recorded_values, const nlohmann::json& current_values,
                     const std::vector<std::pair<std::string, std::string>>& overrides) {
  for (const auto& [k, v] : recorded_values.items())
    if (!current_values.contains(k) || current_values[k] != v) return false;
  for (const auto& [k, v] : current_values.items())
    if (!recorded_values.contains(k) &&
        std::any_of(overrides.begin(), overrides.end(), [&](const auto& kv) { return kv.first == k; }))
      return false;
  return true;
}

fs::path Ledger::record_path(const std::string& study, const std::string& run_id) const { return dir_ / study / (run_id + ".json"); }

std::optional<nlohmann::json> Ledger::find(const std::string& study, const std::string& run_id) const {
  const fs::path p = record_path(study, run_id);
  if (!fs::exists(p)) return std::nullopt;
  std::ifstream in(p);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("results ledger record '" + p.string() + "' is not valid JSON (" + e.what() + ")");
  }
}

std::vector<nlohmann::json> Ledger::records(const std::string& study) const {
  std::vector<fs::path> files;
  if (fs::is_directory(dir_ / study))
    for (const auto& e : fs::directory_iterator(dir_ / study))
      if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<nlohmann::json> out;
  for (const auto& f : files) {
    std::ifstream in(f);
    try {
      out.push_back(nlohmann::json::parse(in));
    } catch (const nlohmann::json::exception& e) {
      throw InputError("results ledger record '" + f.string() + "' is not valid JSON (" + e.what() + ")");
    }
  }
  return out;
}

std::vector<std::string> Ledger::studies() const {
  std::vector<std::string> s;
  if (fs::is_directory(dir_))
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.is_directory()) s.push_back(e.path().filename().string());
  std::sort(s.begin(), s.end());
  return s;
}

bool Ledger::append(const nlohmann::json& record) const {
  const std::string study = record.at("study"), id = record.at("run_id");
  const fs::path dst = record_path(study, id);
  std::error_code ec;
  fs::create_directories(dst.parent_path(), ec);
  if (ec) throw RunError("results ledger: cannot create folder '" + dst.parent_path().string() + "': " + ec.message());
  if (fs::exists(dst)) return false;
  const fs::path tmp = dst.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp);
    out << record.dump(1) << "\n";
    out.flush();
    if (!out) {
      const int err = errno;
      fs::remove(tmp, ec);
      throw RunError("results ledger: cannot write '" + tmp.string() + "': " + std::strerror(err));
    }
  }
  // link() fails if the record exists: two runners appending the same run cannot both succeed.
  if (::link(tmp.c_str(), dst.c_str()) != 0) {
    const int err = errno;
    fs::remove(tmp, ec);
    if (err == EEXIST) return false;
    throw RunError("results ledger: cannot place '" + dst.string() + "': " + std::strerror(err));
  }
  fs::remove(tmp, ec);
  return true;
}

namespace {
nlohmann::json value_of(const std::string& text) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (!text.empty() && *end == '\0') return x;
  if (text == "true" || text == "false") return text == "true";
  return text;
}

// What names the run within its study: the study, run, point, realisation, swept values, overrides and protocol.
void set_identity(nlohmann::json& rec, const StudySpec& spec, const RunPoint& run, const std::string& base_run,
                  const std::string& base_hash) {
  rec["schema"] = kRecordSchema;
  rec["study"] = spec.name;
  rec["run_id"] = run.id;
  rec["point"] = run.point;
  rec["realisation"] = run.realisation;
  nlohmann::json swept = nlohmann::json::object(), over = nlohmann::json::object();
  for (const auto& [k, v] : run.overrides) over[k] = value_of(v);
  for (const auto& [k, vals] : spec.sweep) swept[k] = over.contains(k) ? over[k] : nullptr;
  for (const auto& sw : spec.sweeps)
    for (const auto& [k, vals] : sw) swept[k] = over.contains(k) ? over[k] : nullptr;
  rec["swept"] = swept;
  rec["overrides"] = over;
  rec["protocol"] = base_run.empty() ? nlohmann::json{{"kind", "grown"}}
                                     : nlohmann::json{{"kind", "continued"}, {"base_run", base_run}, {"base_hash", base_hash}};
  if (run.is_base) rec["protocol"]["base_of_realisation"] = run.realisation;
}
}  // namespace

nlohmann::json shared_record(const StudySpec& spec, const RunPoint& run, const nlohmann::json& other, const std::string& base_run,
                             const std::string& base_hash) {
  nlohmann::json rec = other;
  set_identity(rec, spec, run, base_run, base_hash);
  rec["shared_from"] = other.value("study", std::string("?")) + "/" + other.value("run_id", std::string("?"));
  return rec;
}

nlohmann::json make_record(const StudySpec& spec, const RunPoint& run, const std::string& run_file, const std::string& hash,
                           const std::string& base_run, const std::string& base_hash) {
  const H5Reader r(run_file);
  nlohmann::json rec;
  set_identity(rec, spec, run, base_run, base_hash);
  rec["param_hash"] = hash;
  rec["seed"] = r.attr_int("/parameters", "sim.seed");
  nlohmann::json prov;
  for (const char* k : {"git_commit", "build_type", "build_flags", "compiler", "vector_isa", "simd_target", "command_line", "cpu_model", "magpile_version", "created_utc"})
    prov[k] = r.has_attr("/", k) ? nlohmann::json(r.attr_string("/", k)) : nlohmann::json(nullptr);
  prov["git_dirty"] = r.has_attr("/", "git_dirty") ? nlohmann::json(r.attr_int("/", "git_dirty") != 0) : nlohmann::json(nullptr);
  // Which builds stepped the run, when it was resumed from a checkpoint (particles/dem_io.hpp RunCost): the
  // commit above is the one that finished it.
  if (r.has_attr("/summary", "segments")) prov["segments"] = nlohmann::json::parse(r.attr_string("/summary", "segments"));
  rec["provenance"] = prov;
  rec["parameters"] = parameter_values(nlohmann::json::parse(r.attr_string("/parameters", "json")));
  rec.update(r.attr_string("/", "kind") == "dem.bed" ? coupling::summarize_dem_bed(run_file) : coupling::summarize_dem_run(run_file));
  return rec;
}

}  // namespace magpile::studies
