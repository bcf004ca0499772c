#include "studies/figure_index.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "studies/contrast.hpp"
#include "studies/table_text.hpp"

namespace magpile::studies {

namespace {


// "4.13" of "Fig 4.13" as (4, 13) for ordering; figures first, then sections and tables in their text's order.
std::tuple<int, int, int, std::string> figure_order(const std::string& figure) {
  int a = 0, b = 0;
  if (std::sscanf(figure.c_str(), "Fig %d.%d", &a, &b) == 2 || std::sscanf(figure.c_str(), "Figs %d.%d", &a, &b) == 2) return {0, a, b, figure};
  return {1, 0, 0, figure};
}

std::string band(const nlohmann::json& thesis, const nlohmann::json& tolerance) {
  if (!thesis.is_number()) return "-";
  return fmt(thesis, 2) + (tolerance.is_number() && tolerance.get<double>() > 0 ? " ± " + fmt(tolerance, 2) : "");
}

nlohmann::json row(const std::string& figure, const std::string& study, const std::string& quantity, const std::string& thesis,
                   const nlohmann::json& value, const nlohmann::json& error, const nlohmann::json& verdict) {
  return {{"figure", figure}, {"study", study}, {"quantity", quantity}, {"thesis", thesis}, {"value", value}, {"error", error},
          {"verdict", json_text(verdict)}};
}

// A comparison made at every point of a sweep (e.g. F_net in the bulk at R = 1 ... 10) as one row: the range
// of its values, the largest error, and how many points each verdict has.
nlohmann::json collapse_points(const nlohmann::json& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < rows.size();) {
    std::size_t j = i + 1;
    const auto& r = rows[i];
    // Neighbours along x only: points at one x that differ in another key (two container lengths at R = 0)
    // stay rows of their own.
    std::vector<nlohmann::json> xs{r.value("x", nlohmann::json())};
    if (r.contains("mean_of"))
      while (j < rows.size() && rows[j].contains("mean_of") && rows[j]["mean_of"] == r["mean_of"] && rows[j]["study"] == r["study"] &&
             rows[j]["figure"] == r["figure"] && rows[j]["thesis"] == r["thesis"] &&
             std::find(xs.begin(), xs.end(), rows[j].value("x", nlohmann::json())) == xs.end()) {
        xs.push_back(rows[j].value("x", nlohmann::json()));
        ++j;
      }
    if (j == i + 1) {
      nlohmann::json one = r;
      for (const char* k : {"mean_of", "x", "x_key"}) one.erase(k);
      out.push_back(one);
      i = j;
      continue;
    }
    const double inf = std::numeric_limits<double>::infinity();
    double lo = inf, hi = -inf, err = 0, x0 = inf, x1 = -inf;
    std::map<std::string, int> verdicts;
    for (std::size_t k = i; k < j; ++k) {
      const auto& q = rows[k];
      if (q["value"].is_number()) lo = std::min(lo, q["value"].get<double>()), hi = std::max(hi, q["value"].get<double>());
      if (q["error"].is_number()) err = std::max(err, q["error"].get<double>());
      if (q["x"].is_number()) x0 = std::min(x0, q["x"].get<double>()), x1 = std::max(x1, q["x"].get<double>());
      ++verdicts[q["verdict"].get<std::string>()];
    }
    std::string v;
    for (const auto& [name, n] : verdicts) v += (v.empty() ? "" : "; ") + name + " at " + std::to_string(n) + " of " + std::to_string(j - i);
    nlohmann::json c = r;
    c.erase("mean_of");
    c.erase("x");
    c.erase("x_key");
    c["quantity"] = r["mean_of"].get<std::string>() + " at " + r.value("x_key", std::string("x")) + " = " + shortest(x0) + " to " + shortest(x1) +
                    " (" + std::to_string(j - i) + " points)";
    c["range"] = {json_number(lo), json_number(hi)};  // null where no point had a value
    c["error"] = err;
    c["value"] = nullptr;
    c["verdict"] = v;
    out.push_back(c);
    i = j;
  }
  return out;
}

}  // namespace

