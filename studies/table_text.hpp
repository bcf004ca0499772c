// The text of a number in the markdown tables the studies write (docs/results.md): fixed digits, "-" for a
// value that is not a number (a JSON null: no data); and a point's id as a reader wants it.
#pragma once
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "core/json_number.hpp"

namespace magpile::studies {

inline std::string fmt(const nlohmann::json& v, int digits) {
  if (!v.is_number()) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v.get<double>());
  return b;
}

// obj[key] where it is a number, else NaN.
inline double number_in(const nlohmann::json& obj, const std::string& key) {
  return obj.contains(key) && obj[key].is_number() ? obj[key].get<double>() : std::numeric_limits<double>::quiet_NaN();
}

// The shortest text that reads back as the same number: 0.1, not 0.10000000000000001; 1.5, not 2.
inline std::string shortest(double x) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

// A JSON value as a table cell: a number in its shortest form, a text as it is, "-" for null.
inline std::string json_text(const nlohmann::json& v) {
  return v.is_string() ? v.get<std::string>() : v.is_number() ? shortest(v.get<double>()) : v.is_null() ? "-" : v.dump();
}

// Whether a number of a point id starts at id[k]: a digit at the start or after a '_' or '-' (the separators
// of "key_value_key_value"; digits inside a key, "fig4_5"'s 4, are not one).
inline bool number_starts_at(const std::string& id, std::size_t k) {
  return k < id.size() && std::isdigit(static_cast<unsigned char>(id[k])) && (k == 0 || id[k - 1] == '_' || id[k - 1] == '-');
}

// A point's id names its swept values as the study file's values were read, to 17 digits
// ("contact.e_0.10000000000000001", which keeps ids distinct and stable in run files and the ledger); the
// tables show each such number in its shortest form that reads back as the same double ("contact.e_0.1").
// Only the text changes: records are still grouped by their ids.
inline std::string display_point(const std::string& id) {
  std::string out;
  std::size_t i = 0;
  while (i < id.size()) {
    if (!number_starts_at(id, i)) { out += id[i++]; continue; }
    std::size_t j = i;
    while (j < id.size() && (std::isdigit(static_cast<unsigned char>(id[j])) || id[j] == '.' || id[j] == 'e' || id[j] == '-' ||
                             id[j] == '+'))
      ++j;
    // A number ends at the next '_' (the separator of "key_value_key_value"); anything else is left alone.
    const std::string num = id.substr(i, j - i);
    char* end = nullptr;
    const double v = std::strtod(num.c_str(), &end);
    char b[32];
    const auto r = std::to_chars(b, b + sizeof b, v);
    const bool whole = (j == id.size() || id[j] == '_') && end == num.c_str() + num.size();
    const bool real = num.find_first_of(".e") != std::string::npos;  // long integers stay exact
    if (whole && real && num.size() > 15 && r.ec == std::errc()) out.append(b, r.ptr);
    else out += num;
    i = j;
  }
  return out;
}

// Point ids in the order a reader expects: the numbers in them compared as numbers ("magnet.R_2" before
// "magnet.R_10", "container.length_0.032" before "container.length_0.04"), the rest as text.
struct NaturalLess {
  bool operator()(const std::string& a, const std::string& b) const {
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
      if (number_starts_at(a, i) && number_starts_at(b, j)) {
        char *ea = nullptr, *eb = nullptr;
        const double x = std::strtod(a.c_str() + i, &ea), y = std::strtod(b.c_str() + j, &eb);
        if (x != y) return x < y;
        i = static_cast<std::size_t>(ea - a.c_str());
        j = static_cast<std::size_t>(eb - b.c_str());
        continue;
      }
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
    return a.size() - i < b.size() - j;
  }
};

}  // namespace magpile::studies
