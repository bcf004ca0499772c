#include "core/params.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "core/errors.hpp"

namespace magpile {

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string fmt_double(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

std::string range_text(const ParamSpec& s) {
  std::ostringstream os;
  switch (s.type) {
    case ParamType::Boolean: return "true or false";
    case ParamType::Text: return "any text";
    case ParamType::Choice: {
      os << "one of {";
      for (std::size_t i = 0; i < s.choices.size(); ++i) os << (i ? ", " : "") << s.choices[i];
      os << "}";
      return os.str();
    }
    default: break;
  }
  os << (s.min_exclusive ? "(" : "[") << fmt_double(s.min) << ", " << fmt_double(s.max) << "]";
  if (s.type == ParamType::Vector3) os << " for each component, not all zero";
  if (!s.unit.empty() && s.unit != "1") os << " " << s.unit;
  return os.str();
}

double parse_real(const std::string& key, const std::string& text, const std::string& origin) {
  const std::string t = trim(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
    throw InputError(origin + ": parameter '" + key + "' expects a number, got '" + text + "'");
  if (!std::isfinite(v))
    throw InputError(origin + ": parameter '" + key + "' must be finite, got '" + text + "'");
  return v;
}

}  // namespace

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::Real: return "real";
    case ParamType::Integer: return "integer";
    case ParamType::Boolean: return "boolean";
    case ParamType::Choice: return "choice";
    case ParamType::Vector3: return "vector3";
    case ParamType::Text: return "text";
  }
  return "?";
}

std::string to_string(const ParamValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>) return fmt_double(x);
        else if constexpr (std::is_same_v<T, long long>) return std::to_string(x);
        else if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return x;
        else return "[" + fmt_double(x.x) + ", " + fmt_double(x.y) + ", " + fmt_double(x.z) + "]";
      },
      v);
}

// ---------------------------------------------------------------- schema

void ParamSchema::add(ParamSpec spec) {
  if (index_.count(spec.key)) throw std::logic_error("parameter declared twice: " + spec.key);
  index_[spec.key] = specs_.size();
  specs_.push_back(std::move(spec));
}

ParamSchema& ParamSchema::real(std::string key, double def, std::string unit, double min, double max,
                               std::string doc, std::string source, bool min_exclusive) {
  ParamSpec s{std::move(key), ParamType::Real, std::move(unit), def, min, max, min_exclusive, {},
              std::move(doc), std::move(source)};
  add(std::move(s));
  return *this;
}
ParamSchema& ParamSchema::integer(std::string key, long long def, double min, double max, std::string doc,
                                  std::string source) {
  add(ParamSpec{std::move(key), ParamType::Integer, "1", def, min, max, false, {}, std::move(doc), std::move(source)});
  return *this;
}
ParamSchema& ParamSchema::boolean(std::string key, bool def, std::string doc, std::string source) {
  add(ParamSpec{std::move(key), ParamType::Boolean, "", def, 0, 1, false, {}, std::move(doc), std::move(source)});
  return *this;
}
ParamSchema& ParamSchema::choice(std::string key, std::string def, std::vector<std::string> choices,
                                 std::string doc, std::string source) {
  add(ParamSpec{std::move(key), ParamType::Choice, "", std::move(def), 0, 0, false, std::move(choices),
                std::move(doc), std::move(source)});
  return *this;
}
ParamSchema& ParamSchema::vector3(std::string key, Vec3 def, std::string unit, double min, double max,
                                  std::string doc, std::string source) {
  add(ParamSpec{std::move(key), ParamType::Vector3, std::move(unit), def, min, max, false, {}, std::move(doc),
                std::move(source)});
  return *this;
}
ParamSchema& ParamSchema::text(std::string key, std::string def, std::string doc) {
  add(ParamSpec{std::move(key), ParamType::Text, "", std::move(def), 0, 0, false, {}, std::move(doc), ""});
  return *this;
}
ParamSchema& ParamSchema::preset(std::string name, std::string doc,
                                 std::vector<std::pair<std::string, std::string>> overrides) {
  // Presets are assembled from every module's contribution: a second call appends.
  auto& pr = presets_[name];
  if (pr.doc.empty()) pr.doc = std::move(doc);
  for (auto& o : overrides) pr.overrides.push_back(std::move(o));
  return *this;
}

