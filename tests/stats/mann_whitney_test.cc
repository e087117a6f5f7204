#include "sigel/stats/mann_whitney.h"

#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

namespace sigel::stats {
namespace {

// two samples without ties whose U (of the first) is u: b = 0, 1, ..., n2-1 and each a value
// placed above as many b values as the u pairs need
std::pair<std::vector<double>, std::vector<double>> WithU(std::size_t n1, std::size_t n2, std::size_t u) {
  std::vector<double> a, b;
  for (std::size_t j = 0; j < n2; ++j) b.push_back(static_cast<double>(j));
  for (std::size_t i = 0; i < n1; ++i) {
    const std::size_t above = std::min(u, n2);
    u -= above;
    a.push_back(static_cast<double>(above) - 0.5 + 0.001 * static_cast<double>(i));
  }
  return {a, b};
}

// Critical values of U for a two-sided test at the 5 % level, as printed in the published tables
// (e.g. Siegel & Castellan, Nonparametric Statistics, table J): U <= crit is significant.
TEST(MannWhitneyTest, MatchesThePublishedTableOfCriticalValues) {
  struct Row {
    std::size_t n1, n2, crit;
  };
  for (const Row& row : {Row{4, 4, 0}, Row{4, 8, 4}, Row{5, 5, 2}, Row{5, 10, 8}, Row{6, 6, 5}, Row{7, 7, 8},
                         Row{8, 8, 13}, Row{9, 9, 17}, Row{10, 10, 23}, Row{20, 20, 127}}) {
    SCOPED_TRACE(testing::Message() << "n1 = " << row.n1 << ", n2 = " << row.n2);
    const auto [a, b] = WithU(row.n1, row.n2, row.crit);
    const MannWhitneyResult at = MannWhitneyU(a, b);
    EXPECT_TRUE(at.exact);
    EXPECT_EQ(at.u, static_cast<double>(row.crit));
    EXPECT_LE(at.p, 0.05);
    const auto [a2, b2] = WithU(row.n1, row.n2, row.crit + 1);
    EXPECT_GT(MannWhitneyU(a2, b2).p, 0.05);
  }
}

TEST(MannWhitneyTest, FiveAgainstFiveFullySeparatedIsTwoOf252) {
  const std::vector<double> a{6, 7, 8, 9, 10}, b{1, 2, 3, 4, 5};
  const MannWhitneyResult r = MannWhitneyU(a, b);
  EXPECT_EQ(r.u, 25.0);
  EXPECT_NEAR(r.p, 2.0 / 252.0, 1e-12);
  EXPECT_EQ(MannWhitneyU(b, a).u, 0.0);
  EXPECT_NEAR(MannWhitneyU(b, a).p, 2.0 / 252.0, 1e-12);
}

// R's documentation of wilcox.test: W = 35, one-sided p-value 0.1272, so two-sided 0.2544
TEST(MannWhitneyTest, MatchesRsWorkedExample) {
  const std::vector<double> x{0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46};
  const std::vector<double> y{1.15, 0.88, 0.90, 0.74, 1.21};
  const MannWhitneyResult r = MannWhitneyU(x, y);
  EXPECT_EQ(r.u, 35.0);
  EXPECT_NEAR(r.p, 0.2544, 5e-4);
}

// with ties: the exact p-value against all C(n, n1) ways of splitting the pooled values
TEST(MannWhitneyTest, ExactWithTiesMatchesEnumeration) {
  const std::vector<double> a{1, 2, 2, 3, 5, 5};
  const std::vector<double> b{2, 3, 3, 4, 5, 6, 6};
  std::vector<double> pooled(a);
  pooled.insert(pooled.end(), b.begin(), b.end());
  auto pairs = [](const std::vector<double>& x, const std::vector<double>& y) {
    double u = 0;
    for (double v : x) {
      for (double w : y) u += v > w ? 1.0 : v == w ? 0.5 : 0.0;
    }
    return u;
  };
  const double observed = pairs(a, b);
  const std::size_t n = pooled.size();
  int lower = 0, upper = 0, all = 0;
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    if (static_cast<std::size_t>(__builtin_popcount(mask)) != a.size()) continue;
    std::vector<double> x, y;
    for (std::size_t i = 0; i < n; ++i) ((mask >> i) & 1u ? x : y).push_back(pooled[i]);
    const double u = pairs(x, y);
    ++all;
    lower += u <= observed ? 1 : 0;
    upper += u >= observed ? 1 : 0;
  }
  const MannWhitneyResult r = MannWhitneyU(a, b);
  EXPECT_EQ(r.u, observed);
  EXPECT_NEAR(r.p, std::min(1.0, 2.0 * std::min(lower, upper) / all), 1e-12);
}

TEST(MannWhitneyTest, NormalApproximationAgreesWithExactForLargeSamples) {
  for (std::size_t u : {300u, 500u, 650u, 800u}) {
    const auto [a, b] = WithU(30, 30, u);
    const MannWhitneyResult exact = MannWhitneyU(a, b, Method::kExact);
    const MannWhitneyResult normal = MannWhitneyU(a, b, Method::kNormal);
    EXPECT_TRUE(exact.exact);
    EXPECT_FALSE(normal.exact);
    EXPECT_NEAR(exact.p, normal.p, 0.005) << "u = " << u;
  }
  const auto [a, b] = WithU(40, 40, 500);
  EXPECT_FALSE(MannWhitneyU(a, b).exact);  // beyond kExactLimit
}

TEST(MannWhitneyTest, IdenticalSamplesGiveNoEvidence) {
  const std::vector<double> same{0.2, 0.2, 0.2};
  EXPECT_EQ(MannWhitneyU(same, same).p, 1.0);
  EXPECT_EQ(MannWhitneyU(same, same, Method::kNormal).p, 1.0);
  EXPECT_EQ(MannWhitneyU(same, same).u, 4.5);
}

}  // namespace
}  // namespace sigel::stats
