#include "studies/results_report.hpp"
#include "core/json_number.hpp"
#include "studies/definition_report.hpp"
#include "studies/fed_avalanche_inputs.hpp"
#include "studies/prediction_inputs.hpp"
#include "studies/study_runner.hpp"
#include "studies/wall_layer.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/errors.hpp"
#include "slipmodel/ensemble.hpp"
#include "studies/ensemble_table.hpp"
#include "studies/figure_index.hpp"
#include "studies/table_text.hpp"

namespace fs = std::filesystem;

namespace magpile::studies {
namespace {

double get(const nlohmann::json& obj, const std::string& key) {
  if (!obj.contains(key) || !obj[key].is_number()) return NAN;
  return obj[key].get<double>();
}

// The records at R (magnet.R) of a study, or its base piles when base is true.
std::vector<const nlohmann::json*> at_R(const std::vector<nlohmann::json>& recs, double R, bool base) {
  std::vector<const nlohmann::json*> out;
  for (const auto& r : recs) {
    const bool is_base = r.value("point", std::string()) == "base";
    if (base != is_base) continue;
    if (!base) {
      const auto& sw = r["swept"];
      if (!sw.contains("magnet.R") || !sw["magnet.R"].is_number() || sw["magnet.R"].get<double>() != R) continue;
    }
    out.push_back(&r);
  }
  return out;
}

std::vector<double> field(const std::vector<const nlohmann::json*>& recs, const char* group, const char* key) {
  std::vector<double> v;
  for (const auto* r : recs) v.push_back(get((*r)[group], key));
  return v;
}

double mean_finite(const std::vector<double>& v) { return slip::ensemble(v).mean; }

}  // namespace

nlohmann::json protocol_comparison(const StudySpec& continued, const std::vector<nlohmann::json>& crec,
                                   const StudySpec& grown, const std::vector<nlohmann::json>& grec, double margin) {
  std::vector<double> Rs;
  for (const auto& r : crec)
    if (r["swept"].contains("magnet.R") && r["swept"]["magnet.R"].is_number()) {
      const double R = r["swept"]["magnet.R"].get<double>();
      if (std::find(Rs.begin(), Rs.end(), R) == Rs.end()) Rs.push_back(R);
    }
  std::sort(Rs.begin(), Rs.end());
  // The base piles' CPU time is shared by every point of their realisation.
  const auto bases = at_R(crec, 0, true);
  const double base_cpu = mean_finite(field(bases, "cost", "cpu_s"));
  std::size_t points_per_base = 0;
  for (const auto& [k, v] : continued.sweep)
    if (k == "magnet.R") points_per_base = v.size();
  nlohmann::json rows = nlohmann::json::array();
  for (double R : Rs) {
    const auto c = at_R(crec, R, false);
    // At R = 0 the thesis's protocol is the continued study's base piles (grown from empty at R = 0).
    const auto g = R == 0 && at_R(grec, 0, false).empty() ? bases : at_R(grec, R, false);
    if (g.empty()) continue;
    const auto ca = field(c, "observables", "alpha_r_deg"), ga = field(g, "observables", "alpha_r_deg");
    const auto ce = slip::ensemble(ca, field(c, "observables", "alpha_r_sem_deg"));
    const auto ge = slip::ensemble(ga, field(g, "observables", "alpha_r_sem_deg"));
    const auto w = slip::welch_test(ca, ga);
    const double diff = ce.mean - ge.mean, comb = std::hypot(ce.sem, ge.sem);
    const double c_cpu = mean_finite(field(c, "cost", "cpu_s")), g_cpu = mean_finite(field(g, "cost", "cpu_s"));
    const double c_total = c_cpu + (points_per_base > 0 ? base_cpu / double(points_per_base) : NAN);
    rows.push_back({{"R", R},
                    {"grown", {{"study", R == 0 && g == bases ? continued.name + " (base piles)" : grown.name}, {"n", ge.n},
                               {"mean", json_number(ge.mean)}, {"sd", json_number(ge.sd)}, {"sem", json_number(ge.sem)}, {"within_sem", json_number(ge.within_sem)}}},
                    {"continued", {{"study", continued.name}, {"n", ce.n}, {"mean", json_number(ce.mean)}, {"sd", json_number(ce.sd)},
                                   {"sem", json_number(ce.sem)}, {"within_sem", json_number(ce.within_sem)}}},
                    {"difference", json_number(diff)},
                    {"combined_sem", json_number(comb)},
                    {"z", json_number(comb > 0 ? diff / comb : NAN)},
                    {"within_2_combined_sem", std::isfinite(diff) && std::isfinite(comb) ? nlohmann::json(std::abs(diff) <= 2 * comb) : nlohmann::json(nullptr)},
                    {"welch_p", json_number(w.p_value)},
                    // One pile's error is its within-run error alone, several times smaller than the scatter
                    // between piles: no verdict rests on a single realisation of either protocol.
                    {"verdict", ce.n < 2 || ge.n < 2 ? std::string("inconclusive (one realisation: no pile-to-pile scatter yet)")
                                                     : slip::verdict(diff, comb, 0.0, margin)},
                    {"cpu_s", {{"grown", json_number(g_cpu)}, {"continued", json_number(c_cpu)}, {"continued_with_base_share", json_number(c_total)},
                               {"ratio", json_number(c_total / g_cpu)}}}});
  }
  return {{"continued", continued.name}, {"grown", grown.name}, {"margin_deg", margin}, {"points_per_base", points_per_base},
          {"base_cpu_s", json_number(base_cpu)}, {"rows", rows}};
}

std::string protocol_markdown(const nlohmann::json& cmp) {
  std::ostringstream md;
  md << "| R | thesis protocol: alpha_r [deg] (n) | sd | continued: alpha_r [deg] (n) | sd | difference [deg] | in combined sem | "
        "Welch p | verdict (margin " << fmt(cmp["margin_deg"], 1) << " deg) | CPU per realisation, thesis / continued [s] | ratio |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : cmp["rows"]) {
    const auto& g = r["grown"];
    const auto& c = r["continued"];
    md << "| " << fmt(r["R"], 0) << " | " << fmt(g["mean"], 2) << " ± " << fmt(g["sem"], 2) << " (" << g["n"] << ") | " << fmt(g["sd"], 2)
       << " | " << fmt(c["mean"], 2) << " ± " << fmt(c["sem"], 2) << " (" << c["n"] << ") | " << fmt(c["sd"], 2) << " | "
       << fmt(r["difference"], 2) << " | " << fmt(r["z"], 1) << " | " << fmt(r["welch_p"], 2) << " | " << r["verdict"].get<std::string>()
       << " | " << fmt(r["cpu_s"]["grown"], 0) << " / " << fmt(r["cpu_s"]["continued_with_base_share"], 0) << " | "
       << fmt(r["cpu_s"]["ratio"], 2) << " |\n";
  }
  return md.str();
}

