#include "studies/contrast.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "core/errors.hpp"
#include "core/json_number.hpp"
#include "slipmodel/ensemble.hpp"
#include "studies/ensemble_table.hpp"
#include "studies/table_text.hpp"

namespace magpile::studies {

namespace {

std::string text_of(const toml::node& n) {
  if (auto s = n.value<std::string>()) return *s;
  if (auto d = n.value<double>()) return shortest(*d);
  if (auto b = n.value<bool>()) return *b ? "true" : "false";
  return "";
}

double number(const nlohmann::json& o, const std::string& key) {
  return o.contains(key) && o[key].is_number() ? o[key].get<double>() : NAN;
}

// per value -> the runs one side selects.
using Side = std::map<double, std::vector<PileRun>>;

std::vector<double> values_of(const std::vector<PileRun>& runs, double PileRun::*field) {
  std::vector<double> v;
  for (const auto& r : runs) v.push_back(r.*field);
  return v;
}

// The runs' ensemble (slip::ensemble) of one side at one point.
slip::EnsembleStat side_stat(const std::vector<PileRun>& runs) {
  return slip::ensemble(values_of(runs, &PileRun::value), values_of(runs, &PileRun::within));
}

Side side_of(const Contrast& c, const std::vector<std::pair<std::string, std::string>>& sel, const std::vector<nlohmann::json>& records) {
  Side s;
  // The record's within-run error of the observable: "a|b" is a where the record has it, else b.
  std::string within;
  for (const auto& col : ensemble_columns())
    if (c.observable == col.name) within = col.within_err;
  auto within_of = [&](const nlohmann::json& o) {
    for (std::size_t i = 0; i <= within.size() && !within.empty();) {
      const std::size_t j = std::min(within.find('|', i), within.size());
      const double e = number(o, within.substr(i, j - i));
      if (std::isfinite(e)) return e;
      i = j + 1;
    }
    return double(NAN);
  };
  // The same run may be a record of several sweep points (fig4_6_9's default model is in four sweeps): the
  // parameter hash, which names the run and the pile it continues, counts it once.
  std::set<std::string> seen;
  for (const auto& r : records) {
    const std::string point = r.value("point", std::string());
    if (point == "base" || point.starts_with("base_") || !r.contains("parameters") || !selection_matches(r["parameters"], sel)) continue;
    const std::string hash = r.value("param_hash", std::string());
    if (!hash.empty() && !seen.insert(hash).second) continue;
    double at = 0;
    if (!c.per.empty()) {
      const double x = number(r["parameters"], c.per);
      if (!std::isfinite(x)) continue;
      at = x;
    }
    const auto& o = r["observables"];
    s[at].push_back({number(o, c.observable), within_of(o), pile_of(r)});
  }
  return s;
}

std::string label(const std::vector<std::pair<std::string, std::string>>& sel) {
  std::string t;
  for (const auto& [k, v] : sel) t += (t.empty() ? "" : ", ") + k + " = " + v;
  return t;
}

// A side's selection as {key: value text}, for the figures (the labels above are for reading).
nlohmann::json selects(const std::vector<std::pair<std::string, std::string>>& side) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : side) j[k] = v;
  return j;
}
}  // namespace

std::string pile_of(const nlohmann::json& record) {
  if (!record.contains("protocol") || record["protocol"].value("kind", std::string()) != "continued") return "";
  return record["protocol"].value("base_hash", std::string()) + "/r" + std::to_string(record.value("realisation", -1));
}

Matched matched_difference(const std::vector<PileRun>& a, const std::vector<PileRun>& b) {
  std::map<std::string, const PileRun*> by_pile;
  for (const auto& r : b)
    if (!r.pile.empty()) by_pile.emplace(r.pile, &r);
  std::vector<double> d, e;
  Matched m;
  for (const auto& r : a) {
    const auto it = r.pile.empty() ? by_pile.end() : by_pile.find(r.pile);
    if (it == by_pile.end()) continue;
    d.push_back(r.value - it->second->value);
    e.push_back(std::hypot(r.within, it->second->within));
    m.pairs.push_back({json_number(r.value), json_number(it->second->value)});
    by_pile.erase(it);  // one partner per run: a second a-run of the same pile stays unmatched
  }
  m.stat = slip::ensemble(d, e);
  m.unmatched = a.size() + b.size() - 2 * m.pairs.size();
  return m;
}

