#include "server/result_cache.hpp"

namespace scole::server {

std::shared_ptr<const std::string> ResultCache::get(const std::string& id, bool gzip, bool count_miss) {
  const Key key = key_of(id, gzip);
  std::lock_guard lock(mutex_);
  auto it = entries_.find(key);
  if (it == entries_.end()) {
    if (count_miss) ++misses_;
    return nullptr;
  }
  ++hits_;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  return it->second.bytes;
}

void ResultCache::put(const std::string& id, bool gzip, std::string bytes) {
  if (capacity_ == 0 || bytes.size() > capacity_ / 8) return;
  auto shared = std::make_shared<const std::string>(std::move(bytes));
  std::lock_guard lock(mutex_);
  const Key key = key_of(id, gzip);
  if (entries_.count(key)) return;  // another request stored the same bytes first
  evict_to(capacity_ - shared->size());
  lru_.push_front(key);
  bytes_ += shared->size();
  entries_.emplace(key, Entry{std::move(shared), lru_.begin()});
}

void ResultCache::evict_to(std::size_t budget) {
  while (bytes_ > budget && !lru_.empty()) {
    auto it = entries_.find(lru_.back());
    bytes_ -= it->second.bytes->size();
    entries_.erase(it);
    lru_.pop_back();
    ++evictions_;
  }
}

ResultCacheStats ResultCache::stats() const {
  std::lock_guard lock(mutex_);
  return {entries_.size(), bytes_, capacity_, hits_, misses_, evictions_};
}

}  // namespace scole::server
