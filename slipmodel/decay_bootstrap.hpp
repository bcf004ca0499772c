// The time-resampling error of a single run's decay length: a block bootstrap over time.
//
// The fit error of slipmodel/decay_length.hpp comes from the per-bin standard errors of one time-averaged
// profile. Those allow for the autocorrelation of each bin, but not for the correlation between bins: an
// avalanche speeds up every depth at once, so the bins move together and the covariance of a fit that
// treats them as independent understates how much lambda itself varies from one stretch of the run to
// the next. The DEM therefore also writes its averaging window as B contiguous blocks of equal numbers
// of profile samples (/profile/blocks, observables.profile_blocks). Resampling whole blocks with
// replacement keeps the correlation inside a block, in time and across depth (the non-overlapping block
// bootstrap: Carlstein, Ann. Stat. 14, 1171 (1986); Künsch, Ann. Stat. 17, 1217 (1989)); the standard
// deviation of lambda over the resampled profiles is the run's time-resampling error of lambda.
// It is valid when a block is long against the profile's correlation time (avalanches recur every
// 0.3-0.5 s in a fed 2D pile; 20 blocks of a 25 s window last 1.25 s each) and it still holds no
// pile-to-pile scatter: an ensemble's lambda error is the sem over realisations (results ledger).
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace magpile::slip {

// One run's averaging window in blocks: mean[b][k] is block b's mean of the profile in depth bin k
// (NaN where the bin held no grain in that block), samples[b][k] the profile samples behind it.
struct ProfileBlocks {
  std::vector<double> depth;  // bin centres [d]
  std::vector<std::vector<double>> mean, samples;
};

struct BootstrapError {
  bool found = false;
  std::string reason;  // why not (too few blocks, most resampled fits not found, ...)
  double sd = std::numeric_limits<double>::quiet_NaN();    // sd of lambda over the resamples [d]
  double mean = std::numeric_limits<double>::quiet_NaN();  // mean of lambda over the resamples [d]
  std::size_t blocks = 0, resamples = 0, failed = 0;       // failed: resamples whose fit found no lambda
};

inline constexpr std::size_t kMinBootstrapBlocks = 4;
inline constexpr std::size_t kBootstrapResamples = 200;

// A resampled profile of the blocks `pick` (indices, repeats allowed): per bin the sample-weighted mean of
// the picked blocks' means, and as its standard error the sd of those block means over sqrt(blocks with
// data); bins held by fewer than two picked blocks are NaN (dropped by the fit's window).
void resampled_profile(const ProfileBlocks& b, const std::vector<std::size_t>& pick, std::vector<double>& speed,
                       std::vector<double>& sem);

// lambda by the one definition (decay_length.hpp) on `resamples` block-resampled profiles; deterministic
// for a given seed. Not found when fewer than kMinBootstrapBlocks blocks hold data, or when more than a
// tenth of the resampled fits find no lambda (the estimate would be biased towards the identified ones).
BootstrapError bootstrap_decay_length(const ProfileBlocks& b, double pile_height_d,
                                      std::size_t resamples = kBootstrapResamples, std::uint64_t seed = 1);

}  // namespace magpile::slip
