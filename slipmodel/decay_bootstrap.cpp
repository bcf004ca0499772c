#include "slipmodel/decay_bootstrap.hpp"

#include <cmath>
#include <random>

#include "core/errors.hpp"
#include "slipmodel/decay_length.hpp"

namespace magpile::slip {

void resampled_profile(const ProfileBlocks& b, const std::vector<std::size_t>& pick, std::vector<double>& speed,
                       std::vector<double>& sem) {
  const std::size_t nk = b.depth.size();
  speed.assign(nk, NAN);
  sem.assign(nk, NAN);
  for (std::size_t k = 0; k < nk; ++k) {
    double sw = 0, swx = 0, s1 = 0, s2 = 0;
    std::size_t m = 0;
    for (std::size_t i : pick) {
      const double x = b.mean[i][k], w = b.samples[i][k];
      if (!std::isfinite(x) || !(w > 0)) continue;
      sw += w;
      swx += w * x;
      s1 += x;
      s2 += x * x;
      ++m;
    }
    if (m < 2) continue;
    const double mu = s1 / double(m);
    const double var = std::max(0.0, (s2 - double(m) * mu * mu) / double(m - 1));
    speed[k] = swx / sw;
    sem[k] = std::sqrt(var / double(m));
  }
}

BootstrapError bootstrap_decay_length(const ProfileBlocks& b, double pile_height_d, std::size_t resamples,
                                      std::uint64_t seed) {
  if (b.mean.size() != b.samples.size())
    throw InputError("profile blocks: " + std::to_string(b.mean.size()) + " blocks of means but " +
                     std::to_string(b.samples.size()) + " of sample counts");
  BootstrapError e;
  std::vector<std::size_t> used;  // blocks holding any profile sample
  for (std::size_t i = 0; i < b.mean.size(); ++i) {
    if (b.mean[i].size() != b.depth.size() || b.samples[i].size() != b.depth.size())
      throw InputError("profile block " + std::to_string(i) + ": " + std::to_string(b.mean[i].size()) + " bins, the profile has " +
                       std::to_string(b.depth.size()));
    double n = 0;
    for (double w : b.samples[i]) n += w;
    if (n > 0) used.push_back(i);
  }
  e.blocks = used.size();
  if (used.size() < kMinBootstrapBlocks) {
    e.reason = "fewer than " + std::to_string(kMinBootstrapBlocks) + " blocks of the averaging window hold profile samples";
    return e;
  }
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> draw(0, used.size() - 1);
  std::vector<std::size_t> pick(used.size());
  std::vector<double> lam;
  Profile p{b.depth, {}, {}};
  for (std::size_t r = 0; r < resamples; ++r) {
    for (auto& i : pick) i = used[draw(rng)];
    resampled_profile(b, pick, p.speed, p.sem);
    const auto d = decay_length(p, pile_height_d);
    if (d.found) lam.push_back(d.lambda);
  }
  e.resamples = resamples;
  e.failed = resamples - lam.size();
  if (lam.size() < 2 || 10 * e.failed > resamples) {
    e.reason = std::to_string(e.failed) + " of " + std::to_string(resamples) + " resampled profiles gave no decay length";
    return e;
  }
  double s1 = 0, s2 = 0;
  for (double x : lam) s1 += x;
  e.mean = s1 / double(lam.size());
  for (double x : lam) s2 += (x - e.mean) * (x - e.mean);
  e.sd = std::sqrt(s2 / double(lam.size() - 1));
  e.found = true;
  return e;
}

}  // namespace magpile::slip
