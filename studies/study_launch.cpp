// run_study: the runs of a study, each one child process (docs/process-interface.md), in the order
//  1. check: the run command exists, every run's parameters resolve (their hashes), the folder and
//     its lock, and nothing on disk or in the ledger was made with other parameters (refused whole);
//  2. record: complete run files without a ledger record get one;
//  3. plan: which runs still have to run (not selected by --only, complete, in the ledger, reusable
//     from another study), the piles others start from first, and this MPI rank's share;
//  4. run: a pool of --jobs children, each recorded in the ledger as it finishes, signals passed on;
//  5. report: the summary JSON and, on rank 0, the study's aggregation.
// With RunnerOptions::plan_only (study run --plan) it stops after 1 and 3, writing nothing: the plan, with
// the CPU time of the runs still to make estimated from the ledger.
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <exception>
#include <optional>
#include <set>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/progress.hpp"
#include "studies/process.hpp"
#include "studies/run_command.hpp"
#include "studies/run_cost.hpp"
#include "studies/launch_helpers.hpp"
#include "studies/mpi_world.hpp"
#include "studies/run_pool.hpp"
#include "studies/runner_internal.hpp"

namespace fs = std::filesystem;

namespace magpile::studies {

using namespace detail;

namespace {

// The plan's word for a run still to make (study run --plan lists it beside the others' reasons).
constexpr const char* kToRun = "to run";

class StudyLaunch {
 public:
  StudyLaunch(const StudySpec& spec, const RunnerOptions& opts)
      : spec_(spec), opts_(opts), dir_(study_dir(spec, opts)), runs_(expand(spec, opts.fast)),
        exe_(opts.exe.empty() ? self_exe() : opts.exe) {}

  nlohmann::json run() {
    try {
      return run_all();
    } catch (const InputError& e) {
      mpi_.fail(e, 2);
      throw;
    } catch (const RunError& e) {
      mpi_.fail(e, 3);
      throw;
    }
  }

 private:
  nlohmann::json run_all() {
    require_command(spec_, exe_);
    resolve_hashes();
    if (opts_.plan_only) return plan_report();
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw InputError("cannot create the study folder '" + dir_.string() + "': " + ec.message());
    // One runner per study folder at a time (under mpirun, rank 0 holds the lock for the job); the runs
    // die with the runner, a signal stops them cleanly.
    std::optional<FolderLock> lock;
    if (mpi_.rank == 0) lock.emplace(dir_.string());
    mpi_.broadcast(1);  // the others start once rank 0 holds it
    const StopSignals signals;
    use_ledger_ = records_in_ledger(spec_) && !hashes_.empty();
    ledger_.emplace(use_ledger_ ? ledger_dir_for(spec_, opts_) : std::string());
    if (!hashes_.empty()) {
      refuse_clashes();
      record_complete_files();
    }
    if (opts_.record_only)
      return {{"study", spec_.name}, {"dir", dir_.string()}, {"runs", runs_.size()}, {"recorded", recorded_},
              {"ledger", use_ledger_ ? ledger_->dir().string() : std::string()}};
    plan();
    Progress progress("study " + spec_.name + (mpi_.active ? " rank " + std::to_string(mpi_.rank) : ""),
                      static_cast<double>(first_.size() + todo_.size()), "runs", 5.0);
    progress_ = &progress;
    if (mpi_.active) {  // the ranks share the piles: all of them are grown before any rank continues one
      pool(first_);
      stop_if_signalled();
      mpi_.barrier();
      require_initial_pile();
      pool(todo_);
    } else {
      std::vector<std::size_t> all = first_;
      all.insert(all.end(), todo_.begin(), todo_.end());
      pool(realisation_order(runs_, all, initial_ ? initial_->run_id : std::string()));
      require_initial_pile();
    }
    stop_if_signalled();
    mpi_.barrier();
    return report();
  }

  void require_initial_pile() const {
    if (initial_ && !fs::exists(initial_->path) && !stop_signal())
      throw RunError("the initial pile '" + initial_->path + "' was not made" +
                     (failed_.empty() ? std::string() : ": " + failed_.front()) + "; the runs that start from it were not started");
  }

