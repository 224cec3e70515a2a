#pragma once
// What the planner's searches share inside the engine: the decision's CDP context and the
// order of branches. Not part of the library's interface.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "cdp/planning/rhp_planner.hpp"

namespace cdp {

struct RhpPlanner::Context {
  std::vector<int> critical;  // CDP nodes within the radius of the hider's current cell
  const World* world = nullptr;
  // The nodes whose distance to the critical ones a search asks about lie within the horizon of
  // the hider's cell: the square of side 2 reach + 1 around it. Their distances come from one
  // breadth-first search from all the critical nodes at once, run when first asked.
  Cell hider_cell;
  int reach = 0;
  mutable std::vector<int> near_critical;  // per cell of that square, -1 where not playable

  // The distance from a node to the nearest critical node (the largest int without one).
  int distance_to_critical(int node) const;
};

namespace detail {

// The order of branches: a smaller value, or an equal value ending sooner (a sooner catch).
inline bool better(const CostParts& a, const CostParts& b) {
  return a.value < b.value || (a.value == b.value && a.end_depth < b.end_depth);
}

// A hash map from 64-bit keys, open-addressed, whose clear() is O(1): a slot counts only when
// it carries the current stamp. The merged search clears its tables once per layer or strategy,
// and keeps them per thread, so it neither clears nor allocates in its inner loop.
template <typename Value>
class StampedMap {
 public:
  void clear() {
    if (keys_.empty()) resize(1024);
    if (++current_ == 0) {  // the stamp wrapped around: clear once for real
      std::fill(stamp_.begin(), stamp_.end(), 0);
      current_ = 1;
    }
    size_ = 0;
  }
  // The value of `key`, or null.
  const Value* find(std::uint64_t key) const {
    if (keys_.empty()) return nullptr;
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t i = mix(key) & mask; stamp_[i] == current_; i = (i + 1) & mask) {
      if (keys_[i] == key) return &vals_[i];
    }
    return nullptr;
  }
  // Stores a key known to be new.
  void insert(std::uint64_t key, const Value& value) {
    bool inserted = false;
    find_or_emplace(
        key, [&] { return value; }, inserted);
  }
  // The value of `key`, made by make() and stored when the key is new (`inserted` tells).
  template <typename Make>
  const Value& find_or_emplace(std::uint64_t key, Make&& make, bool& inserted) {
    if (2 * (size_ + 1) > keys_.size()) grow();
    const std::size_t mask = keys_.size() - 1;
    std::size_t i = mix(key) & mask;
    while (stamp_[i] == current_) {
      if (keys_[i] == key) {
        inserted = false;
        return vals_[i];
      }
      i = (i + 1) & mask;
    }
    stamp_[i] = current_;
    keys_[i] = key;
    vals_[i] = make();
    ++size_;
    inserted = true;
    return vals_[i];
  }

 private:
  static std::size_t mix(std::uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdULL;
    k ^= k >> 33;
    return static_cast<std::size_t>(k);
  }
  void resize(std::size_t capacity) {
    keys_.assign(capacity, 0);
    vals_.assign(capacity, Value{});
    stamp_.assign(capacity, 0);
  }
  void grow() {
    const auto keys = std::move(keys_);
    const auto vals = std::move(vals_);
    const auto stamps = std::move(stamp_);
    resize(keys.size() * 2);
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t j = 0; j < keys.size(); ++j) {
      if (stamps[j] != current_) continue;
      std::size_t i = mix(keys[j]) & mask;
      while (stamp_[i] == current_) i = (i + 1) & mask;
      stamp_[i] = current_;
      keys_[i] = keys[j];
      vals_[i] = vals[j];
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<Value> vals_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t current_ = 0;
  std::size_t size_ = 0;
};

// Worse than every branch: no branch yet.
inline CostParts worst() {
  CostParts p;
  p.value = std::numeric_limits<double>::infinity();
  p.end_depth = std::numeric_limits<int>::max();
  return p;
}

}  // namespace detail
}  // namespace cdp
