// Progress of a long run on stderr: fraction done, rate and ETA, at most every `interval` seconds.
// (Debian packages no C++ progress-bar library; this is the one place magpile draws one.)
#pragma once
#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace magpile {

class Progress {
 public:
  Progress(std::string label, double total, std::string unit, double interval_s = 2.0, bool enabled = true)
      : label_(std::move(label)), unit_(std::move(unit)), total_(total), interval_(interval_s), enabled_(enabled),
        tty_(::isatty(2) == 1), start_(clock::now()), last_(start_) {}

  // `done` is in the same unit as total; `note` is appended (e.g. "N=812 alpha=24.1 deg").
  void update(double done, const std::string& note = "") {
    if (!enabled_) return;
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last_).count() < interval_ && done < total_) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double rate = el > 0 ? done / el : 0;
    const double eta = rate > 0 ? (total_ - done) / rate : 0;
    // On a terminal the line rewrites itself; in a log file each update is a line of its own.
    std::fprintf(stderr, "%s%s %5.1f%% (%.4g/%.4g %s) %.3g %s/s, elapsed %s, ETA %s %s", tty_ ? "\r" : "", label_.c_str(),
                 total_ > 0 ? 100.0 * done / total_ : 100.0, done, total_, unit_.c_str(), rate, unit_.c_str(),
                 hms(el).c_str(), hms(eta).c_str(), note.c_str());
    if (done >= total_ || !tty_) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
  double elapsed() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

  static std::string hms(double s) {
    const long t = static_cast<long>(s + 0.5);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
    return buf;
  }

 private:
  using clock = std::chrono::steady_clock;
  std::string label_, unit_;
  double total_, interval_;
  bool enabled_, tty_;
  clock::time_point start_, last_;
};

}  // namespace magpile
