#include "connect2d/boundary.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include "connect2d/predicates.hpp"

namespace connect2d {

using HalfEdge = Triangulation::HalfEdge;

Boundary::Boundary(const Triangulation& t, const std::vector<Point>& points, std::vector<std::uint8_t> inside,
                   const BoundaryComplex* complex)
    : t_(&t),
      points_(&points),
      complex_(complex),
      inside_(std::move(inside)),
      runs_(t.vertex_count(), 0),
      wires_(t.vertex_count(), 0) {
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  for (HalfEdge h = 0; h < half_edges; ++h) {
    const std::uint32_t tri = Triangulation::triangle_of(h);
    // Triangle `tri` starts a run at origin(h) when the triangle clockwise of it (across h) is not inside.
    if (inside_[tri] && !inside_or_false(t.twin_of(h))) ++runs_[t.origin(h)];
    const HalfEdge o = t.twin_of(h);
    if ((o == Triangulation::none || h < o) && is_wire(h)) {
      ++wires_[t.origin(h)];
      ++wires_[t.target(h)];
    }
  }
  for (auto f : inside_) inside_count_ += f != 0;
}

double Boundary::edge_length(HalfEdge h) const {
  return distance((*points_)[t_->origin(h)], (*points_)[t_->target(h)]);
}

// delta_length() and toggle() take the corners of `tri` from its triple: half-edge base + k runs
// from corner k to corner k + 1 (mod 3), which spares the index arithmetic of origin() and target()
// on each of them (both run once per triangle the stages look at).
double Boundary::delta_length(std::uint32_t tri) const {
  const std::array<Index, 3>& v = t_->triangles[tri];
  const auto base = 3 * static_cast<HalfEdge>(tri);
  std::array<double, 3> terms{};
  for (std::size_t k = 0; k < 3; ++k) {
    const double len = distance((*points_)[v[k]], (*points_)[v[k == 2 ? 0 : k + 1]]);
    terms[k] = on_boundary(base + static_cast<HalfEdge>(k)) ? -len : len;
  }
  // Summed in an order that does not depend on which corner the engine listed first, so that equal
  // triangulations give bit-identical keys: ascending, by three compare-exchanges (equal terms are
  // interchangeable, so any sort gives the same sum).
  auto order = [&](std::size_t i, std::size_t j) {
    if (terms[j] < terms[i]) std::swap(terms[i], terms[j]);
  };
  order(0, 1);
  order(1, 2);
  order(0, 1);
  return (terms[0] + terms[1]) + terms[2];
}

void Boundary::toggle(std::uint32_t tri, bool add) {
  const std::array<Index, 3> v = t_->triangles[tri];
  const auto base = 3 * static_cast<HalfEdge>(tri);
  auto next = [](std::size_t k) { return k == 2 ? std::size_t{0} : k + 1; };
  // The wire edges of tri (see is_wire) at its corners: taken off before the toggle, counted again
  // after it (adding tri ends a wire edge of it; removing it may leave a BC0 edge with nothing
  // inside on either side).
  auto count_wires = [&](bool counted) {
    if (complex_ == nullptr) return;
    for (std::size_t k = 0; k < 3; ++k) {
      if (!is_wire(base + static_cast<HalfEdge>(k))) continue;
      for (const Index corner : {v[k], v[next(k)]}) {
        if (counted) {
          ++wires_[corner];
        } else {
          --wires_[corner];
        }
      }
    }
  };
  count_wires(false);
  for (std::size_t k = 0; k < 3; ++k) {
    // out leaves corner k on the clockwise side of tri, in enters it on the counter-clockwise side.
    const HalfEdge out = base + static_cast<HalfEdge>(k);
    const HalfEdge in = base + static_cast<HalfEdge>(k == 0 ? 2 : k - 1);
    const bool before = inside_or_false(t_->twin_of(out));  // the triangle clockwise of tri
    const bool after = inside_or_false(t_->twin_of(in));    // the triangle counter-clockwise of tri
    std::uint32_t& runs = runs_[v[k]];
    // tri starts a run when `before` is outside; `after` starts one exactly when tri is outside.
    if (add) {
      runs = runs + (before ? 0u : 1u) - (after ? 1u : 0u);
    } else {
      runs = runs + (after ? 1u : 0u) - (before ? 0u : 1u);
    }
  }
  inside_[tri] = add ? 1 : 0;
  inside_count_ = add ? inside_count_ + 1 : inside_count_ - 1;
  count_wires(true);
}

void Boundary::add(std::uint32_t tri) {
  if (!inside_[tri]) toggle(tri, true);
}

void Boundary::remove(std::uint32_t tri) {
  if (inside_[tri]) toggle(tri, false);
}

void Boundary::forget_complex() {
  if (complex_ == nullptr) return;
  complex_ = nullptr;
  std::fill(wires_.begin(), wires_.end(), 0u);
}

std::vector<Edge> Boundary::edges() const {
  std::vector<Edge> out;
  const auto half_edges = static_cast<HalfEdge>(t_->twin.size());
  for (HalfEdge h = 0; h < half_edges; ++h) {
    const HalfEdge o = t_->twin_of(h);
    if ((o == Triangulation::none || h < o) && on_boundary(h)) {
      const Index a = t_->origin(h), b = t_->target(h);
      out.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(out.begin(), out.end(), [](const Edge& l, const Edge& r) {
    return l.a != r.a ? l.a < r.a : l.b < r.b;
  });
  return out;
}

std::vector<Curve> Boundary::loops() const {
  // Boundary half-edges with the inside on their left are the half-edges of inside triangles whose
  // twin is not inside. On a manifold boundary each vertex has exactly one of them leaving it.
  // The walk keeps only the target of that half-edge per vertex, and marks a vertex visited by
  // pointing it at itself: one array read per step of a walk that jumps across the whole input.
  constexpr Index off = std::numeric_limits<Index>::max();  // not on the boundary
  const auto half_edges = static_cast<HalfEdge>(t_->twin.size());
  std::vector<Index> next(t_->vertex_count(), off);
  for (HalfEdge h = 0; h < half_edges; ++h) {
    if (inside_[Triangulation::triangle_of(h)] && !inside_or_false(t_->twin_of(h))) {
      next[t_->origin(h)] = t_->target(h);
    }
  }
  std::vector<Curve> curves;
  for (Index start = 0; start < next.size(); ++start) {
    if (next[start] == off || next[start] == start) continue;
    Curve curve;
    Index v = start;
    while (v != off && next[v] != v) {
      curve.indices.push_back(v);
      const Index w = next[v];
      next[v] = v;
      v = w;
    }
    curves.push_back(std::move(curve));
  }
  return curves;
}

}  // namespace connect2d