// The run's resolved value of each selected parameter (a number, a text or a boolean) is the selector's.
bool selection_matches(const nlohmann::json& params, const std::vector<std::pair<std::string, std::string>>& sel) {
  for (const auto& [k, v] : sel) {
    if (!params.contains(k)) return false;
    const auto& x = params[k];
    if (x.is_array()) {  // a vector (magnet.field_direction): its components as the study file writes them, "0,0,1"
      std::string t;
      for (const auto& e : x) t += (t.empty() ? "" : ",") + (e.is_number() ? shortest(e.get<double>()) : e.dump());
      if (t != v) return false;
    } else if (x.is_boolean()) {
      if ((x.get<bool>() ? "true" : "false") != v) return false;
    } else if (x.is_number()) {
      char* end = nullptr;
      const double want = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || std::abs(x.get<double>() - want) > 1e-12 * std::max(1.0, std::abs(want))) return false;
    } else if (!x.is_string() || x.get<std::string>() != v) {
      return false;
    }
  }
  return true;
}

std::vector<Contrast> read_contrasts(const std::string& study_path) {
  toml::table t;
  try {
    t = toml::parse_file(study_path);
  } catch (const toml::parse_error&) {
    return {};  // load_study reports the file's syntax errors
  }
  std::vector<Contrast> out;
  const auto* all = t["contrast"].as_table();
  if (!all) return out;
  for (const auto& [name, node] : *all) {
    const std::string where = "study file '" + study_path + "': [contrast." + std::string(name.str()) + "]";
    const auto* e = node.as_table();
    if (!e) throw InputError(where + " must be a table");
    static const std::vector<std::string> valid{"figure", "claim", "observable", "a", "b", "per", "matched", "thesis", "tolerance"};
    for (const auto& [k, v] : *e)
      if (std::find(valid.begin(), valid.end(), std::string(k.str())) == valid.end())
        throw InputError(where + ": unknown key '" + std::string(k.str()) + "'; valid: figure, claim, observable, a, b, per, matched, thesis, tolerance");
    Contrast c;
    c.name = std::string(name.str());
    c.figure = (*e)["figure"].value_or(std::string());
    c.claim = (*e)["claim"].value_or(std::string());
    c.observable = (*e)["observable"].value_or(std::string("alpha_r_deg"));
    c.per = (*e)["per"].value_or(std::string());
    if (std::none_of(ensemble_columns().begin(), ensemble_columns().end(), [&](const auto& col) { return c.observable == col.name; })) {
      std::string list;
      for (const auto& col : ensemble_columns()) list += (list.empty() ? "" : ", ") + std::string(col.name);
      throw InputError(where + ": observable = '" + c.observable + "' is not a ledger observable; valid: " + list);
    }
    auto selector = [&](const char* key) {
      std::vector<std::pair<std::string, std::string>> sel;
      if (const auto* s = (*e)[key].as_table())
        for (const auto& [k, v] : *s) sel.emplace_back(std::string(k.str()), text_of(v));
      else if (e->contains(key))
        throw InputError(where + ": " + key + " must be a table of parameter values, e.g. { \"contact.normal\" = \"hertz\" }");
      return sel;
    };
    c.a = selector("a");
    c.b = selector("b");
    if (c.a.empty()) throw InputError(where + ": a = { ... } (the parameter values of the runs it is about) is required");
    if (e->contains("matched")) {
      const auto m = (*e)["matched"].value<bool>();
      if (!m || !(*e)["matched"].is_boolean()) throw InputError(where + ": matched must be true or false");
      c.matched = *m;
      if (c.matched && c.b.empty()) throw InputError(where + ": matched = true pairs the runs of a with those of b: b = { ... } is required");
    }
    // No thesis value: a measurement beside the thesis's (an ablation), reported without a verdict.
    if (e->contains("thesis") != e->contains("tolerance")) throw InputError(where + ": thesis = ... and tolerance = ... go together");
    c.thesis = (*e)["thesis"].value_or(double(NAN));
    c.tolerance = (*e)["tolerance"].value_or(double(NAN));
    if (e->contains("tolerance") && !(c.tolerance >= 0))
      throw InputError(where + ": tolerance must be >= 0, got " + std::to_string(c.tolerance));
    out.push_back(c);
  }
  // In the order of the thesis's figures (a TOML table has no order of its own).
  std::stable_sort(out.begin(), out.end(), [](const Contrast& x, const Contrast& y) { return x.figure < y.figure; });
  return out;
}