const ParamSpec* ParamSchema::find(const std::string& key) const {
  const auto it = index_.find(key);
  return it == index_.end() ? nullptr : &specs_[it->second];
}

std::vector<std::string> ParamSchema::suggest(const std::string& key, std::size_t max_n) const {
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const auto& s : specs_) {
    // Match either the whole key or its last component, so "diameter" finds "grain.diameter".
    const auto dot = s.key.rfind('.');
    const std::string leaf = dot == std::string::npos ? s.key : s.key.substr(dot + 1);
    const std::size_t d = std::min(edit_distance(key, s.key), edit_distance(key, leaf));
    if (d <= std::max<std::size_t>(2, key.size() / 3)) scored.emplace_back(d, s.key);
  }
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < max_n; ++i) out.push_back(scored[i].second);
  return out;
}

const ParamSpec& ParamSchema::at(const std::string& key) const {
  if (const auto* s = find(key)) return *s;
  std::string msg = "unknown parameter '" + key + "'";
  const auto near = suggest(key);
  if (!near.empty()) {
    msg += "; did you mean ";
    for (std::size_t i = 0; i < near.size(); ++i) msg += (i ? ", '" : "'") + near[i] + "'";
    msg += "?";
  }
  msg += " (`magpile params` lists all " + std::to_string(specs_.size()) + ")";
  throw InputError(msg);
}

std::vector<std::string> ParamSchema::preset_names() const {
  std::vector<std::string> n;
  for (const auto& [k, v] : presets_) n.push_back(k);
  return n;
}

const std::vector<std::pair<std::string, std::string>>& ParamSchema::preset_overrides(const std::string& name) const {
  const auto it = presets_.find(name);
  if (it == presets_.end()) {
    std::string msg = "unknown preset '" + name + "'; valid presets: ";
    const auto names = preset_names();
    for (std::size_t i = 0; i < names.size(); ++i) msg += (i ? ", " : "") + names[i];
    throw InputError(msg);
  }
  return it->second.overrides;
}

// ---------------------------------------------------------------- resolved set

Params::Params(const ParamSchema& schema) : schema_(&schema) {
  for (const auto& s : schema.specs()) values_[s.key] = s.def;
}

Params Params::resolve(const ParamSchema& schema, const std::optional<std::string>& preset,
                       const std::optional<std::string>& toml_path, const std::vector<std::string>& set_args) {
  Params p(schema);
  std::optional<std::string> file_preset;
  toml::table file_tbl;
  if (toml_path) {
    // A folder opens as a stream and parses as an empty table: it must be refused by name.
    std::error_code ec;
    if (std::filesystem::is_directory(*toml_path, ec))
      throw InputError("config file '" + *toml_path + "' is a folder, not a TOML file");
    std::ifstream probe(*toml_path);
    if (!probe) throw InputError("cannot read config file '" + *toml_path + "'");
    try {
      file_tbl = toml::parse_file(*toml_path);
    } catch (const toml::parse_error& e) {
      std::ostringstream os;
      os << "config file '" << *toml_path << "' line " << e.source().begin.line << ": " << e.description();
      throw InputError(os.str());
    }
    if (auto pr = file_tbl["preset"].value<std::string>()) file_preset = *pr;
  }
  if (preset) p.apply_preset(*preset);
  else if (file_preset) p.apply_preset(*file_preset);
  if (toml_path) {
    std::ostringstream os;
    os << file_tbl;
    p.load_toml_string(os.str(), *toml_path);
  }
  for (const auto& a : set_args) {
    const auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--set expects key=value, got '" + a + "'");
    p.set_text(trim(a.substr(0, eq)), a.substr(eq + 1));
  }
  return p;
}

