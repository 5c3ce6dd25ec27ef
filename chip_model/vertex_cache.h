// The post-transform vertex cache of an index-driven fetch (issue 5): a FIFO
// of `entries` transformed vertices, looked up by index. A miss inserts the
// vertex and, when the cache is full, evicts the oldest insertion; a hit
// changes nothing (FIFO, not LRU: a hit does not refresh the entry). So a
// vertex inserted by miss m is resident until miss m + entries evicts it.
// The cache starts empty at each draw (its indices name the draw's vertices).
//
// Where it stops being accurate: lookups take no time of their own here;
// the fetch stage is charged for the vertex a miss re-reads, not for the
// index compare (cycle_model.h).
#ifndef VPSIM_CHIP_MODEL_VERTEX_CACHE_H_
#define VPSIM_CHIP_MODEL_VERTEX_CACHE_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace vpsim {

class VertexCache {
 public:
  explicit VertexCache(int entries);  // entries >= 1 (CHECKed)
  // True on a hit. A miss inserts `index`.
  bool Access(uint32_t index);
  void Clear();
  // Vertices resident now: min(misses so far, entries).
  size_t size() const;
  bool empty() const { return misses_ == 0; }
  bool full() const { return size() == entries_; }
  size_t capacity() const { return entries_; }
  uint64_t hits() const { return hits_; }
  uint64_t misses() const { return misses_; }

 private:
  static constexpr uint64_t kNever = ~uint64_t(0);
  size_t entries_;
  uint64_t hits_ = 0;
  uint64_t misses_ = 0;
  // Per index, the miss count just after its insertion (kNever: never).
  std::vector<uint64_t> inserted_at_;
};

struct VertexCacheCounts {
  uint64_t hits = 0;
  uint64_t misses = 0;
};
// The counts of one draw's indices through a fresh cache.
VertexCacheCounts CountVertexCache(std::span<const uint32_t> indices, int entries);

}  // namespace vpsim

#endif  // VPSIM_CHIP_MODEL_VERTEX_CACHE_H_
