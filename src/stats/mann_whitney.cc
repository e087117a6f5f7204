#include "sigel/stats/mann_whitney.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace sigel::stats {

namespace {

struct Ranked {
  std::vector<std::int64_t> rank2;  // doubled mid-ranks (integers), in pooled order
  std::vector<bool> first;          // whether each pooled value is from the first sample
  double ties = 0.0;                // sum over tie groups of t^3 - t
};

Ranked Rank(std::span<const double> a, std::span<const double> b) {
  std::vector<std::pair<double, bool>> pooled;
  pooled.reserve(a.size() + b.size());
  for (double v : a) pooled.emplace_back(v, true);
  for (double v : b) pooled.emplace_back(v, false);
  std::sort(pooled.begin(), pooled.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  Ranked r;
  r.rank2.resize(pooled.size());
  r.first.resize(pooled.size());
  for (std::size_t i = 0; i < pooled.size();) {
    std::size_t j = i;
    while (j + 1 < pooled.size() && pooled[j + 1].first == pooled[i].first) ++j;
    // positions i..j hold ranks i+1..j+1: their mean, doubled, is i+j+2
    for (std::size_t k = i; k <= j; ++k) {
      r.rank2[k] = static_cast<std::int64_t>(i + j + 2);
      r.first[k] = pooled[k].second;
    }
    const auto t = static_cast<double>(j - i + 1);
    r.ties += t * t * t - t;
    i = j + 1;
  }
  return r;
}

// P(R <= r) and P(R >= r) for the doubled rank sum R of n1 values drawn without replacement from
// the pooled ranks: counts of subsets by size and sum, one pooled value at a time
std::pair<double, double> ExactTails(const std::vector<std::int64_t>& rank2, std::size_t n1, std::int64_t r) {
  std::int64_t total_sum = 0;
  for (std::int64_t v : rank2) total_sum += v;
  const auto width = static_cast<std::size_t>(total_sum) + 1;
  std::vector<double> count((n1 + 1) * width, 0.0);
  count[0] = 1.0;
  std::size_t seen = 0;
  for (std::int64_t v : rank2) {
    ++seen;
    const auto step = static_cast<std::size_t>(v);
    for (std::size_t k = std::min(seen, n1); k >= 1; --k) {
      double* to = &count[k * width];
      const double* from = &count[(k - 1) * width];
      for (std::size_t s = width; s-- > step;) to[s] += from[s - step];
    }
  }
  const double* last = &count[n1 * width];
  double all = 0.0, lower = 0.0, upper = 0.0;
  for (std::size_t s = 0; s < width; ++s) {
    all += last[s];
    if (static_cast<std::int64_t>(s) <= r) lower += last[s];
    if (static_cast<std::int64_t>(s) >= r) upper += last[s];
  }
  return {lower / all, upper / all};
}

}  // namespace

MannWhitneyResult MannWhitneyU(std::span<const double> a, std::span<const double> b, Method method) {
  assert(!a.empty() && !b.empty());
  const Ranked ranked = Rank(a, b);
  const std::size_t n1 = a.size();
  const std::size_t n = a.size() + b.size();
  std::int64_t r1 = 0;  // doubled rank sum of the first sample
  for (std::size_t i = 0; i < n; ++i) {
    if (ranked.first[i]) r1 += ranked.rank2[i];
  }
  MannWhitneyResult out;
  const auto n1i = static_cast<std::int64_t>(n1);
  out.u = static_cast<double>(r1 - n1i * (n1i + 1)) / 2.0;
  out.exact = method == Method::kExact || (method == Method::kAuto && n <= kExactLimit);
  if (out.exact) {
    const auto [lower, upper] = ExactTails(ranked.rank2, n1, r1);
    out.p = std::min(1.0, 2.0 * std::min(lower, upper));
    return out;
  }
  const auto nd = static_cast<double>(n);
  const double n1n2 = static_cast<double>(n1) * static_cast<double>(b.size());
  const double variance = n1n2 / 12.0 * ((nd + 1.0) - ranked.ties / (nd * (nd - 1.0)));
  if (!(variance > 0.0)) return out;  // every value tied: no evidence either way
  const double z = std::max(0.0, std::abs(out.u - n1n2 / 2.0) - 0.5) / std::sqrt(variance);
  out.p = std::min(1.0, std::erfc(z / std::sqrt(2.0)));
  return out;
}

}  // namespace sigel::stats
