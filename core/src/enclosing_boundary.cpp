#include "connect2d/enclosing_boundary.hpp"

#include <algorithm>
#include <limits>

namespace connect2d {

using HalfEdge = Triangulation::HalfEdge;

std::vector<std::uint8_t> enclosing_boundary(const Triangulation& t, const BoundaryComplex& bc, Mode mode) {
  // Regions: triangles connected across edges that are not in BC0. Region 0 is the exterior, entered
  // from every hull edge that is not in BC0 (Algorithm 2 carves exactly these triangles away).
  constexpr std::uint32_t unset = std::numeric_limits<std::uint32_t>::max();
  const std::size_t triangles = t.triangle_count();
  std::vector<std::uint32_t> region(triangles, unset);
  std::vector<std::uint32_t> stack;
  auto flood = [&](std::uint32_t seed, std::uint32_t label) {
    region[seed] = label;
    stack.push_back(seed);
    while (!stack.empty()) {
      const std::uint32_t tri = stack.back();
      stack.pop_back();
      for (HalfEdge k = 0; k < 3; ++k) {
        const HalfEdge h = 3 * static_cast<HalfEdge>(tri) + k;
        const HalfEdge o = t.twin_of(h);
        if (o == Triangulation::none || bc.has(h)) continue;
        const std::uint32_t next = Triangulation::triangle_of(o);
        if (region[next] == unset) {
          region[next] = label;
          stack.push_back(next);
        }
      }
    }
  };
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  for (HalfEdge h = 0; h < half_edges; ++h) {
    const std::uint32_t tri = Triangulation::triangle_of(h);
    if (t.twin_of(h) == Triangulation::none && !bc.has(h) && region[tri] == unset) flood(tri, 0);
  }
  std::uint32_t regions = 1;
  for (std::uint32_t tri = 0; tri < triangles; ++tri) {
    if (region[tri] == unset) flood(tri, regions++);
  }

  std::vector<std::uint8_t> inside(triangles, 0);
  if (mode == Mode::single) {
    for (std::uint32_t tri = 0; tri < triangles; ++tri) inside[tri] = region[tri] != 0;
    return inside;
  }

  // Mode::components: a breadth-first walk over regions from the exterior. Crossing an edge of the
  // cluster that encloses the current region stays at the same depth (another chamber of the same
  // shape); crossing any other cluster goes one level deeper. Odd depths are inside, even depths
  // are holes.
  struct Crossing {
    std::uint32_t from, to;
    Index cluster;
  };
  std::vector<Crossing> crossings;
  for (HalfEdge h = 0; h < half_edges; ++h) {
    if (!bc.has(h)) continue;
    const std::uint32_t here = region[Triangulation::triangle_of(h)];
    const HalfEdge o = t.twin_of(h);
    const std::uint32_t there = o == Triangulation::none ? 0 : region[Triangulation::triangle_of(o)];
    const Index cluster = bc.component[t.origin(h)];
    if (here != there) {
      crossings.push_back({here, there, cluster});
      if (o == Triangulation::none) crossings.push_back({there, here, cluster});
    }
  }
  std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) {
    return a.from != b.from ? a.from < b.from : (a.to != b.to ? a.to < b.to : a.cluster < b.cluster);
  });
  std::vector<std::size_t> first(regions + 1, 0);
  for (const Crossing& c : crossings) ++first[c.from + 1];
  for (std::uint32_t r = 0; r < regions; ++r) first[r + 1] += first[r];

  constexpr Index no_cluster = std::numeric_limits<Index>::max();
  std::vector<std::uint32_t> depth(regions, unset);
  std::vector<Index> owner(regions, no_cluster);
  std::vector<std::uint32_t> queue{0};
  depth[0] = 0;
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::uint32_t r = queue[q];
    for (std::size_t i = first[r]; i < first[r + 1]; ++i) {
      const Crossing& c = crossings[i];
      if (depth[c.to] != unset) continue;
      const bool same = c.cluster == owner[r];
      depth[c.to] = same ? depth[r] : depth[r] + 1;
      owner[c.to] = c.cluster;
      queue.push_back(c.to);
    }
  }
  for (std::uint32_t tri = 0; tri < triangles; ++tri) {
    const std::uint32_t d = depth[region[tri]];
    inside[tri] = d != unset && (d % 2) == 1;
  }
  return inside;
}

}  // namespace connect2d
