// The two-sided Mann-Whitney U test (Wilcoxon rank-sum) of two independent samples, as `sigel
// report` compares experiments by the best fitness of their runs. Exact for the small samples of a
// study (the permutation distribution of the mid-rank sum, ties included); the normal
// approximation with tie and continuity corrections beyond kExactLimit values in all.
#pragma once

#include <cstddef>
#include <span>

namespace sigel::stats {

enum class Method { kAuto, kExact, kNormal };

struct MannWhitneyResult {
  double u = 0.0;      // U of the first sample: pairs (a, b) with a > b, a tie counting one half
  double p = 1.0;      // two-sided: 2 min(P(U <= u), P(U >= u)), at most 1
  bool exact = false;  // from the permutation distribution (else the normal approximation)
};

inline constexpr std::size_t kExactLimit = 60;  // n1 + n2 up to which kAuto is exact

// both samples non-empty; values finite
MannWhitneyResult MannWhitneyU(std::span<const double> a, std::span<const double> b, Method method = Method::kAuto);

}  // namespace sigel::stats