  // Every run's parameters resolved (so every sweep value checked) before the folder is made. A named
  // initial pile is checked too; a run of the study that grows it runs first (on rank 0) and the others
  // start from its /final configuration once it is complete.
  void resolve_hashes() {
    initial_ = resolve_initial(spec_, opts_.fast, dir_.string());
    if (initial_ && initial_->run_id.empty()) initial_hash_ = file_hash(initial_->path);
    hashes_ = run_hashes(spec_, opts_, runs_, initial_hash_);
    if (initial_ && !initial_->run_id.empty() && !hashes_.empty()) {  // runs continuing one of the study's own runs
      const auto grown = hashes_.at(initial_->run_id);
      hashes_ = run_hashes(spec_, opts_, runs_, grown);
      hashes_[initial_->run_id] = grown;
    }
  }

  // What run r continues, and that pile's parameter hash: its base pile, its [base] file, the study's
  // initial pile, or nothing.
  std::pair<std::string, std::string> base_of(const RunPoint& r) const {
    if (!r.base_id.empty()) {
      // The hash the base pile's record carries (it may predate a parameter added since, see same_parameters).
      const auto rec = use_ledger_ ? ledger_->find(spec_.name, r.base_id) : std::nullopt;
      if (!rec)  // a plan (--plan) records nothing: a base pile it would share carries the other study's hash
        if (const auto it = planned_base_hash_.find(r.base_id); it != planned_base_hash_.end()) return std::make_pair(r.base_id, it->second);
      return std::make_pair(r.base_id, rec ? rec->value("param_hash", hashes_.at(r.base_id)) : hashes_.at(r.base_id));
    }
    if (!r.initial_file.empty()) return std::make_pair(r.initial_given, file_hash(r.initial_file));
    if (initial_ && r.id != initial_->run_id)
      return std::make_pair(initial_->run_id.empty() ? initial_->path : initial_->run_id,
                            initial_hash_.empty() && !initial_->run_id.empty() ? hashes_.at(initial_->run_id) : initial_hash_);
    return std::make_pair(std::string(), std::string());
  }

  // The run file on disk was made with the parameters the study now resolves for r; fh: its hash.
  bool file_matches(const RunPoint& r, const fs::path& f, std::string& fh) const {
    try {
      fh = file_hash(f.string(), base_of(r).second);
    } catch (const InputError&) {
      fh = "unreadable";
    }
    return fh == hashes_.at(r.id) || (fh == "unreadable" && !use_ledger_) ||
           (fh != "unreadable" &&
            same_parameters(parameter_values(nlohmann::json::parse(H5Reader(f.string()).attr_string("/parameters", "json"))),
                            parameter_values(opts_.resolve(spec_.preset, r.overrides)), r.overrides));
  }

  // A record or a run file made with other parameters is never mixed in, nor silently replaced.
  void refuse_clashes() const {
    std::vector<std::string> clash;
    for (const auto& r : runs_) {
      const auto rec = use_ledger_ ? ledger_->find(spec_.name, r.id) : std::nullopt;
      if (rec && !record_is_current(spec_, opts_, runs_, hashes_, *ledger_, r, *rec))
        clash.push_back("the ledger's record " + ledger_->record_path(spec_.name, r.id).string() + " has parameter hash " +
                        rec->value("param_hash", std::string("?")) + ", this study's run " + r.id + " has " + hashes_.at(r.id));
      const fs::path f = dir_ / (r.id + ".h5");
      std::string fh;
      if (fs::exists(f) && !file_matches(r, f, fh))
        clash.push_back("the run file " + f.string() + " was made with other parameters (hash " + fh + ", this study's run has " +
                        hashes_.at(r.id) + ")");
    }
    if (clash.empty()) return;
    std::string msg = "study " + spec_.name + ": " + std::to_string(clash.size()) + " run(s) exist with other parameters than the study now asks for: ";
    for (std::size_t i = 0; i < clash.size() && i < 3; ++i) msg += clash[i] + "; ";
    throw InputError(msg + "nothing was run. To keep both, give the changed study another name, or use --out and --ledger "
                           "folders of its own; to replace the old results, remove them deliberately (git rm the records).");
  }

  // Complete run files without a record (made before the ledger, or by a runner that was stopped between
  // the run and its record) get their records now.
  void record_complete_files() {
    for (const auto& r : runs_) {
      const fs::path f = dir_ / (r.id + ".h5");
      if (use_ledger_ && !ledger_->find(spec_.name, r.id) && fs::exists(f) && records_run(f.string(), r, run_file_kind(spec_))) {
        const auto [bid, bh] = base_of(r);
        if (ledger_->append(make_record(spec_, r, f.string(), file_hash(f.string(), bh), bid, bh))) recorded_.push_back(r.id);
      }
    }
  }

