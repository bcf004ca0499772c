#include "studies/compare_spec.hpp"

#include <limits>
#include <string>

#include "core/errors.hpp"
#include "studies/toml_text.hpp"

namespace magpile::studies {

Comparison read_comparison(const toml::table& table, const std::string& column, const StudySpec& s, const std::string& path) {
  const auto* e = &table;
  Comparison cmp;
  cmp.column = column;
  const std::string field = path + ": compare." + cmp.column;
  cmp.group = (*e)["group"].value_or(std::string());
  cmp.trend = (*e)["trend"].value_or(std::string());
  cmp.law = (*e)["law"].value_or(std::string());
  cmp.figure = (*e)["figure"].value_or(s.reproduces);
  if (e->contains("slope")) { cmp.kind = "slope"; cmp.expected = (*e)["slope"].value_or(0.0); }
  else if (e->contains("mean")) { cmp.kind = "mean"; cmp.expected = (*e)["mean"].value_or(0.0); }
  else if (e->contains("sign")) {
    cmp.kind = "mean";
    cmp.expected = std::numeric_limits<double>::quiet_NaN();
    cmp.sign = (*e)["sign"].value_or(std::string());
    if (cmp.sign != "negative" && cmp.sign != "positive")
      throw InputError(field + ".sign: '" + cmp.sign + "' is not one of negative, positive");
  } else if (e->contains("minimum")) { cmp.kind = "minimum"; cmp.expected = (*e)["minimum"].value_or(0.0); }
  else if (!cmp.group.empty()) { cmp.kind = "slope"; cmp.expected = std::numeric_limits<double>::quiet_NaN(); }
  else throw InputError(field + " needs slope = ..., mean = ..., sign = ... or minimum = ... (or group = ... for slopes without a thesis value)");
  if (cmp.kind == "mean" && !cmp.group.empty()) throw InputError(field + ".group: a slope or a minimum is fitted per group, not a mean");
  if ((cmp.group.empty() || cmp.kind != "slope") && (!cmp.trend.empty() || !cmp.law.empty()))
    throw InputError(field + ": trend and law describe the slopes of a group: give slope and group = \"<swept key>\"");
  if (e->contains("select")) {
    if (!(*e)["select"].as_table()) throw InputError(field + ".select must be a table of parameter values, e.g. { \"walls.mu\" = 0.5 }");
    cmp.select = read_set((*e)["select"].as_table(), field + ".select");
  }
  if (!cmp.trend.empty() && cmp.trend != "decreasing" && cmp.trend != "increasing")
    throw InputError(field + ".trend: '" + cmp.trend + "' is not one of decreasing, increasing");
  if (!cmp.law.empty() && cmp.law != "inverse") throw InputError(field + ".law: '" + cmp.law + "' is not one of inverse");
  cmp.tolerance = (*e)["tolerance"].value_or(0.0);
  cmp.x_min = (*e)["x_min"].value_or(-1e300);
  cmp.x_max = (*e)["x_max"].value_or(1e300);
  if (!cmp.group.empty()) {
    bool swept = false;
    for (const auto& [key, vals] : s.sweep) swept = swept || key == cmp.group;
    for (const auto& sw : s.sweeps)
      for (const auto& [key, vals] : sw) swept = swept || key == cmp.group;
    if (!swept) throw InputError(field + ".group: '" + cmp.group + "' is not a swept key of the study");
  }
  return cmp;
}

}  // namespace magpile::studies
