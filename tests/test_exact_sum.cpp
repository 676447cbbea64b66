// util::ExactSum: exact, order-independent sums rounded once (the default's global sums,
// which blocks and MPI ranks must reproduce bit for bit; issue 16).
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <random>
#include <vector>

#include "util/exact_sum.h"

using mrfmesh::util::ExactSum;
using mrfmesh::util::exact_sum;

namespace {

double sum_of(const std::vector<double>& terms) {
  ExactSum s;
  for (double x : terms) s.add(x);
  return s.value();
}

// Shewchuk's exact sum by non-overlapping partials (the algorithm behind Python's
// math.fsum), written independently of ExactSum as the reference for random terms.
double partials_sum(const std::vector<double>& terms) {
  std::vector<double> partials;
  for (double x : terms) {
    size_t i = 0;
    for (double y : partials) {
      if (std::fabs(x) < std::fabs(y)) std::swap(x, y);
      const double hi = x + y;
      const double lo = y - (hi - x);
      if (lo != 0.0) partials[i++] = lo;
      x = hi;
    }
    partials.resize(i);
    partials.push_back(x);
  }
  // Round the expansion to nearest: add from the top, and correct a half-way case with the
  // sign of the next partial (as fsum does).
  if (partials.empty()) return 0.0;
  size_t n = partials.size();
  double hi = partials[--n];
  double lo = 0;
  while (n > 0) {
    const double x = hi;
    const double y = partials[--n];
    hi = x + y;
    const double yr = hi - x;
    lo = y - yr;
    if (lo != 0.0) break;
  }
  if (n > 0 && ((lo < 0 && partials[n - 1] < 0) || (lo > 0 && partials[n - 1] > 0))) {
    const double y = lo * 2;
    const double x = hi + y;
    if (y == x - hi) hi = x;
  }
  return hi;
}

}  // namespace

TEST(ExactSum, CancellationAndTiesAreExact) {
  EXPECT_EQ(sum_of({1e100, 1.0, -1e100}), 1.0);
  EXPECT_EQ(sum_of({DBL_MAX, DBL_MAX, -DBL_MAX}), DBL_MAX);  // no overflow on the way
  EXPECT_EQ(sum_of({0.1, 0.2}), 0.1 + 0.2);                   // a tie, rounded to even
  EXPECT_EQ(sum_of({1.0, 0x1p-53}), 1.0);                     // tie to even: down
  EXPECT_EQ(sum_of({1.0 + 0x1p-52, 0x1p-53}), 1.0 + 0x1p-51);  // tie to even: up
  EXPECT_EQ(sum_of({1.0, 0x1p-53, 0x1p-200}), 1.0 + 0x1p-52);  // above the tie by a sticky bit
  EXPECT_EQ(sum_of({-0.5, -0.25}), -0.75);
  EXPECT_EQ(sum_of({}), 0.0);
}

TEST(ExactSum, SubnormalsOverflowAndSpecials) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(sum_of({tiny, tiny, tiny}), 3 * tiny);
  EXPECT_EQ(sum_of({DBL_MIN, -tiny}), DBL_MIN - tiny);
  EXPECT_EQ(sum_of({DBL_MAX, DBL_MAX}), INFINITY);
  EXPECT_EQ(sum_of({-DBL_MAX, -DBL_MAX}), -INFINITY);
  EXPECT_EQ(sum_of({1.0, INFINITY}), INFINITY);
  EXPECT_TRUE(std::isnan(sum_of({INFINITY, -INFINITY})));
  EXPECT_TRUE(std::isnan(sum_of({1.0, NAN})));
}

TEST(ExactSum, MatchesTheExactReferenceInAnyOrderAndSplit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-60, 60);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> terms(1000);
    for (double& x : terms) x = std::ldexp(mantissa(rng), exponent(rng));
    const double reference = partials_sum(terms);
    EXPECT_EQ(sum_of(terms), reference) << "trial " << trial;
    std::shuffle(terms.begin(), terms.end(), rng);
    EXPECT_EQ(sum_of(terms), reference);
    // Split in two accumulators, merged: what blocks and ranks do.
    ExactSum a, b;
    for (size_t i = 0; i < terms.size(); ++i) (i % 3 ? a : b).add(terms[i]);
    a.add(b);
    EXPECT_EQ(a.value(), reference);
    EXPECT_EQ(exact_sum(static_cast<long long>(terms.size()), [&](long long i) { return terms[i]; }, 2), reference);
  }
}

// The median in stages (solve/median.h), as parts of a mesh compute it: the top 16 bits,
// the next 16 within that bucket, then the values of that bucket, over two parts; it must
// be nth_element's middle element of all values.
#include "solve/median.h"

TEST(MedianStages, TwoPartsThreeStagesGiveTheOrderStatistic) {
  using namespace mrfmesh::normal_field;
  std::mt19937_64 rng(3);
  std::lognormal_distribution<double> size(0.0, 0.3);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> a(5000 + trial), b(3000);
    for (double& x : a) x = size(rng);
    for (double& x : b) x = size(rng);
    const auto all_true = [](int) { return true; };
    MedianHistogram h1;
    count_for_median(static_cast<int>(a.size()), [&](int i) { return a[i]; }, all_true, 1, h1);
    count_for_median(static_cast<int>(b.size()), [&](int i) { return b[i]; }, all_true, 2, h1);
    const MedianBucket top = narrow_median({}, h1);
    MedianHistogram h2;
    count_for_median(static_cast<int>(a.size()), [&](int i) { return a[i]; }, all_true, 1, h2, top);
    count_for_median(static_cast<int>(b.size()), [&](int i) { return b[i]; }, all_true, 1, h2, top);
    const MedianBucket where = narrow_median(top, h2);
    std::vector<double> values;
    collect_median_bucket(static_cast<int>(b.size()), [&](int i) { return b[i]; }, all_true, where, values);
    collect_median_bucket(static_cast<int>(a.size()), [&](int i) { return a[i]; }, all_true, where, values);
    EXPECT_LT(values.size(), 50u) << "the second stage narrows the bucket";
    std::vector<double> both = a;
    both.insert(both.end(), b.begin(), b.end());
    std::nth_element(both.begin(), both.begin() + both.size() / 2, both.end());
    EXPECT_EQ(select_median(where, values), both[both.size() / 2]);
    // One stage less (the top bucket's values handed over) gives the same value.
    std::vector<double> coarse;
    collect_median_bucket(static_cast<int>(a.size()), [&](int i) { return a[i]; }, all_true, top, coarse);
    collect_median_bucket(static_cast<int>(b.size()), [&](int i) { return b[i]; }, all_true, top, coarse);
    EXPECT_EQ(select_median(top, coarse), both[both.size() / 2]);
  }
}