  // What each run is to the plan: left out by --only, complete, in the ledger, shared (another study's file
  // or record), or to run; with dry = true (study run --plan) nothing is linked or recorded, only decided.
  void plan(bool dry = false) {
    find_shared_bases();
    for (const auto& [key, values] : opts_.only)
      if (std::none_of(runs_.begin(), runs_.end(), [&](const RunPoint& r) {
            return !r.is_base && std::any_of(r.overrides.begin(), r.overrides.end(), [&](const auto& kv) { return kv.first == key; });
          }))
        throw InputError("--only " + key + ": no run of study " + spec_.name + " sets " + key);
    // A base pile is needed as a file while a selected point of its realisation has still to run; under
    // --only, a base pile that no selected point continues is not run at all (fig4_6_9 --only friction.mu=0
    // grows the two mu = 0 bases, not all 28).
    std::set<std::string> bases_needed, bases_selected;
    for (const auto& r : runs_) {
      if (r.base_id.empty() || !selected(opts_, r)) continue;
      bases_selected.insert(r.base_id);
      // A point with a checkpoint continues from it, without its base pile's file (a checkpoint carried to
      // another machine: scripts/campaign.sh carry).
      if (!(use_ledger_ && ledger_->find(spec_.name, r.id)) && !fs::exists(dir_ / (r.id + ".h5")) && !resumable_checkpoint(spec_, r, dir_))
        bases_needed.insert(r.base_id);
    }
    // Piles others start from run first; with MPI, base piles and points are dealt out to the ranks in turn
    // and the study's own initial pile is grown on rank 0.
    for (std::size_t i = 0, k = 0, kb = 0; i < runs_.size(); ++i) {
      const RunPoint& r = runs_[i];
      if (!selected(opts_, r) || (r.is_base && !opts_.only.empty() && !bases_selected.count(r.id))) {
        ++not_selected_;
        continue;
      }
      const bool grows = (initial_ && r.id == initial_->run_id) || r.is_base;
      const auto ranks = static_cast<std::size_t>(mpi_.size);
      const bool mine = grows ? (r.is_base ? static_cast<int>(kb++ % ranks) == mpi_.rank : mpi_.rank == 0)
                              : static_cast<int>(k++ % ranks) == mpi_.rank;
      if (!mine) continue;
      if (fs::exists(dir_ / (r.id + ".h5"))) {
        ++skipped_;
        decided_[r.id] = "complete (its file is here)";
      } else if (use_ledger_ && ledger_->find(spec_.name, r.id) && !bases_needed.count(r.id)) {
        in_ledger_.push_back(r.id);
        decided_[r.id] = "in the ledger";
      } else if (const auto src = reusable_run(spec_, r, opts_.fast, opts_.out_dir, values_, shared_bases_)) {
        decided_[r.id] = "shared: " + src->study + "/" + src->run_id + "'s file";
        if (!dry) link_shared(r, *src);
        else if (const auto other = use_ledger_ ? ledger_->find(src->study, src->run_id) : std::nullopt; other && other->contains("param_hash"))
          planned_base_hash_[r.id] = (*other)["param_hash"].get<std::string>();
      } else if (const auto other = bases_needed.count(r.id) ? std::nullopt : record_to_share(r)) {
        decided_[r.id] = "shared: " + other->first + "'s record";
        if (dry && other->second.contains("param_hash")) planned_base_hash_[r.id] = other->second["param_hash"].get<std::string>();
        if (!dry && ledger_->append(shared_record(spec_, r, other->second, base_of(r).first, base_of(r).second))) recorded_.push_back(r.id);
        if (!dry) reused_.push_back(r.id + " <- " + other->first + " (its record)");
      } else {
        (grows ? first_ : todo_).push_back(i);
        decided_[r.id] = kToRun;
      }
    }
  }

