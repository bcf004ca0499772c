#include "studies/run_cost.hpp"

#include <algorithm>
#include <cmath>

namespace magpile::studies {
namespace {

double number(const nlohmann::json& values, const char* key) {
  const auto it = values.find(key);
  return it != values.end() && it->is_number() ? it->get<double>() : NAN;
}

std::string kind_of(const nlohmann::json& values, bool continued) {
  const double W = number(values, "container.width"), R = number(values, "magnet.R");
  std::string k = W > 0 ? "3D" : "2D";
  if (R > 0) k += ", R > 0, mts_every " + std::to_string(static_cast<long>(number(values, "magnet.mts_every")));
  else k += ", R = 0";
  return k + (continued ? ", continued" : ", grown from empty");
}

// L^2 (2D) or L^2 W (3D): what the number of grains of a heap filling its container grows with.
double size_of(const nlohmann::json& values) {
  const double L = number(values, "container.length"), W = number(values, "container.width");
  return W > 0 ? L * L * W : L * L;
}

}  // namespace

RunCost::RunCost(const std::vector<nlohmann::json>& records) {
  for (const auto& r : records) {
    if (r.contains("shared_from") || !r.contains("parameters") || !r.contains("cost")) continue;
    const auto& v = r["parameters"];
    const double cpu = number(r["cost"], "cpu_s"), T = number(v, "time.duration"), size = size_of(v);
    if (!(cpu > 0) || !(T > 0) || !(size > 0)) continue;
    const bool continued = r.value("protocol", nlohmann::json::object()).value("kind", std::string()) == "continued";
    rates_.push_back({kind_of(v, continued), cpu / (T * size)});
  }
}

CostEstimate RunCost::estimate(const nlohmann::json& values, bool continued) const {
  CostEstimate e;
  e.kind = kind_of(values, continued);
  std::vector<double> same;
  for (const auto& r : rates_)
    if (r.kind == e.kind) same.push_back(r.rate);
  e.basis = same.size();
  if (same.empty()) {
    e.cpu_s = NAN;
    return e;
  }
  std::sort(same.begin(), same.end());
  const std::size_t n = same.size();
  const double median = n % 2 ? same[n / 2] : 0.5 * (same[n / 2 - 1] + same[n / 2]);
  e.cpu_s = median * number(values, "time.duration") * size_of(values);
  return e;
}

}  // namespace magpile::studies
