#include "app/install_paths.hpp"

#include <system_error>

namespace magpile::app {

namespace fs = std::filesystem;

fs::path studies_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = (exe.parent_path() / MAGPILE_STUDIES_FROM_BIN).lexically_normal();
    if (fs::is_directory(installed, ec)) return installed;
  }
  return MAGPILE_STUDIES_DIR;
}

std::string resolve_study_file(const std::string& file) {
  std::error_code ec;
  const fs::path p(file);
  if (fs::exists(p, ec) || p.is_absolute()) return file;
  const fs::path parent = p.parent_path();
  if (!parent.empty() && parent != "studies") return file;
  const fs::path found = studies_dir() / p.filename();
  return fs::is_regular_file(found, ec) ? found.string() : file;
}

}  // namespace magpile::app
