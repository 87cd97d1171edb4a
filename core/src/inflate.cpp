#include "connect2d/inflate.hpp"

#include <array>
#include <vector>

#include "candidate_queue.hpp"

namespace connect2d {

using HalfEdge = Triangulation::HalfEdge;

namespace {

bool touches_non_conforming(const Boundary& b, std::uint32_t tri) {
  const auto& v = b.triangulation().triangles[tri];
  return b.classify(v[0]) == VertexClass::non_conforming || b.classify(v[1]) == VertexClass::non_conforming ||
         b.classify(v[2]) == VertexClass::non_conforming;
}

}  // namespace

std::size_t inflate(Boundary& boundary) {
  const Triangulation& t = boundary.triangulation();
  detail::CandidateQueue queue(t);
  auto delta = [&](std::uint32_t tri) { return [&boundary, tri] { return boundary.delta_length(tri); }; };
  auto offer = [&](std::uint32_t tri) {
    if (!boundary.inside(tri) && touches_non_conforming(boundary, tri)) queue.offer(tri, delta(tri));
  };
  // All outside triangles around a vertex become candidates when it turns non-conforming.
  auto offer_fan = [&](Index v) {
    HalfEdge h = t.vertex_edge[v];
    const HalfEdge first = h;
    do {
      const std::uint32_t tri = Triangulation::triangle_of(h);
      if (!boundary.inside(tri)) queue.offer(tri, delta(tri));
      h = t.next_around(h);
    } while (h != Triangulation::none && h != first);
  };
  for (Index v = 0; v < t.vertex_count(); ++v) {
    if (boundary.classify(v) == VertexClass::non_conforming) offer_fan(v);
  }
  std::size_t added = 0;
  std::uint32_t tri = 0;
  while (queue.pop(tri)) {
    if (boundary.inside(tri) || !touches_non_conforming(boundary, tri)) continue;
    const auto corners = t.triangles[tri];
    std::array<bool, 3> was_nc{};
    for (std::size_t k = 0; k < 3; ++k) was_nc[k] = boundary.classify(corners[k]) == VertexClass::non_conforming;
    boundary.add(tri);
    ++added;
    // Neighbours across the edges of tri changed their length delta.
    for (HalfEdge k = 0; k < 3; ++k) {
      const HalfEdge o = t.twin_of(3 * static_cast<HalfEdge>(tri) + k);
      if (o != Triangulation::none) {
        const std::uint32_t n = Triangulation::triangle_of(o);
        queue.invalidate(n);
        offer(n);
      }
    }
    for (std::size_t k = 0; k < 3; ++k) {
      if (!was_nc[k] && boundary.classify(corners[k]) == VertexClass::non_conforming) offer_fan(corners[k]);
    }
  }
  return added;
}

std::size_t fill_holes(Boundary& boundary) {
  const Triangulation& t = boundary.triangulation();
  const std::size_t triangles = t.triangle_count();
  std::vector<std::uint8_t> exterior(triangles, 0);
  std::vector<std::uint32_t> stack;
  for (std::uint32_t tri = 0; tri < triangles; ++tri) {
    if (boundary.inside(tri)) continue;
    bool hull = false;
    for (HalfEdge k = 0; k < 3; ++k) hull |= t.twin_of(3 * static_cast<HalfEdge>(tri) + k) == Triangulation::none;
    if (hull) {
      exterior[tri] = 1;
      stack.push_back(tri);
    }
  }
  while (!stack.empty()) {
    const std::uint32_t tri = stack.back();
    stack.pop_back();
    for (HalfEdge k = 0; k < 3; ++k) {
      const HalfEdge o = t.twin_of(3 * static_cast<HalfEdge>(tri) + k);
      if (o == Triangulation::none) continue;
      const std::uint32_t n = Triangulation::triangle_of(o);
      if (!boundary.inside(n) && !exterior[n]) {
        exterior[n] = 1;
        stack.push_back(n);
      }
    }
  }
  std::size_t filled = 0;
  for (std::uint32_t tri = 0; tri < triangles; ++tri) {
    if (!boundary.inside(tri) && !exterior[tri]) {
      boundary.add(tri);
      ++filled;
    }
  }
  return filled;
}

}  // namespace connect2d