  // The base piles that are another study's (named in [study] reuse): their points may be that study's too.
  void find_shared_bases() {
    if (spec_.reuse.empty()) return;
    if (opts_.resolve)
      values_ = [this](const std::string& preset, const std::vector<std::pair<std::string, std::string>>& sets) {
        std::string key = preset;
        for (const auto& [k, v] : sets) key += "\n" + k + "=" + v;
        auto it = values_cache_.find(key);
        if (it == values_cache_.end()) it = values_cache_.emplace(key, parameter_values(opts_.resolve(preset, sets))).first;
        return it->second;
      };
    for (const auto& r : runs_) {
      if (!r.is_base) continue;
      const auto src = reusable_run(spec_, r, opts_.fast, opts_.out_dir, values_, {});
      const fs::path own = dir_ / (r.id + ".h5");
      // A base pile this study grew itself is its own, even where another study grew the same one.
      if (src && (!fs::exists(own) || fs::equivalent(own, src->file))) shared_bases_[r.id] = *src;
    }
  }

  // A shared run whose file is not here (made on another machine) but whose record is: the record is this
  // study's too, when it holds the same parameters (same_parameters: it may predate a parameter added since)
  // and continues the same pile. Only for a run no other run here continues (a base pile is needed as a file).
  // Returns "<study>/<run id>" and that record, or nothing; decides only (plan() records it).
  std::optional<std::pair<std::string, nlohmann::json>> record_to_share(const RunPoint& r) const {
    if (!use_ledger_ || !values_) return std::nullopt;
    const auto same = same_run_in(spec_, r, opts_.fast, values_, shared_bases_, opts_.out_dir);
    if (!same) return std::nullopt;
    const auto other = ledger_->find(same->study, same->run_id);
    if (!other || !other->contains("parameters") || !same_parameters((*other)["parameters"], values_(spec_.preset, r.overrides), r.overrides))
      return std::nullopt;
    const auto& protocol = other->value("protocol", nlohmann::json::object());
    if (protocol.value("base_hash", std::string()) != base_of(r).second) return std::nullopt;
    return std::make_pair(same->study + "/" + same->run_id, *other);
  }

  // A shared run appears here as a link to the other study's file, and in the ledger as this study's record
  // of that run, saying whose it is (shared_from).
  void link_shared(const RunPoint& r, const SharedRun& src) {
    const fs::path f = dir_ / (r.id + ".h5");
    link_run(src.file, f.string());
    reused_.push_back(r.id + " <- " + src.study + "/" + src.run_id);
    if (!use_ledger_ || ledger_->find(spec_.name, r.id)) return;
    const auto [bid, bh] = base_of(r);
    try {
      // The other study's record where it has one (the ledger's hash of that run, which the runs continuing it carry).
      const auto other = ledger_->find(src.study, src.run_id);
      auto rec = other ? shared_record(spec_, r, *other, bid, bh) : make_record(spec_, r, f.string(), file_hash(f.string(), bh), bid, bh);
      rec["shared_from"] = src.study + "/" + src.run_id;
      if (ledger_->append(rec)) recorded_.push_back(r.id);
    } catch (const InputError& e) {  // a file without what a record needs (made by an older magpile): said, not fatal
      not_recorded_.push_back(r.id + ": " + e.what());
    }
  }

  // study run --plan: each run's place in the plan, and for the runs still to make their CPU time estimated
  // from the ledger's completed runs of the same kind (studies/run_cost.hpp). Runs nothing, writes nothing.
  nlohmann::json plan_report() {
    use_ledger_ = records_in_ledger(spec_) && !hashes_.empty();
    ledger_.emplace(use_ledger_ ? ledger_dir_for(spec_, opts_) : std::string());
    if (!hashes_.empty()) refuse_clashes();
    plan(true);
    std::vector<nlohmann::json> all;
    if (use_ledger_)
      for (const auto& study : ledger_->studies())
        for (auto& r : ledger_->records(study)) all.push_back(std::move(r));
    const RunCost cost(all);
    nlohmann::json rows = nlohmann::json::array();
    double total = 0;
    std::size_t pending = 0, unestimated = 0;
    for (const auto& r : runs_) {
      const auto it = decided_.find(r.id);
      nlohmann::json row{{"run", r.id}, {"base", r.is_base}, {"status", it == decided_.end() ? "not selected (--only)" : it->second}};
      if (!r.base_id.empty()) row["base_run"] = r.base_id;  // the pile it continues (scripts/campaign.sh carry)
      if (it != decided_.end() && it->second == kToRun) {
        ++pending;
        const bool continued = !base_of(r).first.empty();
        // Piles only: a bed's record has no CPU time, and a pile's rate says nothing of a bed's.
        const auto e = opts_.resolve && is_pile_study(spec_) ? cost.estimate(parameter_values(opts_.resolve(spec_.preset, r.overrides)), continued)
                                                            : CostEstimate{NAN, 0, "static bed"};
        row["estimated_cpu_s"] = std::isfinite(e.cpu_s) ? nlohmann::json(e.cpu_s) : nlohmann::json(nullptr);
        row["estimate_kind"] = e.kind;
        row["estimate_basis"] = e.basis;
        row["checkpoint"] = resumable_checkpoint(spec_, r, dir_).has_value();
        if (std::isfinite(e.cpu_s)) total += e.cpu_s;
        else ++unestimated;
      }
      rows.push_back(row);
    }
    return {{"study", spec_.name}, {"plan", true}, {"dir", dir_.string()}, {"ledger", use_ledger_ ? ledger_->dir().string() : std::string()},
            {"runs", rows}, {"pending", pending}, {"estimated_cpu_s", total}, {"unestimated", unestimated}, {"jobs", opts_.jobs},
            {"estimated_wall_s", total / opts_.jobs}};
  }

