#include "studies/run_pool.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>

#include "studies/process.hpp"

namespace magpile::studies::detail {

void RunPool::run(const std::vector<std::size_t>& list) {
  std::map<pid_t, std::size_t> running;
  std::vector<std::size_t> waiting = list;
  const std::size_t n = list.empty() ? 0 : *std::max_element(list.begin(), list.end()) + 1;
  unfinished_.assign(n, false);
  for (auto i : list) unfinished_[i] = true;
  while ((!waiting.empty() && !stop_signal()) || !running.empty()) {
    launch_ready(waiting, running);
    if (running.empty()) {  // a stop signal came, or what waits continues a pile no run will grow
      if (!stop_signal())
        for (auto i : waiting) hooks_.not_started(i, hooks_.pile_of(i)->run);
      break;
    }
    int code = 0;
    const pid_t pid = wait_any_for(code, 30.0);
    if (pid == 0) {
      hooks_.status(running);
      continue;
    }
    if (pid < 0) {
      pass_on_stop(running);
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    hooks_.finished(it->second, code);
    unfinished_[it->second] = false;
    running.erase(it);
  }
}

// In list order, the waiting runs whose pile is grown, until `jobs` run.
void RunPool::launch_ready(std::vector<std::size_t>& waiting, std::map<pid_t, std::size_t>& running) {
  for (auto it = waiting.begin(); it != waiting.end() && !stop_signal() && static_cast<int>(running.size()) < jobs_;) {
    const std::size_t i = *it;
    const auto pile = hooks_.pile_of(i);
    if (pile && pile->run < unfinished_.size() && unfinished_[pile->run]) {  // still growing, or still to grow
      ++it;
      continue;
    }
    it = waiting.erase(it);
    if (pile && !std::filesystem::exists(pile->file) && !hooks_.resumable(i)) {
      hooks_.not_started(i, pile->run);
      unfinished_[i] = false;
      continue;
    }
    running[hooks_.launch(i)] = i;
  }
}

// wait_any_for returns at once while the signal stands: passed on once, then the pool waits for the runs to
// write their checkpoints (an MTS run can take seconds to reach a state its checkpoint resumes exactly).
void RunPool::pass_on_stop(const std::map<pid_t, std::size_t>& running) {
  if (const int sig = stop_signal(); sig && !forwarded_stop_) {
    for (const auto& [child, i] : running) kill(child, sig);
    forwarded_stop_ = true;
  } else {
    usleep(100000);
  }
}

}  // namespace magpile::studies::detail
