// SPDX-License-Identifier: GPL-3.0-or-later
// A binary min-heap over the cells of a grid, each cell in it at most once, with its key
// changed in place (decrease or increase) and removal: the open lists of the distance map and
// of D* Lite. The keys live in the heap's entries (only the cells' positions are per cell, so a
// large grid touches 4 bytes per cell); capacity for every cell is reserved once: nothing
// allocates after construction. Ties are broken by the cell index, so the order of pops depends
// only on keys and cells.
#pragma once

#include <cstdint>
#include <vector>

namespace fuzzynav::nav::detail {

template <class Key>
class IndexedHeap {
 public:
  explicit IndexedHeap(std::size_t cells) : position_(cells, kAbsent) { heap_.reserve(cells); }

  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  bool contains(std::int32_t cell) const { return position_[static_cast<std::size_t>(cell)] != kAbsent; }
  std::int32_t top() const { return heap_.front().cell; }
  const Key& top_key() const { return heap_.front().key; }
  // The key of a cell in the heap.
  const Key& key(std::int32_t cell) const {
    return heap_[static_cast<std::size_t>(position_[static_cast<std::size_t>(cell)])].key;
  }

  // Inserts the cell with `key`, or moves it to `key` when it is already in.
  void push(std::int32_t cell, const Key& key) {
    const std::size_t c = static_cast<std::size_t>(cell);
    if (position_[c] == kAbsent) {
      position_[c] = static_cast<std::int32_t>(heap_.size());
      heap_.push_back({key, cell});
      up(heap_.size() - 1);
      return;
    }
    const std::size_t at = static_cast<std::size_t>(position_[c]);
    const bool smaller = key < heap_[at].key;
    heap_[at].key = key;
    if (smaller)
      up(at);
    else
      down(at);
  }

  std::int32_t pop() {
    const std::int32_t cell = heap_.front().cell;
    remove_at(0);
    return cell;
  }

  void remove(std::int32_t cell) {
    const std::int32_t at = position_[static_cast<std::size_t>(cell)];
    if (at != kAbsent) remove_at(static_cast<std::size_t>(at));
  }

  void clear() {
    for (const Entry& e : heap_) position_[static_cast<std::size_t>(e.cell)] = kAbsent;
    heap_.clear();
  }

 private:
  static constexpr std::int32_t kAbsent = -1;
  struct Entry {
    Key key;
    std::int32_t cell;
  };

  bool less(std::size_t a, std::size_t b) const {
    const Entry& ea = heap_[a];
    const Entry& eb = heap_[b];
    if (ea.key < eb.key) return true;
    if (eb.key < ea.key) return false;
    return ea.cell < eb.cell;
  }
  void place(std::size_t at, const Entry& entry) {
    heap_[at] = entry;
    position_[static_cast<std::size_t>(entry.cell)] = static_cast<std::int32_t>(at);
  }
  void up(std::size_t at) {
    while (at > 0) {
      const std::size_t parent = (at - 1) / 2;
      if (!less(at, parent)) break;
      const Entry moving = heap_[at];
      place(at, heap_[parent]);
      place(parent, moving);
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
      const Entry moving = heap_[at];
      place(at, heap_[smallest]);
      place(smallest, moving);
      at = smallest;
    }
  }
  void remove_at(std::size_t at) {
    const std::size_t last = heap_.size() - 1;
    position_[static_cast<std::size_t>(heap_[at].cell)] = kAbsent;
    if (at != last) place(at, heap_[last]);
    heap_.pop_back();
    if (at < heap_.size()) {
      up(at);
      down(at);
    }
  }

  std::vector<std::int32_t> position_;  // per cell: index in heap_, or kAbsent
  std::vector<Entry> heap_;
};

}  // namespace fuzzynav::nav::detail
