#include "core/h5.hpp"
#include "core/provenance.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include <hdf5.h>
#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "core/params.hpp"

namespace magpile {

namespace {

// The one helper through which every HDF5 return code passes.
template <class T>
T h5check(T ret, const std::string& what) {
  if (ret < 0) throw RunError("HDF5 call failed: " + what);
  return ret;
}

struct Silence {  // HDF5 prints its own error stack unless told not to; our errors say enough.
  Silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const Silence silence_once;

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

hid_t open_object(hid_t file, const std::string& path) {
  return h5check(H5Oopen(file, path.c_str(), H5P_DEFAULT), "open object " + path);
}

void ensure_parents(hid_t file, const std::string& path) {
  std::size_t pos = 1;
  while ((pos = path.find('/', pos)) != std::string::npos) {
    const std::string g = path.substr(0, pos);
    if (H5Lexists(file, g.c_str(), H5P_DEFAULT) <= 0) {
      const hid_t id = h5check(H5Gcreate2(file, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + g);
      H5Gclose(id);
    }
    ++pos;
  }
}

void write_string_attr(hid_t obj, const std::string& name, const std::string& v) {
  const hid_t type = h5check(H5Tcopy(H5T_C_S1), "H5Tcopy");
  h5check(H5Tset_size(type, v.empty() ? 1 : v.size()), "H5Tset_size");
  h5check(H5Tset_cset(type, H5T_CSET_UTF8), "H5Tset_cset");
  const hid_t space = h5check(H5Screate(H5S_SCALAR), "H5Screate");
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  const hid_t a = h5check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "attr " + name);
  h5check(H5Awrite(a, type, v.empty() ? "" : v.c_str()), "write attr " + name);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

template <class T>
void write_num_attr(hid_t obj, const std::string& name, const T* v, hsize_t n, hid_t memtype) {
  const hid_t space = n == 1 ? h5check(H5Screate(H5S_SCALAR), "H5Screate") : h5check(H5Screate_simple(1, &n, nullptr), "H5Screate_simple");
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  const hid_t a = h5check(H5Acreate2(obj, name.c_str(), memtype, space, H5P_DEFAULT, H5P_DEFAULT), "attr " + name);
  h5check(H5Awrite(a, memtype, v), "write attr " + name);
  H5Aclose(a);
  H5Sclose(space);
}

}  // namespace

// ------------------------------------------------------------------ writer

H5Writer::H5Writer(std::string path, std::string kind, const Params* params) : path_(std::move(path)) {
  const auto parent = std::filesystem::path(path_).parent_path();
  if (!parent.empty() && !std::filesystem::exists(parent))
    throw InputError("output directory '" + parent.string() + "' does not exist (for '" + path_ + "')");
  tmp_ = path_ + ".tmp-" + std::to_string(::getpid());
  file_ = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw InputError("cannot create output file '" + tmp_ + "'");
  const std::int64_t sv = kHdf5SchemaVersion;
  attr("/", "schema_version", sv);
  attr("/", "magpile_version", MAGPILE_VERSION);
  attr("/", "kind", kind);
  attr("/", "created_utc", utc_now());
  const Provenance& prov = provenance();
  attr("/", "git_commit", prov.git_commit);
  attr("/", "git_dirty", std::int64_t(prov.git_dirty));
  attr("/", "build_type", prov.build_type);
  attr("/", "build_flags", prov.build_flags);
  attr("/", "compiler", prov.compiler);
  attr("/", "vector_isa", prov.vector_isa);
  attr("/", "command_line", prov.command_line);
  attr("/", "cpu_model", prov.cpu_model);
  if (params) {
    group("/parameters/units");
    const hid_t g = open_object(static_cast<hid_t>(file_), "/parameters");
    const hid_t u = open_object(static_cast<hid_t>(file_), "/parameters/units");
    for (const auto& s : params->schema().specs()) {
      switch (s.type) {
        case ParamType::Real: { const double v = params->real(s.key); write_num_attr(g, s.key, &v, 1, H5T_NATIVE_DOUBLE); break; }
        case ParamType::Integer: { const long long v = params->integer(s.key); write_num_attr(g, s.key, &v, 1, H5T_NATIVE_LLONG); break; }
        case ParamType::Boolean: { const long long v = params->boolean(s.key) ? 1 : 0; write_num_attr(g, s.key, &v, 1, H5T_NATIVE_LLONG); break; }
        case ParamType::Vector3: { const Vec3 w = params->vector3(s.key); const double v[3] = {w.x, w.y, w.z}; write_num_attr(g, s.key, v, 3, H5T_NATIVE_DOUBLE); break; }
        case ParamType::Choice:
        case ParamType::Text: write_string_attr(g, s.key, params->value_string(s.key)); break;
      }
      write_string_attr(u, s.key, s.unit.empty() ? "" : s.unit);
    }
    write_string_attr(g, "preset", params->preset_name());
    write_string_attr(g, "json", params->to_json().dump());
    H5Oclose(u);
    H5Oclose(g);
  }
}

H5Writer::~H5Writer() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
  if (!committed_) std::remove(tmp_.c_str());
}

void H5Writer::group(const std::string& path) {
  ensure_parents(static_cast<hid_t>(file_), path + "/");
}

void H5Writer::dataset(const std::string& path, const std::vector<double>& data, const std::vector<std::size_t>& dims,
                       const std::string& units, const std::string& description) {
  const hid_t f = static_cast<hid_t>(file_);
  ensure_parents(f, path);
  std::vector<hsize_t> d(dims.begin(), dims.end());
  std::size_t n = 1;
  for (auto x : dims) n *= x;
  if (n != data.size()) throw std::logic_error("dataset " + path + ": dims do not match data size");
  const hid_t space = h5check(H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr), "dataspace " + path);
  const hid_t ds = h5check(H5Dcreate2(f, path.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create " + path);
  if (n) h5check(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write " + path);
  write_string_attr(ds, "units", units);
  write_string_attr(ds, "description", description);
  H5Dclose(ds);
  H5Sclose(space);
}

void H5Writer::dataset_int(const std::string& path, const std::vector<std::int64_t>& data,
                           const std::vector<std::size_t>& dims, const std::string& units, const std::string& description) {
  const hid_t f = static_cast<hid_t>(file_);
  ensure_parents(f, path);
  std::vector<hsize_t> d(dims.begin(), dims.end());
  const hid_t space = h5check(H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr), "dataspace " + path);
  const hid_t ds = h5check(H5Dcreate2(f, path.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create " + path);
  if (!data.empty()) h5check(H5Dwrite(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), "write " + path);
  write_string_attr(ds, "units", units);
  write_string_attr(ds, "description", description);
  H5Dclose(ds);
  H5Sclose(space);
}

void H5Writer::dataset_strings(const std::string& path, const std::vector<std::string>& data, const std::string& description) {
  const hid_t f = static_cast<hid_t>(file_);
  ensure_parents(f, path);
  const hid_t type = h5check(H5Tcopy(H5T_C_S1), "H5Tcopy");
  h5check(H5Tset_size(type, H5T_VARIABLE), "H5Tset_size");
  h5check(H5Tset_cset(type, H5T_CSET_UTF8), "H5Tset_cset");
  const hsize_t n = data.size();
  const hid_t space = h5check(H5Screate_simple(1, &n, nullptr), "dataspace " + path);
  const hid_t ds = h5check(H5Dcreate2(f, path.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create " + path);
  std::vector<const char*> ptrs;
  for (const auto& s : data) ptrs.push_back(s.c_str());
  if (n) h5check(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), "write " + path);
  write_string_attr(ds, "units", "");
  write_string_attr(ds, "description", description);
  H5Dclose(ds);
  H5Sclose(space);
  H5Tclose(type);
}

void H5Writer::attr(const std::string& object, const std::string& name, double v) {
  const hid_t o = open_object(static_cast<hid_t>(file_), object);
  write_num_attr(o, name, &v, 1, H5T_NATIVE_DOUBLE);
  H5Oclose(o);
}
void H5Writer::attr(const std::string& object, const std::string& name, std::int64_t v) {
  const hid_t o = open_object(static_cast<hid_t>(file_), object);
  write_num_attr(o, name, &v, 1, H5T_NATIVE_INT64);
  H5Oclose(o);
}
void H5Writer::attr(const std::string& object, const std::string& name, const std::string& v) {
  const hid_t o = open_object(static_cast<hid_t>(file_), object);
  write_string_attr(o, name, v);
  H5Oclose(o);
}

void H5Writer::commit() {
  if (committed_) return;
  h5check(H5Fclose(static_cast<hid_t>(file_)), "close " + tmp_);
  file_ = -1;
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) throw RunError("cannot rename '" + tmp_ + "' to '" + path_ + "': " + ec.message());
  committed_ = true;
}

// ------------------------------------------------------------------ reader

H5Reader::H5Reader(const std::string& path) : path_(path) {
  if (!std::filesystem::exists(path)) throw InputError("file '" + path + "' does not exist");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError("file '" + path + "' is not a readable HDF5 file (truncated?)");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) throw InputError("cannot open HDF5 file '" + path + "' (truncated or corrupt?)");
}

H5Reader::~H5Reader() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
}

bool H5Reader::exists(const std::string& path) const {
  const hid_t f = static_cast<hid_t>(file_);
  std::size_t pos = 1;
  for (;;) {
    const auto next = path.find('/', pos);
    const std::string part = path.substr(0, next);
    if (H5Lexists(f, part.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

namespace {
template <class T>
std::vector<T> read_all(hid_t f, const std::string& file, const std::string& path, hid_t memtype,
                        std::vector<std::size_t>* dims) {
  const hid_t ds = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  if (ds < 0) throw InputError("file '" + file + "' has no dataset '" + path + "'");
  const hid_t space = h5check(H5Dget_space(ds), "space " + path);
  const int rank = h5check(H5Sget_simple_extent_ndims(space), "rank " + path);
  std::vector<hsize_t> d(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, d.data(), nullptr);
  std::size_t n = 1;
  for (auto x : d) n *= x;
  std::vector<T> out(n);
  if (n && H5Dread(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    H5Sclose(space);
    H5Dclose(ds);
    throw InputError("file '" + file + "': cannot read dataset '" + path + "' (truncated?)");
  }
  if (dims) dims->assign(d.begin(), d.end());
  H5Sclose(space);
  H5Dclose(ds);
  return out;
}
}  // namespace

std::vector<double> H5Reader::doubles(const std::string& path, std::vector<std::size_t>* dims) const {
  return read_all<double>(static_cast<hid_t>(file_), path_, path, H5T_NATIVE_DOUBLE, dims);
}
std::vector<std::int64_t> H5Reader::ints(const std::string& path, std::vector<std::size_t>* dims) const {
  return read_all<std::int64_t>(static_cast<hid_t>(file_), path_, path, H5T_NATIVE_INT64, dims);
}

bool H5Reader::has_attr(const std::string& object, const std::string& name) const {
  if (!exists(object) && object != "/") return false;
  const hid_t o = H5Oopen(static_cast<hid_t>(file_), object.c_str(), H5P_DEFAULT);
  if (o < 0) return false;
  const bool r = H5Aexists(o, name.c_str()) > 0;
  H5Oclose(o);
  return r;
}

namespace {
// Opens object/name for reading (the object id is returned in *obj; the caller closes both).
hid_t open_attr(hid_t file, const std::string& path, const std::string& object, const std::string& name, hid_t* obj) {
  *obj = open_object(file, object);
  const hid_t a = H5Aopen(*obj, name.c_str(), H5P_DEFAULT);
  if (a < 0) {
    H5Oclose(*obj);
    throw InputError("file '" + path + "': " + object + " has no attribute '" + name + "'");
  }
  return a;
}
}  // namespace

bool H5Reader::attr_is_string(const std::string& object, const std::string& name) const {
  hid_t o = -1;
  const hid_t a = open_attr(static_cast<hid_t>(file_), path_, object, name, &o);
  const hid_t type = H5Aget_type(a);
  const bool is_str = H5Tget_class(type) == H5T_STRING;
  H5Tclose(type);
  H5Aclose(a);
  H5Oclose(o);
  return is_str;
}

std::string H5Reader::attr_string(const std::string& object, const std::string& name) const {
  hid_t o = -1;
  const hid_t a = open_attr(static_cast<hid_t>(file_), path_, object, name, &o);
  const hid_t type = H5Aget_type(a);
  std::string out;
  if (H5Tis_variable_str(type) > 0) {
    char* s = nullptr;
    const hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, H5T_VARIABLE);
    h5check(H5Aread(a, mt, &s), "read attr " + name);
    out = s ? s : "";
    H5free_memory(s);
    H5Tclose(mt);
  } else {
    const std::size_t n = H5Tget_size(type);
    std::string buf(n, '\0');
    h5check(H5Aread(a, type, buf.data()), "read attr " + name);
    out = buf.c_str();
  }
  H5Tclose(type);
  H5Aclose(a);
  H5Oclose(o);
  return out;
}

namespace {
template <class T>
T read_scalar_attr(hid_t file, const std::string& path, const std::string& object, const std::string& name, hid_t memtype) {
  hid_t o = -1;
  const hid_t a = open_attr(file, path, object, name, &o);
  T v{};
  const herr_t rc = H5Aread(a, memtype, &v);
  H5Aclose(a);
  H5Oclose(o);
  h5check(rc, "read attr " + name);
  return v;
}
}  // namespace

double H5Reader::attr_double(const std::string& object, const std::string& name) const {
  return read_scalar_attr<double>(static_cast<hid_t>(file_), path_, object, name, H5T_NATIVE_DOUBLE);
}

std::int64_t H5Reader::attr_int(const std::string& object, const std::string& name) const {
  return read_scalar_attr<std::int64_t>(static_cast<hid_t>(file_), path_, object, name, H5T_NATIVE_INT64);
}

nlohmann::json H5Reader::parameters_json() const {
  return nlohmann::json::parse(attr_string("/parameters", "json"));
}

}  // namespace magpile
