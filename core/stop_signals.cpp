#include "core/stop_signals.hpp"

#include <atomic>
#include <csignal>

namespace magpile {
namespace {

constexpr int kStopSignals[] = {SIGTERM, SIGINT, SIGHUP};
std::atomic<int> received{0};
struct sigaction previous[sizeof kStopSignals / sizeof kStopSignals[0]];

static_assert(std::atomic<int>::is_always_lock_free, "the handler may only touch a lock-free atomic");

extern "C" void record_stop(int signo) {
  int none = 0;
  received.compare_exchange_strong(none, signo);
}

}  // namespace

StopSignals::StopSignals() {
  received.store(0);
  struct sigaction sa {};
  sa.sa_handler = record_stop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  for (std::size_t k = 0; k < std::size(kStopSignals); ++k) {
    sigaction(kStopSignals[k], nullptr, &previous[k]);
    // An ignored signal stays ignored: nohup, and a shell starting a background job, ask for that.
    if (previous[k].sa_handler != SIG_IGN) sigaction(kStopSignals[k], &sa, nullptr);
  }
}

StopSignals::~StopSignals() {
  for (std::size_t k = 0; k < std::size(kStopSignals); ++k) sigaction(kStopSignals[k], &previous[k], nullptr);
  received.store(0);  // a request belongs to the runs under its guard, not to later ones
}

int stop_signal() { return received.load(std::memory_order_relaxed); }

std::string signal_name(int signo) {
  switch (signo) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    default: return "signal " + std::to_string(signo);
  }
}

}  // namespace magpile
