// `magpile study run studies/X.toml [--fast] [--jobs N] [--out DIR] [--plan] [--json]`: run a paired study
// (see studies/study_spec.hpp for the file format); `magpile study list` lists the studies in a folder.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/command.hpp"
#include "app/install_paths.hpp"
#include "core/errors.hpp"
#include "core/progress.hpp"
#include "studies/study_runner.hpp"

namespace magpile::app {
namespace {

struct Opts {
  std::string file;
  studies::RunnerOptions r;
  bool json = false;
  bool aggregate_only = false;
  std::string dir = "studies";
  std::vector<std::string> only;
};

// study run --plan: one line per run, then what is left and its estimated cost.
void print_plan(const studies::StudySpec& spec, const nlohmann::json& out) {
  std::cout << "study " << spec.name << ": the plan (nothing run, nothing written)\n";
  for (const auto& r : out["runs"]) {
    std::cout << "  " << r["run"].get<std::string>() << ": " << r["status"].get<std::string>();
    if (r.contains("estimate_kind")) {
      std::cout << ", ~" << (r["estimated_cpu_s"].is_number() ? Progress::hms(r["estimated_cpu_s"].get<double>()) : std::string("? (no completed run of its kind)"))
                << " CPU (" << r["estimate_kind"].get<std::string>() << ", from " << r["estimate_basis"] << " record(s))";
      if (r["checkpoint"].get<bool>()) std::cout << "; resumes from its checkpoint (less)";
    }
    std::cout << "\n";
  }
  std::cout << out["pending"] << " run(s) to make (h:mm:ss): ~" << Progress::hms(out["estimated_cpu_s"].get<double>()) << " CPU, ~"
            << Progress::hms(out["estimated_wall_s"].get<double>()) << " with --jobs " << out["jobs"];
  if (out["unestimated"].get<std::size_t>() > 0) std::cout << " (" << out["unestimated"] << " of them not estimated)";
  std::cout << "\n";
}

void run(const Opts& o) {
  const auto spec = studies::load_study(resolve_study_file(o.file));
  // The continuum side of a paired study uses the study's own preset and settings.
  std::vector<std::string> sets;
  for (const auto& [k, v] : spec.set) sets.push_back(k + "=" + v);
  const Params base = Params::resolve(full_schema(), spec.preset, std::nullopt, sets);
  auto r = o.r;
  r.base = &base;
  r.resolve = [](const std::string& preset, const std::vector<std::pair<std::string, std::string>>& kv) {
    std::vector<std::string> texts;
    for (const auto& [k, v] : kv) texts.push_back(k + "=" + v);
    return Params::resolve(full_schema(), preset, std::nullopt, texts).to_json();
  };
  for (const auto& e : o.only) {
    const auto eq = e.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == e.size())
      throw InputError("--only '" + e + "': expected key=value[,value...], e.g. --only magnet.R=0,5,10");
    std::vector<std::string> vals;
    std::string rest = e.substr(eq + 1);
    for (std::size_t a = 0; a <= rest.size();) {
      const auto c = rest.find(',', a);
      vals.push_back(rest.substr(a, c == std::string::npos ? std::string::npos : c - a));
      if (c == std::string::npos) break;
      a = c + 1;
    }
    r.only.emplace_back(e.substr(0, eq), vals);
  }
  const auto out = o.aggregate_only ? studies::aggregate_study(spec, r) : studies::run_study(spec, r);
  // Under mpirun every rank runs its share; rank 0 aggregates and speaks for the study, so stdout holds
  // one summary (the others say on stderr what they did).
  if (out.contains("mpi") && out["mpi"].value("rank", 0) != 0) {
    std::cerr << "study " << spec.name << ": rank " << out["mpi"]["rank"] << " ran " << out["ran"] << " run(s); rank 0 reports\n";
    return;
  }
  if (o.json) {
    print_json(out);
    return;
  }
  if (o.r.plan_only) return print_plan(spec, out);
  // A readable summary; --json gives everything.
  const auto& agg = out.contains("aggregate") ? out["aggregate"] : out;
  std::cout << "study " << spec.name << ": " << spec.title << "\n";
  if (out.contains("ran"))
    std::cout << "runs: " << out["runs"] << " in all, " << out["ran"] << " ran, " << out["skipped_complete"] << " already complete, "
              << out["in_ledger"].size() << " already in the ledger, " << out["failed"].size() << " failed\n";
  if (agg.contains("ensemble_table")) std::cout << "\n" << agg["ensemble_table"].get<std::string>() << "\n";
  if (agg.contains("campaign_table")) std::cout << "\n" << agg["campaign_table"].get<std::string>() << "\n";
  if (out.contains("paired_table")) std::cout << "\n" << out["paired_table"].get<std::string>() << "\n";
  for (const char* k : {"dir", "ledger", "figure", "ensemble_figure", "paired_figure"}) {
    const auto& from = out.contains(k) ? out : agg;  // the runs' part or the aggregate's
    if (from.contains(k) && from[k].is_string() && !from[k].get<std::string>().empty()) std::cout << k << ": " << from[k].get<std::string>() << "\n";
  }
  if (agg.contains("summary_md")) std::cout << "summary: " << agg["summary_md"].get<std::string>() << "\n";
}

void list(const Opts& o) {
  // From any folder: ./studies if there is one, else the installed study files or those of the source tree this
  // binary was built from (app/install_paths.hpp).
  std::string dir = o.dir;
  if (dir == "studies" && !std::filesystem::is_directory(dir) && std::filesystem::is_directory(studies_dir())) dir = studies_dir().string();
  if (!std::filesystem::is_directory(dir)) throw InputError("study folder '" + dir + "' does not exist (--dir)");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  nlohmann::json j = nlohmann::json::array();
  for (const auto& path : files) {
    const std::filesystem::directory_entry e(path);
    const auto s = studies::load_study(e.path().string());
    j.push_back({{"file", e.path().string()}, {"name", s.name}, {"title", s.title}, {"expected_runtime", s.expected_runtime},
                 {"runs", studies::expand(s, false).size()}, {"fast_runs", studies::expand(s, true).size()}});
  }
  if (o.json) print_json(j);
  else for (const auto& s : j) std::cout << s["name"].get<std::string>() << ": " << s["title"].get<std::string>() << " (" << s["runs"] << " runs, " << s["expected_runtime"].get<std::string>() << ")\n";
}

const RegisterCommand reg("study", [](CLI::App& root) {
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand("study", "run the paired studies that reproduce the thesis's figures");
  cmd->require_subcommand(1);
  auto* r = cmd->add_subcommand("run", "run (or resume) a study and aggregate it");
  r->add_option("file", o->file, "study TOML file (studies/*.toml; from another folder, the installed ones)")->required();
  r->add_flag("--fast", o->r.fast, "the study's fast mode (small, for tests)");
  r->add_option("--jobs,-j", o->r.jobs, "runs at once (per MPI rank under mpirun)")->capture_default_str();
  r->add_option("--out,--output,-o", o->r.out_dir, "output folder (one sub-folder per study)")->capture_default_str();
  r->add_option("--ledger", o->r.ledger_dir, "results ledger folder (default: results/ beside studies/; fast mode: inside the output folder)");
  r->add_option("--only", o->only, "run only the points with these sweep values: --only magnet.R=0,5,10 (repeatable)");
  r->add_flag("--aggregate-only", o->aggregate_only, "do not run; aggregate the runs already there");
  r->add_flag("--plan", o->r.plan_only,
              "run and write nothing: which runs are complete, shared or still to make, and their CPU time estimated from the "
              "ledger's completed runs of the same kind");
  r->add_flag("!--no-plot", o->r.plot, "skip the PNG figure");
  r->add_flag("--json", o->json, "one JSON object on stdout");
  r->callback([o] { run(*o); });
  auto* l = cmd->add_subcommand("list", "list the studies in a folder");
  l->add_option("--dir", o->dir, "folder")->capture_default_str();
  l->add_flag("--json", o->json, "one JSON object on stdout");
  l->callback([o] { list(*o); });
});

}  // namespace
}  // namespace magpile::app
