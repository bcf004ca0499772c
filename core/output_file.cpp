#include "core/output_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "core/errors.hpp"

namespace magpile {
namespace {

namespace fs = std::filesystem;

std::string temporary_of(const std::string& path) { return path + ".tmp-" + std::to_string(::getpid()); }

std::string folder_of(const std::string& path) {
  const auto parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// The bytes the test hook (MAGPILE_TEST_DISK_FULL_AFTER) lets one file take; negative: no limit.
long long disk_full_after() {
  const char* v = std::getenv("MAGPILE_TEST_DISK_FULL_AFTER");
  return v && *v ? std::atoll(v) : -1LL;
}

// write(2) of the whole buffer, retrying after signals; 0 or the errno of the failure, with *done the bytes written.
int write_all(int fd, const char* data, std::size_t size, std::size_t* done) {
  *done = 0;
  long long budget = disk_full_after();
  while (*done < size) {
    std::size_t chunk = std::min<std::size_t>(size - *done, std::size_t(1) << 20);
    if (budget >= 0) {
      if (budget == 0) return ENOSPC;
      chunk = std::min<std::size_t>(chunk, static_cast<std::size_t>(budget));
    }
    const ssize_t n = ::write(fd, data + *done, chunk);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (budget >= 0) budget -= n;
    *done += static_cast<std::size_t>(n);
  }
  return 0;
}

bool all_digits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

}  // namespace

std::string errno_text(int err) {
  std::string s = std::strerror(err);
  if (s.size() > 1 && std::isupper(static_cast<unsigned char>(s[0])) && std::islower(static_cast<unsigned char>(s[1])))
    s[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(s[0])));
  if (err == EFBIG) {
    rlimit lim{};
    if (::getrlimit(RLIMIT_FSIZE, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY)
      s += " (the file-size limit, ulimit -f, is " + std::to_string(lim.rlim_cur) + " bytes)";
  }
  return s;
}

void require_writable_output(const std::string& option, const std::string& path, bool force) {
  const std::string what = option + " '" + path + "'";
  if (path.empty()) throw InputError(option + ": the output file name is empty");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw InputError(what + " is a folder; give a file name inside it");
    if (!force) throw InputError(what + " exists; pass --force to replace it, or choose another name");
  } else if (errno != ENOENT) {
    throw InputError(what + ": " + errno_text(errno));
  }
  const std::string folder = folder_of(path);
  if (::stat(folder.c_str(), &st) != 0)
    throw InputError(what + ": folder '" + folder + "' " + (errno == ENOENT ? "does not exist" : errno_text(errno)));
  if (!S_ISDIR(st.st_mode)) throw InputError(what + ": '" + folder + "' is not a folder");
  // A probe of one block: permissions, a read-only or full file system and a tiny file-size limit all
  // show here, before the run, as they would when the result is written.
  const std::string probe = temporary_of(path);
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(what + ": cannot create files in '" + folder + "': " + errno_text(errno));
  const std::string block(4096, '\0');
  std::size_t done = 0;
  int err = write_all(fd, block.data(), block.size(), &done);
  if (::close(fd) != 0 && err == 0) err = errno;
  ::unlink(probe.c_str());
  if (err) throw InputError(what + ": cannot write in '" + folder + "': " + errno_text(err));
}

void require_not_input(const std::string& option, const std::string& output, const std::string& input) {
  struct stat a {}, b {};
  if (::stat(output.c_str(), &a) != 0 || ::stat(input.c_str(), &b) != 0) return;
  if (a.st_dev == b.st_dev && a.st_ino == b.st_ino)
    throw InputError(option + " '" + output + "' is the input file '" + input + "'; give a new file name");
}

OutputLock::OutputLock(const std::string& path) : lock_path_(path + ".lock") {
  for (;;) {
    fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError("cannot create the lock file '" + lock_path_ + "': " + errno_text(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      char pid[32] = {};
      const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
      ::close(fd_);
      fd_ = -1;
      if (err != EWOULDBLOCK) throw InputError("cannot lock '" + lock_path_ + "': " + errno_text(err));
      const std::string holder = n > 0 ? " (pid " + std::string(pid, static_cast<std::size_t>(n)) + ")" : std::string();
      throw InputError("'" + path + "' is being written by another magpile run" + holder +
                       "; wait for it to finish or choose another output (lock file '" + lock_path_ + "')");
    }
    // The previous holder removes the file as it lets go: a lock on a file no longer under that name
    // guards nothing, so take the one now there.
    struct stat held {}, named {};
    if (::fstat(fd_, &held) == 0 && ::stat(lock_path_.c_str(), &named) == 0 && held.st_dev == named.st_dev &&
        held.st_ino == named.st_ino)
      break;
    ::close(fd_);
  }
  // The pid only makes a refusal message friendlier; the lock holds without it.
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(fd_, pid.data(), pid.size(), 0);
  }
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(lock_path_.c_str());
  ::close(fd_);
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::string tmp = temporary_of(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw RunError("cannot write '" + path + "': cannot create '" + tmp + "': " + errno_text(errno));
  std::size_t done = 0;
  int err = write_all(fd, bytes.data(), bytes.size(), &done);
  if (!err && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  if (!err && ::rename(tmp.c_str(), path.c_str()) != 0) err = errno;
  if (err) {
    ::unlink(tmp.c_str());
    throw RunError("cannot write '" + path + "': " + errno_text(err) + " (after " + std::to_string(done) + " of " +
                   std::to_string(bytes.size()) + " bytes; the temporary file was removed)");
  }
  // The rename itself reaches the disk with the folder's entry.
  const int dir = ::open(folder_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

void remove_stale_temporaries(const std::string& path) {
  const std::string prefix = fs::path(path).filename().string() + ".tmp-";
  std::error_code ec;
  for (fs::directory_iterator it(folder_of(path), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid_text = name.substr(prefix.size());
    if (!all_digits(pid_text) || pid_text.size() > 9) continue;
    const auto pid = static_cast<pid_t>(std::stol(pid_text));
    if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    std::error_code rm;
    fs::remove(it->path(), rm);
  }
}

}  // namespace magpile
