#pragma once
// The engine's one parallel loop: independent items of a computation (a stability sweep's roll
// angles, a maneuver's gravity-stiffness table) on worker threads, the calling thread included.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

#include "engine/common/thread_budget.hpp"

namespace scole {

// f(i) for i in [0, n) on up to `threads` threads (0: one per core), the calling thread
// included; `progress(done)` runs on the calling thread only, before each item it takes (it may
// throw, e.g. Cancelled: the others stop after their current item). Results go by index, so
// nothing depends on the scheduling; an item's exception is rethrown after all threads stopped,
// the lowest index's first (the one a serial loop would have thrown: items are taken in order).
// The threads beyond the calling one come from the machine's budget (thread_budget.hpp): fewer,
// or none, while other jobs' loops hold the cores.
template <class F, class P>
void parallel_for(int n, int threads, const F& f, const P& progress) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min(threads, n));
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::vector<std::exception_ptr> errors(n);
  auto take = [&](int& i) { return !stop.load() && (i = next.fetch_add(1)) < n; };
  auto run = [&](int i) {
    try {
      f(i);
    } catch (...) {
      errors[i] = std::current_exception();
      stop = true;
    }
    done.fetch_add(1);
  };
  struct Tokens {  // back to the budget however the loop ends
    int held;
    ~Tokens() { thread_budget::give_back(held); }
  } tokens{thread_budget::take(threads - 1)};
  std::vector<std::thread> pool;
  const auto worker = [&] {
    for (int i; take(i);) run(i);
  };
  // A thread for a token taken (false: none could start; its token goes back with the rest at the end).
  const auto add_thread = [&] {
    try {
      pool.emplace_back(worker);
      return true;
    } catch (const std::system_error&) {  // no more threads (e.g. a job's address-space limit): fewer,
      return false;                        // down to the calling thread alone
    }
  };
  for (int t = 0; t < tokens.held; ++t)
    if (!add_thread()) break;
  // Tokens that other loops give back while this one runs are taken up (at most every few ms):
  // a long loop that started while the cores were busy does not run alone to its end.
  using Clock = std::chrono::steady_clock;
  auto next_look = Clock::now() + std::chrono::milliseconds(5);
  const auto take_up_freed_tokens = [&] {
    if (static_cast<int>(pool.size()) >= threads - 1 || next.load() >= n - 1 || Clock::now() < next_look) return;
    next_look = Clock::now() + std::chrono::milliseconds(5);
    if (thread_budget::take(1) != 1) return;
    ++tokens.held;
    if (!add_thread()) next_look = Clock::time_point::max();
  };
  std::exception_ptr caller_error;
  try {
    for (int i; (progress(done.load()), take(i));) {
      run(i);
      take_up_freed_tokens();
    }
  } catch (...) {
    caller_error = std::current_exception();
    stop = true;
  }
  for (std::thread& t : pool) t.join();
  if (caller_error) std::rethrow_exception(caller_error);
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace scole
