#pragma once
// Stored results kept in memory for GET /api/jobs/{id}/result.
//
// A succeeded job's result never changes, so serving it from memory is always right; reading it
// from the store cost two queries (the job row, then the result's overflow pages) and two copies
// per request, which kept a 270 KB result at 0.06-0.12 of nginx's requests per second
// (bench/README.md). Entries are the exact bytes the store holds (identity and gzip forms), keyed
// by job id, evicted least recently used first when their total would pass the byte budget.
// Thread-safe; the bytes are shared and immutable: a response holds its entry alive while it is
// written (the event loop sends them straight from the entry, server/http_front.hpp).
#include <cstddef>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace scole::server {

struct ResultCacheStats {
  std::size_t entries = 0;
  std::size_t bytes = 0;
  std::size_t capacity_bytes = 0;
  std::uint64_t hits = 0, misses = 0, evictions = 0;
};

class ResultCache {
 public:
  // capacity_bytes 0 disables the cache (every get misses, put keeps nothing). An entry larger
  // than an eighth of the capacity is not kept: one huge result must not evict all the others.
  explicit ResultCache(std::size_t capacity_bytes) : capacity_(capacity_bytes) {}

  // The form (`gzip` or identity) of job `id`'s result, if held. count_miss false: a miss is
  // not counted (the caller goes on to a path that asks again: the event loop's prebuilt
  // response hands a miss to the handler, which counts it).
  std::shared_ptr<const std::string> get(const std::string& id, bool gzip, bool count_miss = true);
  void put(const std::string& id, bool gzip, std::string bytes);
  ResultCacheStats stats() const;

 private:
  using Key = std::string;  // id + '\n' + form
  struct Entry {
    std::shared_ptr<const std::string> bytes;
    std::list<Key>::iterator lru;
  };
  static Key key_of(const std::string& id, bool gzip) { return id + (gzip ? "\ngzip" : "\nidentity"); }
  void evict_to(std::size_t budget);

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::list<Key> lru_;  // front: most recently used
  std::unordered_map<Key, Entry> entries_;
  std::size_t bytes_ = 0;
  std::uint64_t hits_ = 0, misses_ = 0, evictions_ = 0;
};

}  // namespace scole::server