void Params::apply_preset(const std::string& name) {
  for (const auto& [k, v] : schema_->preset_overrides(name)) set_text(k, v, "preset " + name);
  preset_ = name;
}

void Params::validate(const ParamSpec& s, const ParamValue& v, const std::string& origin) const {
  auto fail = [&](const std::string& why) {
    throw InputError(origin + ": parameter '" + s.key + "' = " + to_string(v) + " " + why + "; allowed: " +
                     range_text(s));
  };
  auto check_num = [&](double x) {
    if (!std::isfinite(x)) fail("is not finite");
    if (x < s.min || x > s.max || (s.min_exclusive && x == s.min)) fail("is out of range");
  };
  switch (s.type) {
    case ParamType::Real: check_num(std::get<double>(v)); break;
    case ParamType::Integer: check_num(static_cast<double>(std::get<long long>(v))); break;
    case ParamType::Vector3: {
      const Vec3 w = std::get<Vec3>(v);
      check_num(w.x); check_num(w.y); check_num(w.z);
      if (w.x == 0 && w.y == 0 && w.z == 0) fail("is the zero vector");
      break;
    }
    case ParamType::Choice: {
      const auto& c = std::get<std::string>(v);
      if (std::find(s.choices.begin(), s.choices.end(), c) == s.choices.end()) fail("is not a valid choice");
      break;
    }
    default: break;
  }
}

void Params::set_value(const std::string& key, const ParamValue& v, const std::string& origin) {
  const ParamSpec& s = schema_->at(key);
  ParamValue w = v;
  // Accept integers where reals are expected (TOML writes 1 for 1.0).
  if (s.type == ParamType::Real && std::holds_alternative<long long>(w))
    w = static_cast<double>(std::get<long long>(w));
  const bool type_ok = (s.type == ParamType::Real && std::holds_alternative<double>(w)) ||
                       (s.type == ParamType::Integer && std::holds_alternative<long long>(w)) ||
                       (s.type == ParamType::Boolean && std::holds_alternative<bool>(w)) ||
                       ((s.type == ParamType::Choice || s.type == ParamType::Text) &&
                        std::holds_alternative<std::string>(w)) ||
                       (s.type == ParamType::Vector3 && std::holds_alternative<Vec3>(w));
  if (!type_ok)
    throw InputError(origin + ": parameter '" + key + "' expects a " + to_string(s.type) + ", got " + to_string(v));
  validate(s, w, origin);
  values_[key] = w;
}

void Params::set_text(const std::string& key, const std::string& text, const std::string& origin) {
  const ParamSpec& s = schema_->at(key);
  const std::string t = trim(text);
  switch (s.type) {
    case ParamType::Real: set_value(key, parse_real(key, t, origin), origin); return;
    case ParamType::Integer: {
      long long v = 0;
      const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
      if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
        throw InputError(origin + ": parameter '" + key + "' expects an integer, got '" + text + "'");
      set_value(key, v, origin);
      return;
    }
    case ParamType::Boolean: {
      std::string l = t;
      std::transform(l.begin(), l.end(), l.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      if (l == "true" || l == "1" || l == "yes" || l == "on") set_value(key, true, origin);
      else if (l == "false" || l == "0" || l == "no" || l == "off") set_value(key, false, origin);
      else throw InputError(origin + ": parameter '" + key + "' expects true or false, got '" + text + "'");
      return;
    }
    case ParamType::Choice:
    case ParamType::Text: set_value(key, t, origin); return;
    case ParamType::Vector3: {
      std::string u = t;
      for (char& c : u) if (c == '[' || c == ']' || c == '(' || c == ')') c = ' ';
      std::vector<double> comp;
      std::stringstream ss(u);
      std::string part;
      while (std::getline(ss, part, ',')) comp.push_back(parse_real(key, part, origin));
      if (comp.size() != 3)
        throw InputError(origin + ": parameter '" + key + "' expects three components x,y,z, got '" + text + "'");
      set_value(key, Vec3{comp[0], comp[1], comp[2]}, origin);
      return;
    }
  }
}

namespace {
void flatten(const toml::table& t, const std::string& prefix, Params& p, const std::string& origin) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (prefix.empty() && key == "preset") continue;  // handled by Params::resolve
    if (const auto* sub = node.as_table()) {
      // A table is a key prefix unless the schema knows the key itself (none do today).
      flatten(*sub, key, p, origin);
      continue;
    }
    const std::string where = origin + " (key '" + key + "')";
    if (const auto* arr = node.as_array()) {
      std::vector<double> c;
      for (const auto& e : *arr) {
        if (auto d = e.value<double>()) c.push_back(*d);
        else throw InputError(where + ": array elements must be numbers");
      }
      if (c.size() != 3) throw InputError(where + ": expected an array of three numbers");
      p.set_value(key, Vec3{c[0], c[1], c[2]}, origin);
    } else if (node.is_integer()) {
      p.set_value(key, static_cast<long long>(*node.value<int64_t>()), origin);
    } else if (node.is_floating_point()) {
      p.set_value(key, *node.value<double>(), origin);
    } else if (node.is_boolean()) {
      p.set_value(key, *node.value<bool>(), origin);
    } else if (node.is_string()) {
      // Strings go through the text parser so that "1e-3" works for a real too.
      p.set_text(key, *node.value<std::string>(), origin);
    } else {
      throw InputError(where + ": unsupported value type");
    }
  }
}
}  // namespace

