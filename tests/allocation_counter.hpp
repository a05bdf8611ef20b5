// SPDX-License-Identifier: GPL-3.0-or-later
// Counting heap allocations in a test: this header REPLACES the global operator new and delete
// (every form: plain, array, nothrow, sized, and the C++17 aligned ones), so include it in exactly
// one source file of a test executable of its own (the replacement would disturb other tests).
//
//   const long n = fuzzynav::test::allocations_during([&] { work(); });
//
// Counting is off outside allocations_during; the memory comes from malloc / aligned_alloc.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace fuzzynav::test {
namespace allocation_counter_detail {
inline std::atomic<long> allocations{0};
inline std::atomic<bool> counting{false};

inline void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}

inline void* allocate(std::size_t size) {
  count();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

inline void* allocate_aligned(std::size_t size, std::align_val_t align) {
  count();
  const std::size_t alignment = static_cast<std::size_t>(align);
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t rounded = ((size == 0 ? 1 : size) + alignment - 1) / alignment * alignment;
  if (void* p = std::aligned_alloc(alignment, rounded)) return p;
  throw std::bad_alloc();
}

// Out of line on purpose: when g++ inlines both a replaced operator new and a delete that calls
// free() directly, -Wmismatched-new-delete (an error with -Werror) reports the pair, though
// malloc/aligned_alloc memory is exactly what free() releases.
[[gnu::noinline]] inline void release(void* p) noexcept { std::free(p); }

template <typename Allocate>
void* no_throw(Allocate&& allocate) noexcept {
  try {
    return allocate();
  } catch (...) {
    return nullptr;
  }
}
}  // namespace allocation_counter_detail

// The number of allocations `work()` makes (on any thread while it runs).
template <typename Work>
long allocations_during(Work&& work) {
  using namespace allocation_counter_detail;
  allocations = 0;
  counting = true;
  work();
  counting = false;
  return allocations.load();
}

}  // namespace fuzzynav::test

// NOLINTBEGIN: the replaceable global allocation functions ([new.delete]).
void* operator new(std::size_t size) { return fuzzynav::test::allocation_counter_detail::allocate(size); }
void* operator new[](std::size_t size) { return fuzzynav::test::allocation_counter_detail::allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return fuzzynav::test::allocation_counter_detail::no_throw(
      [&] { return fuzzynav::test::allocation_counter_detail::allocate(size); });
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return fuzzynav::test::allocation_counter_detail::no_throw(
      [&] { return fuzzynav::test::allocation_counter_detail::allocate(size); });
}
void* operator new(std::size_t size, std::align_val_t align) {
  return fuzzynav::test::allocation_counter_detail::allocate_aligned(size, align);
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return fuzzynav::test::allocation_counter_detail::allocate_aligned(size, align);
}
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return fuzzynav::test::allocation_counter_detail::no_throw(
      [&] { return fuzzynav::test::allocation_counter_detail::allocate_aligned(size, align); });
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return fuzzynav::test::allocation_counter_detail::no_throw(
      [&] { return fuzzynav::test::allocation_counter_detail::allocate_aligned(size, align); });
}
void operator delete(void* p) noexcept { fuzzynav::test::allocation_counter_detail::release(p); }
void operator delete[](void* p) noexcept { fuzzynav::test::allocation_counter_detail::release(p); }
void operator delete(void* p, std::size_t) noexcept { fuzzynav::test::allocation_counter_detail::release(p); }
void operator delete[](void* p, std::size_t) noexcept {
  fuzzynav::test::allocation_counter_detail::release(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  fuzzynav::test::allocation_counter_detail::release(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  fuzzynav::test::allocation_counter_detail::release(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  fuzzynav::test::allocation_counter_detail::release(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  fuzzynav::test::allocation_counter_detail::release(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  fuzzynav::test::allocation_counter_detail::release(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  fuzzynav::test::allocation_counter_detail::release(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  fuzzynav::test::allocation_counter_detail::release(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  fuzzynav::test::allocation_counter_detail::release(p);
}
// NOLINTEND