nlohmann::json figure_index(const std::vector<std::pair<std::string, nlohmann::json>>& tables) {
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [study, t] : tables) {
    for (const auto& f : t.value("fits", nlohmann::json::array())) {
      const std::string figure = f.value("figure", std::string("-"));
      const std::string obs = f["observable"].get<std::string>(), x = f.value("x", std::string("x"));
      const std::string over = " over " + x + " >= " + fmt(f["x_min"], 0);
      const std::string kind = f.value("kind", std::string());
      if (kind == "mean") {
        rows.push_back(row(figure, study, obs + " at " + display_point(f["point"].get<std::string>()),
                           f.contains("claim") ? f["claim"].get<std::string>() : band(f["thesis"], f["tolerance"]), f["value"], f["error"], f["verdict"]));
        rows.back()["mean_of"] = obs;  // a point of a per-point comparison: collapsed with its neighbours below
        rows.back()["x"] = f["x_min"];
        rows.back()["x_key"] = x;
      } else if (kind == "slope") {
        rows.push_back(row(figure, study, "d " + obs + " / d " + x + over, band(f["thesis"], f["tolerance"]), f["value"], f["error"], f["verdict"]));
      } else if (kind == "minimum") {
        const std::string g = f["group"].get<std::string>();
        for (const auto& m : f["groups"]) {
          const std::string at = g.empty() ? "" : " at " + g + " = " + json_text(m["group_value"]);
          rows.push_back(row(figure, study, "where " + obs + " is lowest along " + x + at, band(m["thesis"], m["tolerance"]), m["x_min"],
                             m["x_min_error"], m["verdict"]));
          const auto first = m.value("x_first", nlohmann::json());
          rows.push_back(row(figure, study, "the depth of that minimum below " + (first.is_number() ? x + " = " + json_text(first) : "the first point") + at,
                             "-", m["depth"], m["depth_error"], m["depth"].is_number() ? "a measurement (the contrasts compare the depth)" : "no data"));
        }
      } else if (kind == "group_slope") {
        const std::string g = f["group"].get<std::string>();
        for (const auto& s : f["groups"])
          rows.push_back(row(figure, study, "d " + obs + " / d " + x + over + " at " + g + " = " + json_text(s["group_value"]),
                             band(s["thesis"], s["tolerance"]), s["value"], s["error"], s["verdict"]));
        if (f.contains("trend"))
          rows.push_back(row(figure, study, "that slope's change per unit " + g, f["trend"]["claim"].get<std::string>(), f["trend"]["value"],
                             f["trend"]["error"], f["trend"]["verdict"]));
        if (f.contains("law"))
          rows.push_back(row(figure, study, "that slope against 1 / " + g + " (scale A; a constant beside it)", "slope = A / " + g,
                             f["law"].value("scale", nlohmann::json()), f["law"].value("scale_error", nlohmann::json()), f["law"]["verdict"]));
      }
    }
    for (const auto& c : t.value("contrasts", nlohmann::json::array()))
      rows.push_back(row(c.value("figure", std::string("-")), study, contrast_label(c), band(c["thesis"], c["tolerance"]), c["value"], c["error"],
                         c["verdict"]));
  }
  // Studies that share their runs (`[study] reuse`) make some comparisons twice: one row, both studies.
  nlohmann::json merged = nlohmann::json::array();
  for (const auto& r : rows) {
    auto same = std::find_if(merged.begin(), merged.end(), [&](const nlohmann::json& m) {
      return m["figure"] == r["figure"] && m["quantity"] == r["quantity"] && m["value"] == r["value"] && m["error"] == r["error"];
    });
    if (same == merged.end()) merged.push_back(r);
    else (*same)["study"] = (*same)["study"].get<std::string>() + ", " + r["study"].get<std::string>();
  }
  rows = collapse_points(merged);
  std::stable_sort(rows.begin(), rows.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return figure_order(a["figure"].get<std::string>()) < figure_order(b["figure"].get<std::string>());
  });
  return rows;
}

std::string figure_index_markdown(const nlohmann::json& rows) {
  std::ostringstream md;
  md << "| figure | quantity | thesis | magpile | verdict | study |\n|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    md << "| " << r["figure"].get<std::string>() << " | " << r["quantity"].get<std::string>() << " | " << r["thesis"].get<std::string>() << " | "
       << (r.contains("range") ? fmt(r["range"][0], 3) + " to " + fmt(r["range"][1], 3) + " (each ± " + fmt(r["error"], 3) + " or less)"
                               : fmt(r["value"], 3) + " ± " + fmt(r["error"], 3))
       << " | " << r["verdict"].get<std::string>() << " | " << r["study"].get<std::string>()
       << " |\n";
  return md.str();
}

}  // namespace magpile::studies
