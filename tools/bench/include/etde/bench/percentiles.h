// p50, p99 and max of a sample, as every table of the benchmarks gives them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace etde::bench {

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
  std::size_t n = 0;
};

inline Percentiles Summarize(std::vector<double> v) {
  Percentiles p;
  p.n = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  p.p50 = v[v.size() / 2];
  p.p99 = v[std::min(v.size() - 1, (v.size() * 99) / 100)];
  p.max = v.back();
  return p;
}

}  // namespace etde::bench
