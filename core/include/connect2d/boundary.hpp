// The enclosing boundary B_e as the set of triangles T(B_e) inside it, shared by stages 3 to 5.
//
// Each vertex keeps the number of its umbrellas incrementally: the inside triangles around it that
// start a run counter-clockwise, plus, while inflating, the BC0 edges at it that have no inside
// triangle on either side (they are traversed twice by B_e). Toggling a triangle updates its three
// vertices in O(1), so no stage rescans the fan of a high-degree vertex.
#pragma once

#include <cstdint>
#include <vector>

#include "connect2d/boundary_complex.hpp"
#include "connect2d/triangulation.hpp"
#include "connect2d/types.hpp"

namespace connect2d {

enum class VertexClass : std::uint8_t {
  unused,          // not in the triangulation (a merged duplicate)
  interior,        // no umbrella: every triangle around it is inside
  manifold,        // exactly one umbrella
  non_conforming,  // two or more umbrellas
};

class Boundary {
 public:
  // `inside` holds one flag per triangle. With `complex`, its edges that have no inside triangle on
  // either side count as boundary edges traversed twice (needed while inflating).
  Boundary(const Triangulation& t, const std::vector<Point>& points, std::vector<std::uint8_t> inside,
           const BoundaryComplex* complex);

  const Triangulation& triangulation() const { return *t_; }
  bool inside(std::uint32_t tri) const { return inside_[tri] != 0; }
  bool on_boundary(Triangulation::HalfEdge h) const {
    const bool here = inside_[Triangulation::triangle_of(h)] != 0;
    const bool there = inside_or_false(t_->twin_of(h));
    return here != there || is_wire(h);
  }
  VertexClass classify(Index v) const {
    const Triangulation::HalfEdge h = t_->vertex_edge[v];
    if (h == Triangulation::none) return VertexClass::unused;
    const std::uint32_t u = umbrellas(v);
    if (u == 0) return inside_[Triangulation::triangle_of(h)] ? VertexClass::interior : VertexClass::unused;
    return u == 1 ? VertexClass::manifold : VertexClass::non_conforming;
  }
  // Without a complex every wire count is 0 (see forget_complex), and sculpturing, which asks for
  // a random vertex per triangle, is spared the second cache miss.
  std::uint32_t umbrellas(Index v) const { return complex_ == nullptr ? runs_[v] : runs_[v] + wires_[v]; }

  // Change of the boundary length if `tri` were toggled: its boundary edges leave B_e, the others join.
  double delta_length(std::uint32_t tri) const;
  void add(std::uint32_t tri);
  void remove(std::uint32_t tri);
  // Stops counting BC0 edges as boundary (once inflating has made B_e manifold there are none left).
  void forget_complex();

  std::size_t inside_count() const { return inside_count_; }
  const std::vector<std::uint8_t>& inside_flags() const { return inside_; }
  double edge_length(Triangulation::HalfEdge h) const;

  // Undirected boundary edges, each once.
  std::vector<Edge> edges() const;
  // The closed loops of a manifold boundary, interior on the left, each starting at its lowest index.
  std::vector<Curve> loops() const;

 private:
  // The accessors above and these two are defined here so that the stages' inner loops, which call
  // them a few times per triangle, inline them.
  bool inside_or_false(Triangulation::HalfEdge h) const {  // inside flag of the triangle of h, false for none
    return h != Triangulation::none && inside_[Triangulation::triangle_of(h)] != 0;
  }
  bool is_wire(Triangulation::HalfEdge h) const {
    return complex_ != nullptr && complex_->has(h) && !inside_[Triangulation::triangle_of(h)] &&
           !inside_or_false(t_->twin_of(h));
  }
  void toggle(std::uint32_t tri, bool add);

  const Triangulation* t_;
  const std::vector<Point>* points_;
  const BoundaryComplex* complex_;
  std::vector<std::uint8_t> inside_;
  std::vector<std::uint32_t> runs_;
  std::vector<std::uint32_t> wires_;
  std::size_t inside_count_ = 0;
};

}  // namespace connect2d