  // The run of this study that grows the pile run i continues (its base pile, or the study's own initial
  // pile), if any, and that pile's file.
  std::optional<RunPool::Pile> continued_run(std::size_t i) const {
    const RunPoint& r = runs_[i];
    const bool from_initial = r.base_id.empty() && r.initial_file.empty() && initial_ && !initial_->run_id.empty() && r.id != initial_->run_id;
    const std::string& id = from_initial ? initial_->run_id : r.base_id;
    if (id.empty()) return std::nullopt;
    for (std::size_t j = 0; j < runs_.size(); ++j)
      if (runs_[j].id == id) return RunPool::Pile{j, from_initial ? fs::path(initial_->path) : dir_ / (id + ".h5")};
    return std::nullopt;
  }

  pid_t launch(std::size_t i) {
    const auto& r = runs_[i];
    // A run killed with the study continues from its checkpoint (studies/run_command.hpp).
    const auto ckpt = resumable_checkpoint(spec_, r, dir_);
    if (ckpt) resumed_.push_back(r.id);
    return spawn(run_command_line(exe_, spec_, r, dir_, initial_, ckpt), (dir_ / (r.id + ".json")).string(),
                 (dir_ / (r.id + ".log")).string());
  }

  // A run ended with exit code `code`: failed, or recorded in the ledger if its file holds the parameters
  // the study resolved.
  void finished(std::size_t i, int code) {
    const RunPoint& r = runs_[i];
    if (code != 0) {
      failed_.push_back(r.id + " (exit " + std::to_string(code) + ", see " + (dir_ / (r.id + ".log")).string() + ")");
      return;
    }
    if (!use_ledger_) return;
    const std::string f = (dir_ / (r.id + ".h5")).string();
    const auto [bid, bh] = base_of(r);
    const auto ran = parameter_values(nlohmann::json::parse(H5Reader(f).attr_string("/parameters", "json")));
    if (ran != parameter_values(opts_.resolve(spec_.preset, r.overrides)))
      failed_.push_back(r.id + " (its file records other parameters than the study resolved: not recorded)");
    else if (ledger_->append(make_record(spec_, r, f, file_hash(f, bh), bid, bh)))
      recorded_.push_back(r.id);
  }

  // Every 30 s: where each active run stands, by its own log.
  void print_status(const std::map<pid_t, std::size_t>& running) const {
    std::string line;
    for (const auto& [child, i] : running) {
      double f = 0;
      std::string eta;
      if (run_progress((dir_ / (runs_[i].id + ".log")).string(), f, eta))
        line += " " + runs_[i].id + " " + std::to_string(int(100 * f)) + "% (ETA " + eta + ");";
      else
        line += " " + runs_[i].id + " starting;";
    }
    std::fprintf(stderr, "\nstudy %s: %zu of %zu runs done; running:%s\n", spec_.name.c_str(), done_, first_.size() + todo_.size(),
                 line.c_str());
  }

  // The runs of `list`, --jobs at a time, each once the pile it continues is grown (studies/run_pool.hpp).
  void pool(const std::vector<std::size_t>& list) {
    if (!pool_)
      pool_.emplace(opts_.jobs, RunPool::Hooks{
          [this](std::size_t i) { return launch(i); },
          [this](std::size_t i, int code) {
            finished(i, code);
            progress_->update(static_cast<double>(++done_));
          },
          [this](std::size_t i) { return continued_run(i); },
          [this](std::size_t i) { return resumable_checkpoint(spec_, runs_[i], dir_).has_value(); },
          [this](std::size_t i, std::size_t j) {
            failed_.push_back(runs_[i].id + " (not started: the pile it continues, " + runs_[j].id + ", was not made)");
          },
          [this](const std::map<pid_t, std::size_t>& running) { print_status(running); }});
    pool_->run(list);
  }

