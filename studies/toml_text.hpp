// A study file's TOML values as the text the parameter system reads (studies/study_spec.cpp and
// studies/compare_spec.cpp): numbers to 17 digits (every double reads back as itself), vectors as "a,b,c".
#pragma once
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "core/errors.hpp"

namespace magpile::studies {

inline std::string node_text(const toml::node& n, const std::string& where) {
  if (auto s = n.value<std::string>()) return *s;
  if (n.is_integer()) return std::to_string(*n.value<int64_t>());
  if (auto d = n.value<double>()) {
    std::ostringstream os;
    os.precision(17);
    os << *d;
    return os.str();
  }
  if (auto b = n.value<bool>()) return *b ? "true" : "false";
  if (const auto* a = n.as_array()) {
    std::string out;
    for (const auto& e : *a) out += (out.empty() ? "" : ",") + node_text(e, where);
    return out;
  }
  throw InputError(where + ": unsupported value");
}

inline std::vector<std::pair<std::string, std::string>> read_set(const toml::table* t, const std::string& where) {
  std::vector<std::pair<std::string, std::string>> out;
  if (!t) return out;
  for (const auto& [k, v] : *t) out.emplace_back(std::string(k.str()), node_text(v, where + "." + std::string(k.str())));
  return out;
}

}  // namespace magpile::studies
