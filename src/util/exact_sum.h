#pragma once
// Sums of doubles that do not depend on the order of their terms: every term is added
// exactly into a fixed-point accumulator wide enough for any finite double, and the total is
// rounded to the nearest double once, at the end. The default's global sums (mean area,
// energy, discrepancy, mean edge length) use it, so that a mesh split into blocks, or over
// MPI ranks, gives the same bits as one pass over the whole mesh in any order (issue 16;
// docs/scale.md). A serial sum in index order gave that only for one fixed partition.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace mrfmesh::util {

/// Exact accumulator of doubles. add() is exact and commutative; value() is the sum
/// rounded to nearest (ties to even), +-inf when it overflows, and what IEEE addition gives
/// when a term is infinite or NaN (NaN for +inf plus -inf).
class ExactSum {
 public:
  void add(double x) {
    const auto bits = std::bit_cast<std::uint64_t>(x);
    const int biased = static_cast<int>((bits >> 52) & 0x7ff);
    if (biased == 0x7ff) {  // inf or NaN
      if ((bits & ((std::uint64_t{1} << 52) - 1)) != 0) nan_ = true;
      else (bits >> 63 ? neg_inf_ : pos_inf_) = true;
      return;
    }
    const std::uint64_t mantissa = (bits & ((std::uint64_t{1} << 52) - 1)) | (static_cast<std::uint64_t>(biased != 0) << 52);
    // x = +-mantissa * 2^(position - 1074), position = biased - 1 (0 for subnormals); the
    // shifted mantissa spans three 32-bit digits from limb position / 32 on.
    const int position = biased - (biased != 0);
    const unsigned __int128 wide = static_cast<unsigned __int128>(mantissa) << (position & (kDigits - 1));
    const auto low = static_cast<std::uint64_t>(wide);
    const auto sign = static_cast<std::int64_t>(bits >> 63);  // 0 or 1
    const auto signed_digit = [sign](std::uint64_t d) { return (static_cast<std::int64_t>(d) ^ -sign) + sign; };
    std::int64_t* at = limbs_.data() + (position >> 5);
    at[0] += signed_digit(low & kMask);
    at[1] += signed_digit(low >> kDigits);
    at[2] += signed_digit(static_cast<std::uint64_t>(wide >> 64));
    if (++pending_ == kCarryEvery) [[unlikely]] normalize();
  }

  void add(const ExactSum& other) {
    ExactSum o = other;
    o.normalize();
    normalize();
    for (int i = 0; i < kLimbs; ++i) limbs_[i] += o.limbs_[i];
    nan_ |= o.nan_;
    pos_inf_ |= o.pos_inf_;
    neg_inf_ |= o.neg_inf_;
    normalize();
  }

  double value() const {
    if (nan_ || (pos_inf_ && neg_inf_)) return std::numeric_limits<double>::quiet_NaN();
    if (pos_inf_) return std::numeric_limits<double>::infinity();
    if (neg_inf_) return -std::numeric_limits<double>::infinity();
    ExactSum s = *this;
    s.normalize();
    // After normalize every limb but the top one is a digit in [0, 2^32); the top one
    // carries the sign. A negative total is negated digit by digit.
    const bool negative = s.limbs_[kLimbs - 1] < 0;
    if (negative) {
      for (auto& d : s.limbs_) d = -d;
      s.normalize();
    }
    int top = kLimbs - 1;
    while (top >= 0 && s.limbs_[top] == 0) --top;
    if (top < 0) return 0.0;
    // The highest 64 bits of the magnitude and whether anything below them is set.
    const int high_bit = kDigits * top + (63 - std::countl_zero(static_cast<std::uint64_t>(s.limbs_[top])));
    const int low = high_bit - 63;  // bit index of the lowest of the 64 bits kept
    std::uint64_t head = 0;
    bool sticky = false;
    for (int i = 0; i <= top; ++i) {
      const auto digit = static_cast<std::uint64_t>(s.limbs_[i]);
      for (int b = 0; b < kDigits; ++b) {
        if (!((digit >> b) & 1)) continue;
        const int index = kDigits * i + b;
        if (index >= low) head |= std::uint64_t{1} << (index - low);
        else sticky = true;
      }
    }
    // low <= 0: the magnitude has fewer than 64 bits above 2^-1074 and head holds it
    // shifted up by -low, with nothing below (the accumulator has no bits under 2^-1074).
    const double magnitude = low <= 0 ? round_to_double(head >> -low, false, -1074) : round_to_double(head, sticky, low - 1074);
    return negative ? -magnitude : magnitude;
  }

 private:
  static constexpr int kDigits = 32;
  static_assert(kDigits == 1 << 5);
  static constexpr std::int64_t kMask = (std::int64_t{1} << kDigits) - 1;
  // Positions 0 .. 2097 (2^-1074 .. 2^1023) plus the 84 bits a shifted mantissa spans and
  // room for the carries of 2^30 terms: 70 limbs of 32 digits.
  static constexpr int kLimbs = 70;
  static constexpr int kCarryEvery = 1 << 30;

  // Carries every limb's excess into the next: afterwards limbs 0 .. kLimbs-2 are in
  // [0, 2^32) and the top limb holds the sign (arithmetic shift floors).
  void normalize() {
    for (int i = 0; i + 1 < kLimbs; ++i) {
      const std::int64_t carry = limbs_[i] >> kDigits;
      limbs_[i] -= carry * (std::int64_t{1} << kDigits);
      limbs_[i + 1] += carry;
    }
    pending_ = 0;
  }

  // m * 2^exponent rounded to nearest, ties to even, `sticky` saying that nonzero bits lie
  // below m's lowest.
  static double round_to_double(std::uint64_t m, bool sticky, int exponent) {
    if (m == 0) return 0.0;
    // Keep 53 significant bits, or fewer when the result is subnormal (exponent grid 2^-1074).
    const int bits = 64 - std::countl_zero(m);
    int drop = std::max(0, bits - 53);
    const int min_exponent = -1074;
    if (exponent + drop < min_exponent) drop = min_exponent - exponent;
    if (drop >= 64) return 0.0;  // cannot happen: exponent >= -1074 on every call
    std::uint64_t kept = drop > 0 ? m >> drop : m;
    if (drop > 0) {
      const std::uint64_t rest = m & ((std::uint64_t{1} << drop) - 1);
      const std::uint64_t half = std::uint64_t{1} << (drop - 1);
      if (rest > half || (rest == half && (sticky || (kept & 1)))) ++kept;
    }
    return std::ldexp(static_cast<double>(kept), exponent + drop);
  }

  std::array<std::int64_t, kLimbs> limbs_{};
  int pending_ = 0;
  bool nan_ = false, pos_inf_ = false, neg_inf_ = false;
};

/// sum over i in [0, count) of term(i), exact (ExactSum): the same for any thread count and
/// any split of the range. term is called once per i, in parallel.
template <class Term>
ExactSum exact_sum_of(long long count, Term term, int threads) {
  ExactSum total;
#pragma omp parallel num_threads(threads)
  {
    ExactSum local;
#pragma omp for schedule(static) nowait
    for (long long i = 0; i < count; ++i) local.add(term(i));
#pragma omp critical
    total.add(local);
  }
  return total;
}

/// The same sum rounded to the nearest double.
template <class Term>
double exact_sum(long long count, Term term, int threads) {
  return exact_sum_of(count, term, threads).value();
}

}  // namespace mrfmesh::util