  void stop_if_signalled() const {
    const int sig = stop_signal();
    if (!sig) return;
    std::fprintf(stderr, "magpile: study %s stopped by signal %d; the runs it stopped wrote checkpoints. Run the same command "
                         "again to resume.\n", spec_.name.c_str(), sig);
    throw ExitCode{128 + sig};
  }

  nlohmann::json report() const {
    const std::size_t planned = first_.size() + todo_.size();
    nlohmann::json out{{"study", spec_.name}, {"fast", opts_.fast}, {"dir", dir_.string()}, {"runs", runs_.size()},
                       {"ran", planned - std::min(failed_.size(), planned)}, {"skipped_complete", skipped_},
                       {"not_selected", not_selected_}, {"in_ledger", in_ledger_}, {"recorded", recorded_},
                       {"ledger", use_ledger_ ? ledger_->dir().string() : std::string()}, {"reused", reused_},
                       {"resumed", resumed_}, {"failed", failed_}};
    if (!not_recorded_.empty()) out["not_recorded"] = not_recorded_;
    if (mpi_.active) out["mpi"] = {{"rank", mpi_.rank}, {"size", mpi_.size}};
    if (mpi_.rank == 0) {
      try {
        out["aggregate"] = aggregate_study(spec_, opts_);
      } catch (const InputError& e) {
        if (opts_.only.empty()) throw;
        // A subset (--only) may lack what the whole study's aggregation needs (a zero-field run to calibrate from).
        out["aggregate"] = nlohmann::json{{"error", std::string("aggregation of the --only subset: ") + e.what()}};
      }
      // The paired comparison is part of the aggregation; its keys are lifted to the top level.
      for (const char* k : {"paired", "paired_h5", "paired_table", "paired_figure", "paired_groups", "paired_groups_csv", "prediction",
                            "figure", "figure_error"})
        if (out["aggregate"].contains(k)) {
          out[k] = std::move(out["aggregate"][k]);
          out["aggregate"].erase(k);
        }
    }
    if (!failed_.empty()) {
      std::string msg = std::to_string(failed_.size()) + " run(s) failed: ";
      for (const auto& f : failed_) msg += f + "; ";
      throw RunError(msg + "summary so far: " + out.dump());
    }
    return out;
  }

  const StudySpec& spec_;
  const RunnerOptions& opts_;
  const detail::MpiWorld mpi_;
  const fs::path dir_;
  const std::vector<RunPoint> runs_;
  const std::string exe_;
  std::optional<InitialPile> initial_;
  std::string initial_hash_;
  std::map<std::string, std::string> hashes_;
  ParameterValues values_;
  std::map<std::string, nlohmann::json> values_cache_;
  std::map<std::string, SharedRun> shared_bases_;
  bool use_ledger_ = false;
  std::optional<Ledger> ledger_;
  // The plan: the piles others continue, and the rest (launched realisation by realisation, see pool);
  // what is left alone and why.
  std::vector<std::size_t> first_, todo_;
  std::size_t skipped_ = 0, not_selected_ = 0, done_ = 0;
  std::vector<std::string> in_ledger_, recorded_, reused_, resumed_, failed_, not_recorded_;
  std::optional<RunPool> pool_;
  std::map<std::string, std::string> decided_;  // run id -> what the plan made of it
  std::map<std::string, std::string> planned_base_hash_;  // --plan: the hash a shared base pile's record would carry
  Progress* progress_ = nullptr;
};

}  // namespace

nlohmann::json run_study(const StudySpec& spec, const RunnerOptions& opts) {
  if (opts.jobs < 1) throw InputError("--jobs must be >= 1, got " + std::to_string(opts.jobs));
  {
    std::error_code ec;
    if (fs::exists(opts.out_dir, ec) && !fs::is_directory(opts.out_dir, ec))
      throw InputError("--out '" + opts.out_dir + "' is a file, not a folder");
  }
  return StudyLaunch(spec, opts).run();
}

}  // namespace magpile::studies