void Params::load_toml_string(const std::string& text, const std::string& origin) {
  toml::table tbl;
  try {
    tbl = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << origin << " line " << e.source().begin.line << ": " << e.description();
    throw InputError(os.str());
  }
  flatten(tbl, "", *this, origin);
}

void Params::load_toml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read config file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  load_toml_string(ss.str(), path);
}

const ParamValue& Params::get(const std::string& key, ParamType t) const {
  const ParamSpec& s = schema_->at(key);
  if (s.type != t && !(t == ParamType::Text && s.type == ParamType::Choice))
    throw std::logic_error("parameter '" + key + "' is a " + to_string(s.type) + ", read as " + to_string(t));
  return values_.at(key);
}

double Params::real(const std::string& key) const { return std::get<double>(get(key, ParamType::Real)); }
long long Params::integer(const std::string& key) const { return std::get<long long>(get(key, ParamType::Integer)); }
bool Params::boolean(const std::string& key) const { return std::get<bool>(get(key, ParamType::Boolean)); }
const std::string& Params::choice(const std::string& key) const {
  return std::get<std::string>(get(key, ParamType::Choice));
}
const std::string& Params::text(const std::string& key) const { return std::get<std::string>(get(key, ParamType::Text)); }
Vec3 Params::vector3(const std::string& key) const { return std::get<Vec3>(get(key, ParamType::Vector3)); }

std::string Params::value_string(const std::string& key) const { return to_string(values_.at(schema_->at(key).key)); }

namespace {
nlohmann::json value_json(const ParamValue& v) {
  return std::visit(
      [](const auto& x) -> nlohmann::json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, Vec3>) return nlohmann::json::array({x.x, x.y, x.z});
        else return nlohmann::json(x);
      },
      v);
}
}  // namespace

nlohmann::json Params::values_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& s : schema_->specs()) j[s.key] = value_json(values_.at(s.key));
  return j;
}

nlohmann::json Params::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& s : schema_->specs()) {
    nlohmann::json e{{"value", value_json(values_.at(s.key))}, {"unit", s.unit}, {"type", to_string(s.type)},
                     {"doc", s.doc}};
    if (s.type == ParamType::Real || s.type == ParamType::Integer || s.type == ParamType::Vector3) {
      e["min"] = std::isfinite(s.min) ? nlohmann::json(s.min) : nlohmann::json(nullptr);
      e["max"] = std::isfinite(s.max) ? nlohmann::json(s.max) : nlohmann::json(nullptr);
    }
    if (s.type == ParamType::Choice) e["choices"] = s.choices;
    if (!s.source.empty()) e["source"] = s.source;
    j[s.key] = e;
  }
  return j;
}

}  // namespace magpile
