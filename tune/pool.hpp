// SPDX-License-Identifier: GPL-3.0-or-later
// A fixed set of worker threads for the objectives' parallel loops (--jobs). `for_each(count,
// work)` calls work(i, worker) for every i in [0, count) on the workers and the calling thread
// and returns when all are done; indices are handed out in increasing order. Results must be
// written by index (never accumulated in completion order), which keeps every result
// independent of the thread count. The first exception a work item throws is rethrown by
// for_each once the items under way have finished (no new item starts).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace fuzzynav::tune {

class Pool {
 public:
  // `threads` in total, the calling thread included (at least 1).
  explicit Pool(unsigned threads);
  ~Pool();
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1; }
  void for_each(std::size_t count, const std::function<void(std::size_t index, unsigned worker)>& work);

 private:
  void work_loop(unsigned worker);
  void drain(unsigned worker);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t, unsigned)>* work_ = nullptr;
  std::size_t count_ = 0, next_ = 0, finished_ = 0;
  std::size_t generation_ = 0;
  unsigned busy_ = 0;
  bool stop_ = false;
  std::exception_ptr failure_;
};

}  // namespace fuzzynav::tune
