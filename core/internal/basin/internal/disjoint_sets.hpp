#pragma once
// Private to the libraries: disjoint sets over 0..n-1 (union-find with path halving), the smaller root kept
// on a join so that the roots, and what is numbered by them, do not depend on the order of the joins' sides.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

namespace basin::detail {

class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int32_t find(int32_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  /// Joins the sets of a and b; their smaller root is the root of both.
  void join(int32_t a, int32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int32_t> parent_;
};

}  // namespace basin::detail