nlohmann::json regression_check(const StudySpec& spec, const std::vector<nlohmann::json>& cand, const std::vector<nlohmann::json>& ref,
                                double family_alpha, const std::vector<std::string>& observables) {
  const std::vector<std::string> obs = observables.empty() ? std::vector<std::string>{"alpha_r_deg", "lambda_d", "roughness_d"} : observables;
  for (const auto& o : obs) {
    bool known = false;
    for (const auto& c : ensemble_columns()) known = known || o == c.name;
    if (!known) throw InputError("results check: unknown observable '" + o + "'");
  }
  // Per point and observable: the values of both ensembles.
  auto values = [](const std::vector<nlohmann::json>& recs) {
    std::map<std::string, std::map<std::string, std::vector<double>>> v;
    for (const auto& r : recs)
      for (const auto& c : ensemble_columns()) v[r.value("point", std::string("?"))][c.name].push_back(get(r["observables"], c.name));
    return v;
  };
  const auto cv = values(cand), rv = values(ref);
  nlohmann::json rows = nlohmann::json::array();
  std::vector<std::pair<std::size_t, double>> tested;  // row index, p
  for (const auto& [point, cobs] : cv) {
    if (!rv.count(point)) continue;
    for (const auto& o : obs) {
      const auto c = slip::ensemble(cobs.at(o)), r = slip::ensemble(rv.at(point).at(o));
      nlohmann::json row{{"point", point}, {"observable", o}, {"candidate", json_number(c.mean)}, {"candidate_n", c.n}, {"reference", json_number(r.mean)},
                         {"reference_sd", json_number(r.sd)}, {"reference_n", r.n}};
      // Two-sample t test with the pooled spread (the candidate's own where it has two or more realisations).
      double t = NAN, dof = NAN, p = NAN;
      if (c.n >= 1 && r.n >= 2 && std::isfinite(c.mean)) {
        const double cs2 = c.n >= 2 ? c.sd * c.sd : 0.0;
        dof = double(c.n + r.n - 2);
        const double s2 = ((double(c.n) - 1) * cs2 + (double(r.n) - 1) * r.sd * r.sd) / dof;
        const double se = std::sqrt(s2 * (1.0 / double(c.n) + 1.0 / double(r.n)));
        if (se > 0) {
          t = (c.mean - r.mean) / se;
          p = slip::student_t_two_sided_p(t, dof);
        }
      }
      row["t"] = json_number(t);
      row["dof"] = json_number(dof);
      row["p_value"] = json_number(p);
      if (!std::isfinite(p)) row["result"] = "not compared (needs 2 reference realisations and finite values)";
      else tested.emplace_back(rows.size(), p);
      rows.push_back(row);
    }
  }
  // Bonferroni: each of the m comparisons at family_alpha / m, so that a rerun of an unchanged model fails
  // the whole check with probability at most family_alpha.
  const double per_row = tested.empty() ? 0.0 : family_alpha / double(tested.size());
  bool pass = !tested.empty();
  for (const auto& [i, p] : tested) {
    const bool ok = p >= per_row;
    pass = pass && ok;
    rows[i]["result"] = ok ? "pass" : "FAIL";
  }
  return {{"study", spec.name}, {"family_alpha", family_alpha}, {"per_comparison_alpha", per_row}, {"compared", tested.size()},
          {"pass", pass}, {"rows", rows}};
}

