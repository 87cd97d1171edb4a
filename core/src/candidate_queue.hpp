// A priority queue of triangles keyed by the change of boundary length, smallest first, with
// lazy invalidation: each triangle carries a stamp, and entries with an old stamp are skipped.
#pragma once

#include <cstdint>
#include <queue>
#include <vector>

namespace connect2d::detail {

class CandidateQueue {
 public:
  explicit CandidateQueue(std::size_t triangles) : stamp_(triangles, 0), queued_(triangles, 0) {}

  // Queues `tri` unless it already has a current entry (whose key is then still right, because
  // every change of a key goes through invalidate()).
  template <typename Key>
  void offer(std::uint32_t tri, Key&& key) {
    if (queued_[tri] == stamp_[tri] + 1) return;
    queued_[tri] = stamp_[tri] + 1;
    heap_.push({key(), tri, stamp_[tri]});
  }
  // Entries pushed for `tri` before this call will be skipped.
  void invalidate(std::uint32_t tri) { ++stamp_[tri]; }
  // Pops the smallest current entry; ties go to the lower triangle index. False when empty.
  bool pop(std::uint32_t& tri) {
    while (!heap_.empty()) {
      const Entry e = heap_.top();
      heap_.pop();
      if (e.stamp == stamp_[e.tri]) {
        tri = e.tri;
        ++stamp_[e.tri];  // one pop per push: duplicates of this entry are now stale
        return true;
      }
    }
    return false;
  }

 private:
  struct Entry {
    double delta;
    std::uint32_t tri;
    std::uint32_t stamp;
    bool operator<(const Entry& o) const {  // std::priority_queue keeps the largest on top
      return delta != o.delta ? delta > o.delta : tri > o.tri;
    }
  };
  std::priority_queue<Entry> heap_;
  std::vector<std::uint32_t> stamp_;
  std::vector<std::uint32_t> queued_;  // stamp + 1 of the entry in the heap, if any
};

}  // namespace connect2d::detail