nlohmann::json contrast_results(const std::vector<Contrast>& contrasts, const std::vector<nlohmann::json>& records) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : contrasts) {
    const Side a = side_of(c, c.a, records), b = c.b.empty() ? Side{} : side_of(c, c.b, records);
    nlohmann::json groups = nlohmann::json::array();
    double sw = 0, swd = 0;
    std::vector<std::pair<double, double>> d;  // difference, error
    std::size_t n_min = 0;
    bool first = true;
    // Every point either side has (a figure shows what there is); a difference where both have it.
    std::set<double> points;
    for (const auto& side : {&a, &b})
      for (const auto& kv : *side) points.insert(kv.first);
    for (const double at : points) {
      const auto ia = a.find(at), ib = b.find(at);
      const auto sa = ia != a.end() ? side_stat(ia->second) : slip::EnsembleStat{};
      const auto sb = ib != b.end() ? side_stat(ib->second) : slip::EnsembleStat{};
      double diff = c.b.empty() ? sa.mean : sa.mean - sb.mean;
      double err = c.b.empty() ? sa.sem : std::hypot(sa.sem, sb.sem);
      std::size_t n = c.b.empty() ? sa.n : std::min(sa.n, sb.n);
      nlohmann::json g{{"n_a", sa.n}, {"a", json_number(sa.mean)}, {"a_err", json_number(sa.sem)}};
      if (c.matched && ia != a.end() && ib != b.end()) {
        const Matched m = matched_difference(ia->second, ib->second);
        diff = m.stat.mean;
        err = m.stat.sem;
        n = m.stat.n;
        g.update({{"n_pairs", m.stat.n}, {"unmatched", m.unmatched}, {"pair_sd", json_number(m.stat.sd)}, {"pairs", m.pairs}});
      } else if (c.matched) {
        diff = err = NAN;
        n = 0;
      }
      g.update({{"difference", json_number(diff)}, {"error", json_number(err)}});
      if (!c.per.empty()) g["at"] = at;
      if (!c.b.empty()) g.update({{"n_b", sb.n}, {"b", json_number(sb.mean)}, {"b_err", json_number(sb.sem)}});
      // Each point's own verdict: where the difference varies with `per`, the weighted mean hides it.
      if (std::isfinite(c.thesis) && std::isfinite(diff) && err > 0)
        g["verdict"] = n < 2 ? std::string(c.matched ? "inconclusive (one pair)" : "inconclusive (one realisation)")
                             : slip::verdict(diff, err, c.thesis, c.tolerance);
      groups.push_back(g);
      if (!std::isfinite(diff) || !(err > 0)) continue;
      n_min = first ? n : std::min(n_min, n);
      first = false;
      d.emplace_back(diff, err);
      sw += 1 / (err * err);
      swd += diff / (err * err);
    }
    double value = NAN, error = NAN, chi2 = NAN;
    if (sw > 0) {
      value = swd / sw;
      error = 1 / std::sqrt(sw);
      if (d.size() >= 2) {
        double s = 0;
        for (const auto& [x, e] : d) s += (x - value) * (x - value) / (e * e);
        chi2 = s / double(d.size() - 1);
        error *= std::sqrt(std::max(1.0, chi2));
      }
    }
    // A selector key no record has (a misspelt parameter) selects nothing: said, not silent.
    std::string unknown;
    for (const auto& side : {&c.a, &c.b})
      for (const auto& [k, v] : *side)
        if (!records.empty() && std::none_of(records.begin(), records.end(), [&](const auto& r) {
              return r.contains("parameters") && r["parameters"].contains(k);
            }))
          unknown = k;
    std::string verdict = slip::verdict(value, error, c.thesis, c.tolerance);
    if (!d.empty() && n_min < 2)
      verdict = c.matched ? "inconclusive (one pair: no pile-to-pile scatter)" : "inconclusive (one realisation: no pile-to-pile scatter)";
    const bool any_runs = !a.empty() && !b.empty();
    if (!std::isfinite(c.thesis)) verdict = d.empty() ? "no data" : "no thesis value (a measurement beside the thesis's)";
    if (!unknown.empty()) verdict = "no data: no run has a parameter '" + unknown + "'";
    else if (c.matched && d.empty() && any_runs)
      verdict = "no data: no run of a continues the same base pile as a run of b (matched = true pairs runs of one pile)";
    // A difference that changes with `per` far beyond its errors is not one number: the weighted mean's
    // verdict stands, with each point's beside it.
    else if (d.size() >= 3 && chi2 > kVariesChi2) verdict += " (the difference varies with " + c.per + ": see each point)";
    // The labels name what tells the sides apart; what both fix is said once ("both").
    std::vector<std::pair<std::string, std::string>> a_own, b_own, both;
    for (const auto& kv : c.a) (std::find(c.b.begin(), c.b.end(), kv) != c.b.end() ? both : a_own).push_back(kv);
    for (const auto& kv : c.b)
      if (std::find(c.a.begin(), c.a.end(), kv) == c.a.end()) b_own.push_back(kv);
    out.push_back({{"name", c.name}, {"figure", c.figure}, {"claim", c.claim}, {"observable", c.observable}, {"per", c.per},
                   {"a", label(c.b.empty() ? c.a : a_own)}, {"b", label(b_own)}, {"both", label(both)}, {"groups", groups}, {"value", json_number(value)}, {"error", json_number(error)},
                   {"reduced_chi2", json_number(chi2)}, {"matched", c.matched}, {"thesis", json_number(c.thesis)}, {"tolerance", json_number(c.tolerance)}, {"verdict", verdict},
                   {"a_selects", selects(c.a)}, {"b_selects", selects(c.b)}});
  }
  return out;
}