std::string regression_markdown(const nlohmann::json& chk) {
  std::ostringstream md;
  md << "| point | observable | candidate (n) | reference ± sd (n) | t | p | result |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : chk["rows"])
    md << "| " << display_point(r["point"].get<std::string>()) << " | " << r["observable"].get<std::string>() << " | " << fmt(r["candidate"], 3) << " ("
       << r["candidate_n"] << ") | " << fmt(r["reference"], 3) << " ± " << fmt(r["reference_sd"], 3) << " (" << r["reference_n"] << ") | "
       << fmt(r["t"], 2) << " | " << fmt(r["p_value"], 4) << " | " << r["result"].get<std::string>() << " |\n";
  md << "\n" << (chk["pass"].get<bool>() ? "PASS" : "FAIL") << ": " << chk["compared"] << " comparisons, each at p >= "
     << fmt(chk["per_comparison_alpha"], 5) << " (family " << fmt(chk["family_alpha"], 3) << ", Bonferroni)\n";
  return md.str();
}

namespace {

std::string inventory(const Ledger& ledger) {
  std::ostringstream md;
  md << "| study | records | of them shared | realisations | commits | vector ISA (build / dispatched) | CPU time of its own runs [h] |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& s : ledger.studies()) {
    const auto recs = ledger.records(s);
    std::map<std::string, int> commits, isas;
    std::map<int, int> reals;
    double cpu = 0;
    std::size_t shared = 0;
    for (const auto& r : recs) {
      ++commits[r["provenance"].value("git_commit", std::string("?")).substr(0, 7)];
      // The baseline the binary was built for, and the SIMD target its kernels dispatched to (portable builds).
      const auto& pv = r["provenance"];
      std::string isa = pv["vector_isa"].is_string() ? pv["vector_isa"].get<std::string>() : "?";
      if (pv.contains("simd_target") && pv["simd_target"].is_string()) isa += " / " + pv["simd_target"].get<std::string>();
      ++isas[isa];
      ++reals[r.value("realisation", -1)];
      // A shared run (`[study] reuse`) is another study's: its CPU time is counted there.
      if (r.contains("shared_from")) {
        ++shared;
        continue;
      }
      const double c = get(r["cost"], "cpu_s");
      if (std::isfinite(c)) cpu += c;
    }
    auto join = [](const auto& m) {
      std::string o;
      for (const auto& [k, n] : m) o += (o.empty() ? "" : ", ") + k;
      return o;
    };
    md << "| " << s << " | " << recs.size() << " | " << shared << " | " << reals.size() << " | " << join(commits) << " | " << join(isas) << " | "
       << fmt(nlohmann::json(cpu / 3600.0), 1) << " |\n";
  }
  return md.str();
}

