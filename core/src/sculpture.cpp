#include "connect2d/sculpture.hpp"

#include "candidate_queue.hpp"

namespace connect2d {

using HalfEdge = Triangulation::HalfEdge;

namespace {

// A sculpturing candidate is inside, has exactly one edge on B_e, and the vertex opposite that edge
// is interior: removing it exposes that vertex and keeps B_e manifold.
bool is_candidate(const Boundary& b, std::uint32_t tri) {
  if (!b.inside(tri)) return false;
  int on = 0;
  std::size_t edge = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    if (b.on_boundary(3 * static_cast<HalfEdge>(tri) + static_cast<HalfEdge>(k))) {
      ++on;
      edge = k;
    }
  }
  // Half-edge k of tri runs from corner k to corner k + 1; the corner opposite it is k + 2 (mod 3).
  // A corner of an inside triangle without umbrellas is interior (every triangle around it is
  // inside; at a hull vertex an inside triangle always starts a run), so the umbrella count alone
  // decides, without the vertex's other entries that classify() reads, each a cache miss on a
  // large input.
  return on == 1 && b.umbrellas(b.triangulation().triangles[tri][edge == 0 ? 2 : edge - 1]) == 0;
}

}  // namespace

std::size_t sculpture(Boundary& boundary) {
  const Triangulation& t = boundary.triangulation();
  detail::CandidateQueue queue(t);
  auto offer = [&](std::uint32_t tri) {
    if (is_candidate(boundary, tri)) queue.offer(tri, [&] { return boundary.delta_length(tri); });
  };
  for (std::uint32_t tri = 0; tri < t.triangle_count(); ++tri) offer(tri);
  std::size_t removed = 0;
  std::uint32_t tri = 0;
  while (queue.pop(tri)) {
    // Entries of triangles whose opposite vertex has since been exposed are skipped here.
    if (!is_candidate(boundary, tri)) continue;
    boundary.remove(tri);
    ++removed;
    for (HalfEdge k = 0; k < 3; ++k) {
      const HalfEdge o = t.twin_of(3 * static_cast<HalfEdge>(tri) + k);
      if (o == Triangulation::none) continue;
      const std::uint32_t n = Triangulation::triangle_of(o);
      queue.invalidate(n);
      offer(n);
    }
  }
  return removed;
}

}  // namespace connect2d
