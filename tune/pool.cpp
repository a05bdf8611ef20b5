// SPDX-License-Identifier: GPL-3.0-or-later
#include "tune/pool.hpp"

#include <algorithm>
#include <utility>

namespace fuzzynav::tune {

Pool::Pool(unsigned threads) {
  for (unsigned w = 1; w < std::max(1u, threads); ++w) workers_.emplace_back([this, w] { work_loop(w); });
}

Pool::~Pool() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

// Takes items until none is left (or one failed); the mutex is not held while working.
void Pool::drain(unsigned worker) {
  std::unique_lock lock(mutex_);
  while (next_ < count_ && !failure_) {
    const std::size_t i = next_++;
    const auto* work = work_;
    lock.unlock();
    std::exception_ptr error;
    try {
      (*work)(i, worker);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error && !failure_) failure_ = error;
    ++finished_;
  }
}

void Pool::work_loop(unsigned worker) {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      ++busy_;
    }
    drain(worker);
    {
      const std::lock_guard lock(mutex_);
      --busy_;
    }
    done_.notify_all();
  }
}

void Pool::for_each(std::size_t count, const std::function<void(std::size_t, unsigned)>& work) {
  if (count == 0) return;
  {
    const std::lock_guard lock(mutex_);
    work_ = &work;
    count_ = count;
    next_ = 0;
    finished_ = 0;
    failure_ = nullptr;
    ++generation_;
  }
  if (count > 1) wake_.notify_all();
  drain(0);
  std::unique_lock lock(mutex_);
  // Every item handed out has finished, and no worker is still inside this round.
  done_.wait(lock, [&] { return (finished_ == next_ && (next_ == count_ || failure_)) && busy_ == 0; });
  work_ = nullptr;
  count_ = 0;
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
}

}  // namespace fuzzynav::tune
