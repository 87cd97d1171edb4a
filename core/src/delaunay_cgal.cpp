// The CGAL engine: Delaunay_triangulation_2 with exact predicates. Only this file sees CGAL.
#include "connect2d/delaunay.hpp"

#include <array>
#include <cstdint>

#include "huge_pages.hpp"
#include "splitmix.hpp"

#ifdef CONNECT2D_HAVE_CGAL
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#endif

namespace connect2d::detail {

#ifdef CONNECT2D_HAVE_CGAL
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<Index, Kernel>;
// A face's number in the output, none until it has one (CGAL leaves a plain int uninitialised).
struct FaceId {
  static constexpr std::int32_t none = -1;
  std::int32_t id = none;
};
using FaceBase = CGAL::Triangulation_face_base_with_info_2<FaceId, Kernel>;
using DataStructure = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, DataStructure>;

// Points already in spatial order put in the rounds of a biased randomised insertion order
// (Amenta, Choi and Rote), as CGAL's spatial sort does after shuffling: a point is in the last
// round with probability 3/4, in the one before with 3/16, and so on, seeded by its place; the
// rounds go in from the sparsest, each in the given order. Linear, where CGAL's sort takes about
// 190 ms for a million points. Inserting them in plain spatial order instead grows the
// triangulation from one end of a sampled curve, past a hull from which most of it is visible: a
// million dense curve samples took 58 s.
std::vector<Index> brio_rounds(const std::vector<Index>& items) {
  constexpr int rounds = 16;
  std::vector<std::uint8_t> round(items.size());
  std::array<std::size_t, rounds + 1> first{};
  for (std::size_t k = 0; k < items.size(); ++k) {
    const std::uint64_t r = SplitMix64{k}.next() | (std::uint64_t{1} << (2 * rounds - 1));
    // 2 trailing zero bits more for each round: a quarter of the points of the round before.
    round[k] = static_cast<std::uint8_t>(rounds - 1 - __builtin_ctzll(r) / 2);
    ++first[round[k] + 1];
  }
  for (int k = 0; k < rounds; ++k) first[k + 1] += first[k];
  std::vector<Index> out(items.size());
  for (std::size_t k = 0; k < items.size(); ++k) out[first[round[k]]++] = items[k];
  return out;
}

}  // namespace

void triangulate_cgal(const std::vector<Point>& points, const std::vector<Index>& distinct, bool presorted,
                      Triangulation& out) {
  Delaunay dt;
  Delaunay::Face_handle hint;
  auto insert = [&](const Kernel::Point_2& p, Index i) {
    const auto v = dt.insert(p, hint);
    v->info() = i;
    hint = v->face();
  };
  auto point = [&](Index i) { return Kernel::Point_2(points[i].x, points[i].y); };
  // While every point inserted so far is collinear the triangulation is one-dimensional, and CGAL
  // locates each new point by walking along the line: quadratic for long collinear runs (150,000
  // collinear points and one apex took 44 s). Three points that span the plane go in first (the
  // first point, the lexicographically largest, and the first point off their line), so that the
  // spatially ordered insertion of the rest walks in two dimensions from its last position.
  // Points inserted twice keep their vertex and index.
  if (distinct.size() >= 3) {
    const Index first = distinct[0];
    Index far = first;
    for (Index i : distinct) {
      if (CGAL::compare_xy(point(i), point(far)) == CGAL::LARGER) far = i;
    }
    for (Index i : distinct) {
      if (CGAL::orientation(point(first), point(far), point(i)) != CGAL::COLLINEAR) {
        for (Index seed : {first, far, i}) insert(point(seed), seed);
        break;
      }
    }
  }
  // The rest each located from the point before, as CGAL's range insertion does: points already
  // in spatial order in the rounds drawn from it, others in CGAL's spatial order (a Hilbert curve
  // with a multiscale start), for which the pairs themselves are sorted, not indices to them, so
  // that the sort reads memory in order.
  if (presorted) {
    for (Index i : brio_rounds(distinct)) insert(point(i), i);
  } else {
    std::vector<std::pair<Kernel::Point_2, Index>> input;
    reserve_on_huge_pages(input, distinct.size());
    for (Index i : distinct) input.emplace_back(point(i), i);
    using Traits = CGAL::Spatial_sort_traits_adapter_2<Kernel, CGAL::First_of_pair_property_map<
                                                                   std::pair<Kernel::Point_2, Index>>>;
    CGAL::spatial_sort(input.begin(), input.end(), Traits());
    for (const auto& [p, i] : input) insert(p, i);
  }
  // One pass over the faces: each finite face gets its number, and each edge whose other face is
  // numbered already links both half-edges (a face not yet reached, or an infinite one, has none).
  out.triangles.clear();
  out.twin.clear();
  reserve_on_huge_pages(out.triangles, dt.number_of_faces());
  reserve_on_huge_pages(out.twin, 3 * dt.number_of_faces());
  out.twin.assign(3 * dt.number_of_faces(), Triangulation::none);
  std::int32_t id = 0;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f, ++id) {
    f->info().id = id;
    out.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
    for (int k = 0; k < 3; ++k) {
      // Our half-edge k is (vertex k, vertex k+1), opposite CGAL's vertex k+2.
      const int opposite = (k + 2) % 3;
      const auto n = f->neighbor(opposite);
      if (n->info().id == FaceId::none) continue;
      const int mirror = dt.mirror_index(f, opposite);
      const Triangulation::HalfEdge h = 3 * id + k, o = 3 * n->info().id + (mirror + 1) % 3;
      out.twin[static_cast<std::size_t>(h)] = o;
      out.twin[static_cast<std::size_t>(o)] = h;
    }
  }
}
#else
void triangulate_cgal(const std::vector<Point>&, const std::vector<Index>&, bool, Triangulation&) {
  throw Error(ErrorCode::engine_unavailable, "this build has no CGAL engine (CONNECT2D_WITH_CGAL=OFF)");
}
#endif

}  // namespace connect2d::detail
