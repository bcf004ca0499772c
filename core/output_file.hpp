// Output files of magpile commands: checked before any work, locked while a run writes them, written
// atomically, never replacing a result unless asked.
//
//  * require_writable_output: a command calls it for each output before computing anything, so that
//    a path it cannot write is a clear input error (exit 2) and not a result lost after the run.
//  * OutputLock: two runs with the same output would both "succeed" and one result would be lost;
//    the second is refused while the first holds the lock. flock(2) locks go with the process, so a
//    killed run leaves no lock that blocks (at most the empty "<path>.lock" file, reused next time).
//  * write_file_atomically: the bytes go to "<path>.tmp-<pid>", are flushed to the disk, and are
//    renamed onto <path>; a failed write removes the temporary and says why (errno), so a full disk
//    or a file-size limit leaves neither a half file nor a stray temporary.
//  * remove_stale_temporaries: "<path>.tmp-<pid>" files of processes that no longer exist (a writer
//    killed with SIGKILL or by the machine going down).
//
// Test hook: with MAGPILE_TEST_DISK_FULL_AFTER=N in the environment, writing a file fails with ENOSPC
// once N of its bytes have gone to disk, as on a full disk (the tests cannot fill one).
#pragma once
#include <string>
#include <string_view>

namespace magpile {

// strerror(err) in lower case; for EFBIG also the process's file-size limit (ulimit -f).
std::string errno_text(int err);

// InputError unless `path` can be written as the output given by `option` (e.g. "--out"): its folder
// exists and takes new files (a probe is written and removed), the path is not a folder, and no file
// is there yet unless `force` (the error then says to pass --force).
void require_writable_output(const std::string& option, const std::string& path, bool force);

// InputError if `output` names the same file as `input` (which the command reads).
void require_not_input(const std::string& option, const std::string& output, const std::string& input);

class OutputLock {
 public:
  // Takes an exclusive lock on "<path>.lock"; InputError naming the holder's pid if another process has it.
  explicit OutputLock(const std::string& path);
  ~OutputLock();  // removes the lock file and releases the lock
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string lock_path_;
  int fd_ = -1;
};

// Writes `bytes` to "<path>.tmp-<pid>", fsyncs and renames it onto `path`; RunError naming the path and
// errno on failure, with the temporary removed.
void write_file_atomically(const std::string& path, std::string_view bytes);

// Removes "<path>.tmp-<pid>" files whose process is gone.
void remove_stale_temporaries(const std::string& path);

}  // namespace magpile
