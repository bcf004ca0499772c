#include "core/h5.hpp"
#include "core/provenance.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <mutex>

#include <hdf5.h>
#include <nlohmann/json.hpp>

#include "core/errors.hpp"
#include "core/output_file.hpp"
#include "core/params.hpp"

namespace magpile {

namespace {

// The one helper through which every HDF5 return code of the writer passes.
template <class T>
T h5check(T ret, const std::string& what) {
  if (ret < 0) throw RunError("HDF5 call failed: " + what);
  return ret;
}

// HDF5 prints its own error stack unless told not to; magpile's errors say what failed.
void silence_hdf5_errors() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

// An HDF5 identifier that is closed when it goes out of scope (quietly: on the way out of an
// exception, whose message matters more); close() ends normal use and checks the result.
class Id {
 public:
  using Closer = herr_t (*)(hid_t);
  Id(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Id() {
    if (id_ >= 0) closer_(id_);
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  operator hid_t() const { return id_; }
  void close(const std::string& what) {
    const herr_t rc = closer_(id_);
    id_ = -1;
    h5check(rc, "close " + what);
  }

 private:
  hid_t id_;
  Closer closer_;
};

// The in-memory file grows in steps of this many bytes.
constexpr std::size_t kCoreIncrement = std::size_t(1) << 20;

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

void ensure_parents(hid_t file, const std::string& path) {
  std::size_t pos = 1;
  while ((pos = path.find('/', pos)) != std::string::npos) {
    const std::string g = path.substr(0, pos);
    if (h5check(H5Lexists(file, g.c_str(), H5P_DEFAULT), "look up " + g) == 0) {
      Id id(h5check(H5Gcreate2(file, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + g), H5Gclose);
      id.close("group " + g);
    }
    ++pos;
  }
}

void delete_attr_if_there(hid_t obj, const std::string& name) {
  if (h5check(H5Aexists(obj, name.c_str()), "look up attr " + name) > 0)
    h5check(H5Adelete(obj, name.c_str()), "delete attr " + name);
}

void write_string_attr(hid_t obj, const std::string& name, const std::string& v) {
  Id type(h5check(H5Tcopy(H5T_C_S1), "H5Tcopy"), H5Tclose);
  h5check(H5Tset_size(type, v.empty() ? 1 : v.size()), "H5Tset_size");
  h5check(H5Tset_cset(type, H5T_CSET_UTF8), "H5Tset_cset");
  Id space(h5check(H5Screate(H5S_SCALAR), "H5Screate"), H5Sclose);
  delete_attr_if_there(obj, name);
  Id a(h5check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "attr " + name), H5Aclose);
  h5check(H5Awrite(a, type, v.empty() ? "" : v.c_str()), "write attr " + name);
  a.close("attr " + name);
  space.close("dataspace of attr " + name);
  type.close("type of attr " + name);
}

template <class T>
void write_num_attr(hid_t obj, const std::string& name, const T* v, hsize_t n, hid_t memtype) {
  Id space(n == 1 ? h5check(H5Screate(H5S_SCALAR), "H5Screate") : h5check(H5Screate_simple(1, &n, nullptr), "H5Screate_simple"),
           H5Sclose);
  delete_attr_if_there(obj, name);
  Id a(h5check(H5Acreate2(obj, name.c_str(), memtype, space, H5P_DEFAULT, H5P_DEFAULT), "attr " + name), H5Aclose);
  h5check(H5Awrite(a, memtype, v), "write attr " + name);
  a.close("attr " + name);
  space.close("dataspace of attr " + name);
}

// A dataset of `filetype` under `path` (parents created), its data written from `data` as `memtype`,
// with its units and description.
void write_dataset(hid_t f, const std::string& path, hid_t filetype, hid_t memtype, const void* data,
                   const std::vector<std::size_t>& dims, const std::string& units, const std::string& description) {
  ensure_parents(f, path);
  std::vector<hsize_t> d(dims.begin(), dims.end());
  hsize_t n = 1;
  for (auto x : d) n *= x;
  Id space(h5check(H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr), "dataspace " + path), H5Sclose);
  Id ds(h5check(H5Dcreate2(f, path.c_str(), filetype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create " + path), H5Dclose);
  if (n) h5check(H5Dwrite(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + path);
  write_string_attr(ds, "units", units);
  write_string_attr(ds, "description", description);
  ds.close(path);
  space.close("dataspace " + path);
}

}  // namespace

// ------------------------------------------------------------------ writer

H5Writer::H5Writer(std::string path, std::string kind, const Params* params) : path_(std::move(path)) {
  silence_hdf5_errors();
  const auto parent = std::filesystem::path(path_).parent_path();
  std::error_code ec;
  if (!parent.empty() && !std::filesystem::is_directory(parent, ec))
    throw InputError("output directory '" + parent.string() + "' does not exist (for '" + path_ + "')");
  Id fapl(h5check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"), H5Pclose);
  h5check(H5Pset_fapl_core(fapl, kCoreIncrement, 0), "H5Pset_fapl_core");
  // The in-memory file is named after the temporary commit() writes, a name no reader opens.
  const std::string memory_name = path_ + ".tmp-" + std::to_string(::getpid());
  file_ = h5check(H5Fcreate(memory_name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "create " + path_ + " in memory");
  try {
    fapl.close("file access list");
    write_header(kind, params);
  } catch (...) {
    H5Fclose(static_cast<hid_t>(file_));  // a constructor that throws has no destructor to do it
    throw;
  }
}

void H5Writer::write_header(const std::string& kind, const Params* params) {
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
  attr("/", "simd_target", prov.simd_target);
  attr("/", "command_line", prov.command_line);
  attr("/", "cpu_model", prov.cpu_model);
  if (params) {
    group("/parameters/units");
    const hid_t f = static_cast<hid_t>(file_);
    Id g(h5check(H5Oopen(f, "/parameters", H5P_DEFAULT), "open /parameters"), H5Oclose);
    Id u(h5check(H5Oopen(f, "/parameters/units", H5P_DEFAULT), "open /parameters/units"), H5Oclose);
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
    u.close("/parameters/units");
    g.close("/parameters");
  }
}

H5Writer::~H5Writer() {
  // The file lives in memory until commit(): closing it discards it and cannot touch the disk.
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
}

void H5Writer::group(const std::string& path) {
  ensure_parents(static_cast<hid_t>(file_), path + "/");
}

void H5Writer::dataset(const std::string& path, const std::vector<double>& data, const std::vector<std::size_t>& dims,
                       const std::string& units, const std::string& description) {
  std::size_t n = 1;
  for (auto x : dims) n *= x;
  if (n != data.size()) throw std::logic_error("dataset " + path + ": dims do not match data size");
  write_dataset(static_cast<hid_t>(file_), path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data.data(), dims, units, description);
}

void H5Writer::dataset_int(const std::string& path, const std::vector<std::int64_t>& data,
                           const std::vector<std::size_t>& dims, const std::string& units, const std::string& description) {
  std::size_t n = 1;
  for (auto x : dims) n *= x;
  if (n != data.size()) throw std::logic_error("dataset " + path + ": dims do not match data size");
  write_dataset(static_cast<hid_t>(file_), path, H5T_STD_I64LE, H5T_NATIVE_INT64, data.data(), dims, units, description);
}

void H5Writer::dataset_strings(const std::string& path, const std::vector<std::string>& data, const std::string& description) {
  Id type(h5check(H5Tcopy(H5T_C_S1), "H5Tcopy"), H5Tclose);
  h5check(H5Tset_size(type, H5T_VARIABLE), "H5Tset_size");
  h5check(H5Tset_cset(type, H5T_CSET_UTF8), "H5Tset_cset");
  std::vector<const char*> ptrs;
  for (const auto& s : data) ptrs.push_back(s.c_str());
  write_dataset(static_cast<hid_t>(file_), path, type, type, ptrs.data(), {data.size()}, "", description);
  type.close("string type of " + path);
}

void H5Writer::attr(const std::string& object, const std::string& name, double v) {
  Id o(h5check(H5Oopen(static_cast<hid_t>(file_), object.c_str(), H5P_DEFAULT), "open object " + object), H5Oclose);
  write_num_attr(o, name, &v, 1, H5T_NATIVE_DOUBLE);
  o.close(object);
}
void H5Writer::attr(const std::string& object, const std::string& name, std::int64_t v) {
  Id o(h5check(H5Oopen(static_cast<hid_t>(file_), object.c_str(), H5P_DEFAULT), "open object " + object), H5Oclose);
  write_num_attr(o, name, &v, 1, H5T_NATIVE_INT64);
  o.close(object);
}
void H5Writer::attr(const std::string& object, const std::string& name, const std::string& v) {
  Id o(h5check(H5Oopen(static_cast<hid_t>(file_), object.c_str(), H5P_DEFAULT), "open object " + object), H5Oclose);
  write_string_attr(o, name, v);
  o.close(object);
}

void H5Writer::commit() {
  if (committed_) return;
  const hid_t f = static_cast<hid_t>(file_);
  h5check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush " + path_);
  const ssize_t size = h5check(H5Fget_file_image(f, nullptr, 0), "size of " + path_);
  std::string image(static_cast<std::size_t>(size), '\0');
  h5check(H5Fget_file_image(f, image.data(), static_cast<std::size_t>(size)), "image of " + path_);
  file_ = -1;
  h5check(H5Fclose(f), "close " + path_);
  write_file_atomically(path_, image);
  committed_ = true;
}

// ------------------------------------------------------------------ reader

namespace {
[[noreturn]] void corrupt(const std::string& file, const std::string& what) {
  throw InputError("file '" + file + "' is corrupt or truncated: " + what);
}
// The reader's check: a failing call on a file that opened is a fault of the file.
template <class T>
T rcheck(T ret, const std::string& file, const std::string& what) {
  if (ret < 0) corrupt(file, what);
  return ret;
}
}  // namespace

H5Reader::H5Reader(const std::string& path) : path_(path) {
  silence_hdf5_errors();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError("file '" + path + "' does not exist");
  if (S_ISDIR(st.st_mode)) throw InputError("'" + path + "' is a folder, not an HDF5 file");
  if (::access(path.c_str(), R_OK) != 0) throw InputError("file '" + path + "' cannot be read: " + errno_text(errno));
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
    if (rcheck(H5Lexists(f, part.c_str(), H5P_DEFAULT), path_, "cannot look up '" + part + "'") == 0) return false;
    if (next == std::string::npos) return true;
    // Only a group has members: "/a/b" with /a a dataset does not exist.
    Id o(rcheck(H5Oopen(f, part.c_str(), H5P_DEFAULT), path_, "cannot open '" + part + "'"), H5Oclose);
    if (H5Iget_type(o) != H5I_GROUP) return false;
    pos = next + 1;
  }
}

namespace {
template <class T>
std::vector<T> read_all(const H5Reader& r, hid_t f, const std::string& path, hid_t memtype, std::vector<std::size_t>* dims) {
  const std::string& file = r.path();
  if (!r.exists(path)) throw InputError("file '" + file + "' has no dataset '" + path + "'");
  Id ds(rcheck(H5Dopen2(f, path.c_str(), H5P_DEFAULT), file, "cannot open dataset '" + path + "'"), H5Dclose);
  Id space(rcheck(H5Dget_space(ds), file, "no dataspace for '" + path + "'"), H5Sclose);
  const int rank = rcheck(H5Sget_simple_extent_ndims(space), file, "no rank for '" + path + "'");
  std::vector<hsize_t> d(static_cast<std::size_t>(rank));
  rcheck(H5Sget_simple_extent_dims(space, d.data(), nullptr), file, "no dimensions for '" + path + "'");
  std::size_t n = 1;
  for (auto x : d) n *= x;
  std::vector<T> out(n);
  if (n) rcheck(H5Dread(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), file, "cannot read dataset '" + path + "'");
  if (dims) dims->assign(d.begin(), d.end());
  return out;
}
}  // namespace

std::vector<double> H5Reader::doubles(const std::string& path, std::vector<std::size_t>* dims) const {
  return read_all<double>(*this, static_cast<hid_t>(file_), path, H5T_NATIVE_DOUBLE, dims);
}
std::vector<std::int64_t> H5Reader::ints(const std::string& path, std::vector<std::size_t>* dims) const {
  return read_all<std::int64_t>(*this, static_cast<hid_t>(file_), path, H5T_NATIVE_INT64, dims);
}

std::vector<std::string> H5Reader::strings(const std::string& path) const {
  if (!exists(path)) throw InputError("file '" + path_ + "' has no dataset '" + path + "'");
  Id ds(rcheck(H5Dopen2(static_cast<hid_t>(file_), path.c_str(), H5P_DEFAULT), path_, "cannot open dataset '" + path + "'"), H5Dclose);
  Id space(rcheck(H5Dget_space(ds), path_, "no dataspace for '" + path + "'"), H5Sclose);
  const hssize_t n = rcheck(H5Sget_simple_extent_npoints(space), path_, "no size for '" + path + "'");
  // Variable-length strings, as dataset_strings writes them; the library allocates each, H5Dvlen_reclaim frees them.
  Id type(rcheck(H5Tcopy(H5T_C_S1), path_, "H5Tcopy"), H5Tclose);
  rcheck(H5Tset_size(type, H5T_VARIABLE), path_, "H5Tset_size");
  {  // the file's character set (UTF-8 from dataset_strings): HDF5 converts no strings between sets
    Id ftype(rcheck(H5Dget_type(ds), path_, "no type for '" + path + "'"), H5Tclose);
    rcheck(H5Tset_cset(type, H5Tget_cset(ftype)), path_, "H5Tset_cset");
  }
  std::vector<char*> ptrs(static_cast<std::size_t>(n), nullptr);
  if (n) rcheck(H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), path_, "cannot read '" + path + "' as strings");
  std::vector<std::string> out;
  for (const char* p : ptrs) out.emplace_back(p ? p : "");
  if (n) H5Dvlen_reclaim(type, space, H5P_DEFAULT, ptrs.data());
  return out;
}

bool H5Reader::has_attr(const std::string& object, const std::string& name) const {
  if (object != "/" && !exists(object)) return false;
  Id o(rcheck(H5Oopen(static_cast<hid_t>(file_), object.c_str(), H5P_DEFAULT), path_, "cannot open '" + object + "'"), H5Oclose);
  return rcheck(H5Aexists(o, name.c_str()), path_, "cannot look up attribute '" + name + "' of " + object) > 0;
}

namespace {
// The attribute object@name, opened for reading (the object's id is kept in *obj so both stay open).
hid_t open_attr(const H5Reader& r, hid_t file, const std::string& object, const std::string& name, std::unique_ptr<Id>* obj) {
  if (!r.has_attr(object, name)) throw InputError("file '" + r.path() + "': " + object + " has no attribute '" + name + "'");
  *obj = std::make_unique<Id>(rcheck(H5Oopen(file, object.c_str(), H5P_DEFAULT), r.path(), "cannot open '" + object + "'"), H5Oclose);
  return rcheck(H5Aopen(**obj, name.c_str(), H5P_DEFAULT), r.path(), "cannot open attribute '" + name + "' of " + object);
}
}  // namespace

bool H5Reader::attr_is_string(const std::string& object, const std::string& name) const {
  std::unique_ptr<Id> o;
  Id a(open_attr(*this, static_cast<hid_t>(file_), object, name, &o), H5Aclose);
  Id type(rcheck(H5Aget_type(a), path_, "no type for attribute '" + name + "'"), H5Tclose);
  return H5Tget_class(type) == H5T_STRING;
}

std::string H5Reader::attr_string(const std::string& object, const std::string& name) const {
  std::unique_ptr<Id> o;
  Id a(open_attr(*this, static_cast<hid_t>(file_), object, name, &o), H5Aclose);
  Id type(rcheck(H5Aget_type(a), path_, "no type for attribute '" + name + "'"), H5Tclose);
  if (H5Tget_class(type) != H5T_STRING) throw InputError("file '" + path_ + "': attribute " + object + "@" + name + " is not text");
  const std::string what = "cannot read attribute '" + name + "' of " + object;
  if (rcheck(H5Tis_variable_str(type), path_, what) > 0) {
    Id mt(rcheck(H5Tcopy(H5T_C_S1), path_, what), H5Tclose);
    rcheck(H5Tset_size(mt, H5T_VARIABLE), path_, what);
    char* s = nullptr;
    rcheck(H5Aread(a, mt, &s), path_, what);
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  const std::size_t n = H5Tget_size(type);
  if (n == 0) corrupt(path_, what);
  std::string buf(n, '\0');
  rcheck(H5Aread(a, type, buf.data()), path_, what);
  return buf.c_str();
}

namespace {
// The number of values an open attribute holds.
hssize_t attr_points(const std::string& path, hid_t attr, const std::string& name) {
  Id space(rcheck(H5Aget_space(attr), path, "no dataspace for attribute '" + name + "'"), H5Sclose);
  return rcheck(H5Sget_simple_extent_npoints(space), path, "no size for attribute '" + name + "'");
}

template <class T>
T read_scalar_attr(const H5Reader& r, hid_t file, const std::string& object, const std::string& name, hid_t memtype) {
  std::unique_ptr<Id> o;
  Id a(open_attr(r, file, object, name, &o), H5Aclose);
  // A vector attribute (magnet.field_direction) read into one number would overrun it.
  const hssize_t n = attr_points(r.path(), a, name);
  if (n != 1)
    throw InputError("file '" + r.path() + "': attribute '" + name + "' of " + object + " holds " + std::to_string(n) + " values, not one");
  T v{};
  rcheck(H5Aread(a, memtype, &v), r.path(), "cannot read attribute '" + name + "' of " + object + " as a number");
  return v;
}
}  // namespace

std::vector<double> H5Reader::attr_doubles(const std::string& object, const std::string& name) const {
  std::unique_ptr<Id> o;
  Id a(open_attr(*this, static_cast<hid_t>(file_), object, name, &o), H5Aclose);
  const hssize_t n = attr_points(path_, a, name);
  std::vector<double> v(static_cast<std::size_t>(n));
  if (n) rcheck(H5Aread(a, H5T_NATIVE_DOUBLE, v.data()), path_, "cannot read attribute '" + name + "' of " + object + " as numbers");
  return v;
}

double H5Reader::attr_double(const std::string& object, const std::string& name) const {
  return read_scalar_attr<double>(*this, static_cast<hid_t>(file_), object, name, H5T_NATIVE_DOUBLE);
}

std::int64_t H5Reader::attr_int(const std::string& object, const std::string& name) const {
  return read_scalar_attr<std::int64_t>(*this, static_cast<hid_t>(file_), object, name, H5T_NATIVE_INT64);
}

nlohmann::json H5Reader::parameters_json() const {
  const std::string text = attr_string("/parameters", "json");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    corrupt(path_, "/parameters@json is not JSON");
  }
}

}  // namespace magpile
