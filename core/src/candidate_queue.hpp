// A priority queue of triangles keyed by the change of boundary length, smallest first, with
// lazy invalidation: each triangle carries a stamp, and entries with an old stamp are skipped.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <queue>
#include <vector>

#include "connect2d/triangulation.hpp"

namespace connect2d::detail {

class CandidateQueue {
 public:
  // Equal keys are ordered by the triangles' vertex indices, not by their numbering, so that every
  // engine that produces the same triangulation gets the same order.
  explicit CandidateQueue(const Triangulation& t)
      : heap_(Later{&t}), stamp_(t.triangle_count(), 0), queued_(t.triangle_count(), 0) {}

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
  // Pops the smallest current entry; ties go to the triangle with the lower sorted vertices.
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
  };
  struct Later {  // std::priority_queue keeps the largest on top: "larger" is popped later
    const Triangulation* t;
    static std::array<Index, 3> sorted(std::array<Index, 3> v) {
      std::sort(v.begin(), v.end());
      return v;
    }
    bool operator()(const Entry& a, const Entry& b) const {
      if (a.delta != b.delta) return a.delta > b.delta;
      if (a.tri == b.tri) return false;
      return sorted(t->triangles[a.tri]) > sorted(t->triangles[b.tri]);
    }
  };
  std::priority_queue<Entry, std::vector<Entry>, Later> heap_;
  std::vector<std::uint32_t> stamp_;
  std::vector<std::uint32_t> queued_;  // stamp + 1 of the entry in the heap, if any
};

}  // namespace connect2d::detail