std::string contrast_label(const nlohmann::json& c) {
  const std::string both = c.value("both", std::string());
  return c["b"].get<std::string>().empty()
             ? c["observable"].get<std::string>() + " at " + c["a"].get<std::string>()
             : c["observable"].get<std::string>() + ": (" + c["a"].get<std::string>() + ") - (" + c["b"].get<std::string>() + ")" +
                   (both.empty() ? "" : "; both " + both);
}

std::string contrast_markdown(const nlohmann::json& results) {
  if (results.empty()) return "";
  std::ostringstream md;
  md << "| figure | contrast | thesis says | at each point (n) | magpile | chi^2/dof | thesis | tolerance | verdict |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : results) {
    const std::string what = contrast_label(c);
    std::string each;
    for (const auto& g : c["groups"]) {
      std::string n = std::to_string(g["n_a"].get<std::size_t>());
      if (g.contains("n_b")) n += "/" + std::to_string(g["n_b"].get<std::size_t>());
      if (g.contains("n_pairs")) {
        const auto pairs = g["n_pairs"].get<std::size_t>();
        n = std::to_string(pairs) + (pairs == 1 ? " pair" : " pairs");
      }
      each += std::string(each.empty() ? "" : "; ") + (g.contains("at") ? c["per"].get<std::string>() + " = " + shortest(g["at"].get<double>()) + ": " : "") +
              fmt(g["difference"], 2) + " ± " + fmt(g["error"], 2) + " (" + n + (g.contains("verdict") ? ", " + g["verdict"].get<std::string>() : "") + ")";
    }
    md << "| " << c["figure"].get<std::string>() << " | " << what << " | " << c["claim"].get<std::string>() << " | "
       << (each.empty() ? "no runs yet" : each) << " | " << fmt(c["value"], 2) << " ± " << fmt(c["error"], 2) << " | "
       << fmt(c["reduced_chi2"], 2) << " | " << fmt(c["thesis"], 2) << " | " << fmt(c["tolerance"], 2) << " | "
       << c["verdict"].get<std::string>() << " |\n";
  }
  return md.str();
}

}  // namespace magpile::studies
