#include "chip_model/vertex_cache.h"

#include <algorithm>

#include "core/check.h"

namespace vpsim {

VertexCache::VertexCache(int entries) : entries_(size_t(std::max(entries, 1))) {
  VPSIM_CHECK(entries >= 1);
}

bool VertexCache::Access(uint32_t index) {
  if (index >= inserted_at_.size()) {
    inserted_at_.resize(std::max<size_t>(size_t(index) + 1, 2 * inserted_at_.size()), kNever);
  }
  uint64_t& at = inserted_at_[index];
  // Resident iff it missed within the last `entries_` misses.
  if (at != kNever && misses_ - at < entries_) {
    ++hits_;
    return true;
  }
  ++misses_;
  at = misses_;
  return false;
}

void VertexCache::Clear() {
  std::fill(inserted_at_.begin(), inserted_at_.end(), kNever);
  hits_ = misses_ = 0;
}

size_t VertexCache::size() const {
  return size_t(std::min<uint64_t>(misses_, entries_));
}

VertexCacheCounts CountVertexCache(std::span<const uint32_t> indices, int entries) {
  VertexCache cache(entries);
  for (uint32_t v : indices) cache.Access(v);
  return {cache.hits(), cache.misses()};
}

}  // namespace vpsim