StudySpec study_named(const std::string& studies_dir, const std::string& name) {
  const fs::path p = fs::path(studies_dir) / (name + ".toml");
  if (!fs::exists(p)) throw InputError("results document: no study file " + p.string());
  return load_study(p.string());
}

}  // namespace

std::string results_document(const std::string& tmpl, const std::string& ledger_dir, const std::string& studies_dir,
                             const RunnerOptions& base_opts, const std::string& doc_dir) {
  RunnerOptions opts = base_opts;
  opts.ledger_dir = ledger_dir;
  opts.fast = false;
  const Ledger ledger(ledger_dir);
  std::istringstream in(tmpl);
  std::ostringstream out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("@@", 0) != 0 || line.size() < 4 || line.compare(line.size() - 2, 2, "@@") != 0) {
      out << line << "\n";
      continue;
    }
    std::istringstream words(line.substr(2, line.size() - 4));
    std::string what, a, b;
    words >> what >> a;
    if (what != "figures") words >> b;
    if (what == "study") {
      const auto spec = study_named(studies_dir, a);
      std::size_t stale = 0;
      const auto recs = current_records(spec, opts, &stale);
      if (recs.empty()) out << "*No records of `" << a << "` in the ledger yet.*\n";
      else out << ensemble_markdown(ensemble_table(spec, recs));
      if (stale) out << "\n(" << stale << " records of other parameter sets are not shown.)\n";
    } else if (what == "protocol") {
      const auto c = study_named(studies_dir, a), g = study_named(studies_dir, b);
      const auto cmp = protocol_comparison(c, current_records(c, opts), g, current_records(g, opts), 1.0);
      if (cmp["rows"].empty()) out << "*No R has records of both protocols yet.*\n";
      else out << protocol_markdown(cmp);
    } else if (what == "predict") {
      const auto spec = study_named(studies_dir, a);
      const auto recs = current_records(spec, opts);
      std::vector<nlohmann::json> zero;
      if (!b.empty()) zero = current_records(study_named(studies_dir, b), opts);
      if (recs.empty()) out << "*No records of `" << a << "` in the ledger yet.*\n";
      else out << prediction_report_markdown(prediction_report(spec, recs, coupling::PredictOptions{}, zero.empty() ? "" : b, zero));
    } else if (what == "calibration") {  // the calibration alone, against another study's zero-field piles
      const auto spec = study_named(studies_dir, a);
      const auto recs = current_records(spec, opts);
      const auto zero = current_records(study_named(studies_dir, b), opts);
      if (recs.empty() || zero.empty()) out << "*No records of `" << (recs.empty() ? a : b) << "` in the ledger yet.*\n";
      else out << prediction_report(spec, recs, coupling::PredictOptions{}, b, zero)["calibration_markdown"].get<std::string>();
    } else if (what == "remaining") {
      // What each named study still has to run (its plan against this ledger alone: no run files count).
      std::vector<std::string> names{a};
      if (!b.empty()) names.push_back(b);
      for (std::string n; words >> n;) names.push_back(n);
      out << "| study | runs in the ledger | runs to make | of them base piles | estimated CPU [h] |\n|---|---|---|---|---|\n";
      for (const auto& name : names) {
        const auto spec = study_named(studies_dir, name);
        RunnerOptions plan = opts;
        plan.plan_only = true;
        plan.out_dir = (fs::path(ledger_dir) / ".plan-without-run-files").string();
        const auto rep = run_study(spec, plan);
        std::size_t todo = 0, bases = 0, done = 0;
        for (const auto& r : rep["runs"]) {
          const std::string st = r.value("status", std::string());
          if (st == "to run") {
            ++todo;
            if (r.value("base", false)) ++bases;
          } else if (st == "in the ledger") {
            ++done;
          }
        }
        char cpu[64];
        std::snprintf(cpu, sizeof cpu, "%.1f", rep.value("estimated_cpu_s", 0.0) / 3600);
        const auto unest = rep.value("unestimated", 0);
        out << "| " << name << " | " << done << " | " << todo << " | " << bases << " | " << cpu
            << (unest ? " (+" + std::to_string(unest) + " unestimated)" : std::string()) << " |\n";
      }
    } else if (what == "walllayer") {
      const auto spec = study_named(studies_dir, a);
      const auto t = wall_layer_table(current_records(spec, opts));
      if (t["groups"].empty()) out << "*No records of `" << a << "` with the 3D profiles yet.*\n";
      else out << wall_layer_markdown(t);
    } else if (what == "avalanches") {
      const auto spec = study_named(studies_dir, a);
      const auto recs = current_records(spec, opts);
      if (!opts.base) out << "*No continuum parameters given: the avalanche comparison is drawn by magpile results docs.*\n";
      else if (recs.empty()) out << "*No records of `" << a << "` in the ledger yet.*\n";
      else out << coupling::fed_avalanche_markdown(fed_avalanche_study(spec, recs, *opts.base));
    } else if (what == "definition") {
      const auto c = study_named(studies_dir, a), p = study_named(studies_dir, b);
      const auto prec = current_records(p, opts);
      if (prec.empty()) out << "*No records of `" << b << "` in the ledger yet.*\n";
      else out << definition_markdown(definition_comparison(c, current_records(c, opts), prec));
    } else if (what == "ledger") {
      out << inventory(ledger);
    } else if (what == "figure") {
      // A study's figure where its ledger has records (campaign.sh draws it then), else a line saying so.
      if (current_records(study_named(studies_dir, a), opts).empty()) out << "*No figure of `" << a << "` yet: no records.*\n";
      else if (!fs::exists(fs::path(doc_dir.empty() ? "." : doc_dir) / b)) out << "*No figure of `" << a << "` yet: " << b << " not drawn.*\n";
      else out << "![" << a << "](" << b << ")\n";
    } else if (what == "figures") {
      // Every named study's comparisons with the thesis, side by side (studies/figure_index.hpp).
      std::vector<std::pair<std::string, nlohmann::json>> tables;
      std::vector<std::string> names{a};
      for (std::string n; words >> n;) names.push_back(n);
      for (const auto& name : names) {
        const auto spec = study_named(studies_dir, name);
        const auto recs = current_records(spec, opts);
        if (!recs.empty()) tables.emplace_back(name, ensemble_table(spec, recs));
      }
      out << figure_index_markdown(figure_index(tables));
    } else {
      throw InputError("results document template: unknown directive '" + line + "' (valid: @@study NAME@@, @@protocol CONTINUED GROWN@@, @@predict NAME [ZERO_FIELD_STUDY]@@, @@calibration NAME ZERO_FIELD_STUDY@@, @@avalanches NAME@@, @@remaining STUDY ...@@, @@walllayer NAME@@, @@definition CAMPAIGN PAIRED@@, @@ledger@@, @@figures STUDY ...@@, @@figure STUDY PATH@@)");
    }
  }
  return out.str();
}

}  // namespace magpile::studies
