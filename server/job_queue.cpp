#include "server/job_queue.hpp"

#include <algorithm>

namespace scole::server {

bool JobQueue::reserve() {
  std::lock_guard lock(mutex_);
  if (closed_ || ids_.size() + reserved_ >= capacity_) return false;
  ++reserved_;
  return true;
}

void JobQueue::push_reserved(const std::string& id) {
  {
    std::lock_guard lock(mutex_);
    if (reserved_ > 0) --reserved_;
    ids_.push_back(id);
  }
  cv_.notify_one();
}

void JobQueue::release_reservation() {
  std::lock_guard lock(mutex_);
  if (reserved_ > 0) --reserved_;
}

void JobQueue::push_unbounded(const std::string& id) {
  {
    std::lock_guard lock(mutex_);
    ids_.push_back(id);
  }
  cv_.notify_one();
}

bool JobQueue::remove(const std::string& id) {
  std::lock_guard lock(mutex_);
  auto it = std::find(ids_.begin(), ids_.end(), id);
  if (it == ids_.end()) return false;
  ids_.erase(it);
  return true;
}

std::optional<std::string> JobQueue::pop() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return closed_ || !ids_.empty(); });
  if (closed_) return std::nullopt;
  std::string id = std::move(ids_.front());
  ids_.pop_front();
  return id;
}

void JobQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  cv_.notify_all();
}

std::size_t JobQueue::depth() const {
  std::lock_guard lock(mutex_);
  return ids_.size() + reserved_;
}

}  // namespace scole::server
