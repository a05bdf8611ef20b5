// SPDX-License-Identifier: GPL-3.0-or-later
// A binary min-heap over the cells of a grid, each cell in it at most once, with its key
// changed in place (decrease or increase) and removal: the open lists of the distance map and
// of D* Lite. Sized once for the number of cells: nothing allocates after construction.
// Ties are broken by the cell index, so the order of pops depends only on keys and cells.
#pragma once

#include <cstdint>
#include <vector>

namespace fuzzynav::nav::detail {

template <class Key>
class IndexedHeap {
 public:
  explicit IndexedHeap(std::size_t cells) : position_(cells, kAbsent), keys_(cells) { heap_.reserve(cells); }

  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  bool contains(std::int32_t cell) const { return position_[static_cast<std::size_t>(cell)] != kAbsent; }
  std::int32_t top() const { return heap_.front(); }
  const Key& top_key() const { return keys_[static_cast<std::size_t>(heap_.front())]; }
  const Key& key(std::int32_t cell) const { return keys_[static_cast<std::size_t>(cell)]; }

  // Inserts the cell with `key`, or moves it to `key` when it is already in.
  void push(std::int32_t cell, const Key& key) {
    const std::size_t c = static_cast<std::size_t>(cell);
    if (position_[c] == kAbsent) {
      keys_[c] = key;
      position_[c] = static_cast<std::int32_t>(heap_.size());
      heap_.push_back(cell);
      up(heap_.size() - 1);
      return;
    }
    const bool smaller = key < keys_[c];
    keys_[c] = key;
    const std::size_t at = static_cast<std::size_t>(position_[c]);
    if (smaller)
      up(at);
    else
      down(at);
  }

  std::int32_t pop() {
    const std::int32_t cell = heap_.front();
    remove_at(0);
    return cell;
  }

  void remove(std::int32_t cell) {
    const std::int32_t at = position_[static_cast<std::size_t>(cell)];
    if (at != kAbsent) remove_at(static_cast<std::size_t>(at));
  }

  void clear() {
    for (std::int32_t cell : heap_) position_[static_cast<std::size_t>(cell)] = kAbsent;
    heap_.clear();
  }

 private:
  static constexpr std::int32_t kAbsent = -1;

  bool less(std::size_t a, std::size_t b) const {
    const std::int32_t ca = heap_[a], cb = heap_[b];
    const Key& ka = keys_[static_cast<std::size_t>(ca)];
    const Key& kb = keys_[static_cast<std::size_t>(cb)];
    if (ka < kb) return true;
    if (kb < ka) return false;
    return ca < cb;
  }
  void swap_at(std::size_t a, std::size_t b) {
    std::swap(heap_[a], heap_[b]);
    position_[static_cast<std::size_t>(heap_[a])] = static_cast<std::int32_t>(a);
    position_[static_cast<std::size_t>(heap_[b])] = static_cast<std::int32_t>(b);
  }
  void up(std::size_t at) {
    while (at > 0) {
      const std::size_t parent = (at - 1) / 2;
      if (!less(at, parent)) break;
      swap_at(at, parent);
      at = parent;
    }
  }
  void down(std::size_t at) {
    for (;;) {
      const std::size_t left = 2 * at + 1, right = left + 1;
      std::size_t smallest = at;
      if (left < heap_.size() && less(left, smallest)) smallest = left;
      if (right < heap_.size() && less(right, smallest)) smallest = right;
      if (smallest == at) break;
      swap_at(at, smallest);
      at = smallest;
    }
  }
  void remove_at(std::size_t at) {
    const std::size_t last = heap_.size() - 1;
    position_[static_cast<std::size_t>(heap_[at])] = kAbsent;
    if (at != last) {
      heap_[at] = heap_[last];
      position_[static_cast<std::size_t>(heap_[at])] = static_cast<std::int32_t>(at);
    }
    heap_.pop_back();
    if (at < heap_.size()) {
      up(at);
      down(at);
    }
  }

  std::vector<std::int32_t> position_;  // per cell: index in heap_, or kAbsent
  std::vector<Key> keys_;               // per cell
  std::vector<std::int32_t> heap_;
};

}  // namespace fuzzynav::nav::detail
