#include "tools/experiment/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>

namespace asaa::tools {
namespace {

/// An index in [0, n) without modulo bias (rejection of the top remainder),
/// the same on every standard library (unlike uniform_int_distribution).
std::size_t Draw(std::uint64_t n, std::mt19937_64* rng) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                              std::numeric_limits<std::uint64_t>::max() % n;
  while (true) {
    const std::uint64_t r = (*rng)();
    if (r < limit) return static_cast<std::size_t>(r % n);
  }
}

void Bounds(std::vector<double>* stats, double level, Interval* out) {
  std::sort(stats->begin(), stats->end());
  const double alpha = 1.0 - level;
  out->lo = SortedQuantile(*stats, alpha / 2.0);
  out->hi = SortedQuantile(*stats, 1.0 - alpha / 2.0);
}

}  // namespace

double SortedQuantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double h = (static_cast<double>(sorted.size()) - 1.0) * std::clamp(q, 0.0, 1.0);
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= sorted.size()) return sorted.back();
  const double f = h - static_cast<double>(i);
  // exact when both neighbours agree (a constant sample stays exact)
  if (sorted[i] == sorted[i + 1]) return sorted[i];
  return sorted[i] + f * (sorted[i + 1] - sorted[i]);
}

Interval BootstrapMean(const std::vector<double>& x_in, const BootstrapOptions& options) {
  std::vector<double> x;
  for (double v : x_in) {
    if (std::isfinite(v)) x.push_back(v);
  }
  Interval out;
  out.n = static_cast<int>(x.size());
  if (x.empty()) return out;
  out.defined = true;
  double sum = 0.0;
  for (double v : x) sum += v;
  out.estimate = sum / static_cast<double>(x.size());
  if (std::all_of(x.begin(), x.end(), [&](double v) { return v == x[0]; })) {
    out.lo = out.hi = x[0];
    out.estimate = x[0];
    return out;
  }
  std::mt19937_64 rng(options.seed);
  std::vector<double> means(static_cast<std::size_t>(std::max(1, options.resamples)));
  for (double& m : means) {
    double s = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) s += x[Draw(x.size(), &rng)];
    m = s / static_cast<double>(x.size());
  }
  Bounds(&means, options.level, &out);
  return out;
}

Interval PairedRelativeChange(const std::vector<double>& treatment, const std::vector<double>& baseline,
                              const BootstrapOptions& options) {
  std::vector<double> t, b;
  for (std::size_t i = 0; i < std::min(treatment.size(), baseline.size()); ++i) {
    if (std::isfinite(treatment[i]) && std::isfinite(baseline[i])) {
      t.push_back(treatment[i]);
      b.push_back(baseline[i]);
    }
  }
  Interval out;
  out.n = static_cast<int>(t.size());
  double st = 0.0, sb = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sb += b[i];
  }
  if (t.empty() || sb == 0.0) return out;
  out.defined = true;
  out.estimate = st / sb - 1.0;
  std::mt19937_64 rng(options.seed);
  const int resamples = std::max(1, options.resamples);
  std::vector<double> changes;
  changes.reserve(static_cast<std::size_t>(resamples));
  // resamples whose baseline sums to zero have no ratio: redraw them (bounded)
  for (long attempt = 0; static_cast<int>(changes.size()) < resamples && attempt < 50L * resamples;
       ++attempt) {
    double rt = 0.0, rb = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      const std::size_t j = Draw(t.size(), &rng);
      rt += t[j];
      rb += b[j];
    }
    if (rb != 0.0) changes.push_back(rt / rb - 1.0);
  }
  Bounds(&changes, options.level, &out);
  return out;
}

SignFlip SignFlipTest(const std::vector<double>& treatment, const std::vector<double>& baseline,
                      std::uint64_t seed, int draws) {
  std::vector<double> d;
  for (std::size_t i = 0; i < std::min(treatment.size(), baseline.size()); ++i) {
    if (std::isfinite(treatment[i]) && std::isfinite(baseline[i])) d.push_back(treatment[i] - baseline[i]);
  }
  SignFlip out;
  out.n = static_cast<int>(d.size());
  if (d.empty()) return out;
  double observed = 0.0, scale = 0.0;
  bool integers = true;
  for (const double x : d) {
    observed += x;
    scale += std::abs(x);
    integers = integers && x == std::round(x);
  }
  observed = std::abs(observed);
  if (scale == 0.0) return out;  // every difference zero: p = 1
  if (integers && scale <= 1e6) {
    // the distribution of sum(+-|d_i|) by counting, as probabilities over sums -S..S
    const auto total = static_cast<long>(scale);
    std::vector<double> prob(static_cast<std::size_t>(2 * total + 1), 0.0), next(prob.size());
    prob[static_cast<std::size_t>(total)] = 1.0;
    long reach = 0;
    for (const double x : d) {
      const long a = static_cast<long>(std::abs(x));
      if (a == 0) continue;
      std::fill(next.begin(), next.end(), 0.0);
      for (long s = -reach; s <= reach; ++s) {
        const double q = prob[static_cast<std::size_t>(s + total)];
        if (q == 0.0) continue;
        next[static_cast<std::size_t>(s + a + total)] += 0.5 * q;
        next[static_cast<std::size_t>(s - a + total)] += 0.5 * q;
      }
      prob.swap(next);
      reach += a;
    }
    const auto obs = static_cast<long>(std::llround(observed));
    double p = 0.0;
    for (long s = -reach; s <= reach; ++s) {
      if (std::labs(s) >= obs) p += prob[static_cast<std::size_t>(s + total)];
    }
    out.p = std::min(1.0, p);
    return out;
  }
  const double tol = 1e-12 * scale;  // sums equal to the observed one up to rounding count
  if (d.size() <= 20) {
    const std::uint32_t n = static_cast<std::uint32_t>(d.size());
    std::uint64_t hits = 0;
    for (std::uint32_t mask = 0; mask < (1u << n); ++mask) {
      double sum = 0.0;
      for (std::uint32_t i = 0; i < n; ++i) sum += (mask >> i & 1u) ? -d[i] : d[i];
      if (std::abs(sum) >= observed - tol) ++hits;
    }
    out.p = static_cast<double>(hits) / static_cast<double>(1u << n);
    return out;
  }
  std::mt19937_64 rng(seed);
  long hits = 0;
  for (int k = 0; k < draws; ++k) {
    double sum = 0.0;
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (i % 64 == 0) bits = rng();
      sum += (bits >> (i % 64) & 1u) ? -d[i] : d[i];
    }
    if (std::abs(sum) >= observed - tol) ++hits;
  }
  out.exact = false;
  out.p = (static_cast<double>(hits) + 1.0) / (static_cast<double>(draws) + 1.0);
  return out;
}

}  // namespace asaa::tools
