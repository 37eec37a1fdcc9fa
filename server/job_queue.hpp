#pragma once
// The bounded in-memory queue of job ids waiting for a worker. The ids are also "queued"
// rows in SQLite, so the queue can always be rebuilt from the store (start-up recovery).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

namespace scole::server {

class JobQueue {
 public:
  explicit JobQueue(std::size_t capacity) : capacity_(capacity) {}

  // Reserves a place (before the job is written to the store); false when full.
  bool reserve();
  // Fills a reserved place, or gives it back.
  void push_reserved(const std::string& id);
  void release_reservation();
  // Ignores the capacity (start-up recovery).
  void push_unbounded(const std::string& id);
  // Removes a queued id (cancelled before it started); true if it was there.
  bool remove(const std::string& id);
  // Blocks until an id is available or the queue is closed (then nullopt).
  std::optional<std::string> pop();
  void close();

  std::size_t depth() const;
  std::size_t capacity() const { return capacity_; }

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::string> ids_;
  std::size_t reserved_ = 0;
  bool closed_ = false;
};

}  // namespace scole::server
