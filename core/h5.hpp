// The HDF5 layer every magpile output goes through (schema: docs/hdf5-schema.md).
//
//  * H5Writer builds the file in memory (HDF5's core driver, no backing store) and commit() writes
//    it to "<path>.tmp-<pid>", flushes it to the disk and renames it onto <path>
//    (core/output_file.hpp): a crash never leaves a half-written file under the final name, and a
//    full disk or a file-size limit is a RunError naming the path and the reason, with no temporary
//    left. HDF5 itself never writes to the disk, so a failing disk cannot leave its library state
//    half-flushed (with the sec2 driver, H5Fclose after ENOSPC crashed). A writer destroyed without
//    commit() discards the file; its destructor never throws.
//  * Every file carries root attributes schema_version, magpile_version, kind, created_utc, and
//    the full resolved parameter set: one attribute per key on /parameters, its unit on
//    /parameters/units, and the whole set as JSON text in /parameters@json.
//  * Every dataset has a `units` attribute (and a `description`).
//  * Every HDF5 C return code is checked by one helper, which throws naming the call; HDF5's own
//    error stack is silenced, since magpile's messages say what failed.
//  * H5Reader: a missing file, a non-HDF5 file or one whose structure cannot be read (truncated, or
//    corrupt in the middle) is an InputError saying so; "has no dataset" only when the file is sound
//    and the dataset is absent.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace magpile {

class Params;

inline constexpr int kHdf5SchemaVersion = 1;

class H5Writer {
 public:
  // kind names the producer, e.g. "dem.run", "lattice", "continuum.column".
  H5Writer(std::string path, std::string kind, const Params* params);
  ~H5Writer();
  H5Writer(const H5Writer&) = delete;
  H5Writer& operator=(const H5Writer&) = delete;

  void group(const std::string& path);  // creates intermediate groups
  void dataset(const std::string& path, const std::vector<double>& data, const std::vector<std::size_t>& dims,
               const std::string& units, const std::string& description);
  void dataset(const std::string& path, const std::vector<double>& data, const std::string& units,
               const std::string& description) {
    dataset(path, data, {data.size()}, units, description);
  }
  void dataset_int(const std::string& path, const std::vector<std::int64_t>& data,
                   const std::vector<std::size_t>& dims, const std::string& units, const std::string& description);
  void dataset_strings(const std::string& path, const std::vector<std::string>& data, const std::string& description);
  void attr(const std::string& object, const std::string& name, double v);
  void attr(const std::string& object, const std::string& name, std::int64_t v);
  void attr(const std::string& object, const std::string& name, const std::string& v);
  void attr(const std::string& object, const std::string& name, const char* v) { attr(object, name, std::string(v)); }
  void commit();  // close and rename onto the final path
  const std::string& path() const { return path_; }

 private:
  void write_header(const std::string& kind, const Params* params);  // provenance and parameters

  std::string path_;
  std::int64_t file_ = -1;
  bool committed_ = false;
};

class H5Reader {
 public:
  explicit H5Reader(const std::string& path);  // InputError if missing, unreadable or truncated
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  bool exists(const std::string& path) const;
  std::vector<double> doubles(const std::string& path, std::vector<std::size_t>* dims = nullptr) const;
  std::vector<std::int64_t> ints(const std::string& path, std::vector<std::size_t>* dims = nullptr) const;
  std::vector<std::string> strings(const std::string& path) const;  // a dataset written by dataset_strings
  std::string attr_string(const std::string& object, const std::string& name) const;
  double attr_double(const std::string& object, const std::string& name) const;  // InputError for a vector attribute
  std::vector<double> attr_doubles(const std::string& object, const std::string& name) const;  // any length
  std::int64_t attr_int(const std::string& object, const std::string& name) const;
  bool has_attr(const std::string& object, const std::string& name) const;
  bool attr_is_string(const std::string& object, const std::string& name) const;
  nlohmann::json parameters_json() const;  // /parameters@json parsed
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::int64_t file_ = -1;
};

}  // namespace magpile
