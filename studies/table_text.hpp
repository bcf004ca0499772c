// The text of a number in the markdown tables the studies write (docs/results.md): fixed digits, "-" for a
// value that is not a number (a JSON null: no data).
#pragma once
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace magpile::studies {

inline std::string fmt(const nlohmann::json& v, int digits) {
  if (!v.is_number()) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v.get<double>());
  return b;
}

}  // namespace magpile::studies
