// The cv::Subdiv2D engine. This is the only file that sees OpenCV's subdivision.
//
// cv::Subdiv2D stores float coordinates and compares against absolute tolerances (FLT_EPSILON), so
// points are first mapped onto an integer grid of 2^24 cells per axis, centred on the origin and
// scaled by a power of two: integer and dyadic inputs (pixel coordinates) map exactly, its
// orientation tests on grid points are exact in double, and its vertex and on-edge tolerances can
// never merge distinct grid points. Points that share a grid cell are merged and reported.
// Its bounding triangle is placed far outside so that no convex-hull triangle is lost; the caller
// verifies the result in the original coordinates and falls back to CGAL when it does not hold.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <string>

#include "bounding_box.hpp"
#include "connect2d/delaunay.hpp"

namespace connect2d::detail {
namespace {

constexpr double grid_half = 8388608.0;  // 2^23: grid coordinates lie in [-2^23, 2^23]
// Half-size of cv::Subdiv2D's (integer) rectangle, 64 times the grid: its bounding triangle lies
// several times further out still, far enough that hull triangles of ordinary inputs survive.
constexpr int rect_half = 1 << 29;
constexpr int first_real_vertex = 4;         // 0 is unused, 1..3 are the bounding triangle

struct Grid {
  double cx = 0, cy = 0, scale = 1;
  cv::Point2f map(const Point& p) const {
    return {static_cast<float>(std::nearbyint((p.x - cx) * scale)),
            static_cast<float>(std::nearbyint((p.y - cy) * scale))};
  }
};

Grid make_grid(const std::vector<Point>& points, const std::vector<Index>& ids) {
  const Box box = bounding_box(points, ids);
  // Scale: the largest power of two that fits half the extent, plus a cell of slack, in 2^23.
  // Centre: the middle of the box rounded to a whole cell, so that points on a lattice of the cell
  // size (pixel coordinates, dyadic values) map to exact integers.
  Grid g;
  const double half = 0.5 * std::max(box.width(), box.height());
  int exponent = 0;
  std::frexp((grid_half - 2.0) / half, &exponent);  // = m * 2^exponent, m in [0.5, 1)
  g.scale = std::ldexp(1.0, exponent - 1);
  g.cx = std::nearbyint((0.5 * box.minx + 0.5 * box.maxx) * g.scale) / g.scale;
  g.cy = std::nearbyint((0.5 * box.miny + 0.5 * box.maxy) * g.scale) / g.scale;
  return g;
}

// Exposes which quad-edges are on cv::Subdiv2D's free list: their stale data must not be read.
class Subdivision : public cv::Subdiv2D {
 public:
  using cv::Subdiv2D::Subdiv2D;
  bool is_free(int edge) const { return qedges[static_cast<std::size_t>(edge >> 2)].isfree(); }
};

// Exact on grid points (integers below 2^24): every product fits in a double's 53 bits.
double grid_orient(const Point& a, const Point& b, const Point& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool inside_triangle(const Point& a, const Point& b, const Point& c, const Point& p) {
  return grid_orient(a, b, p) >= 0 && grid_orient(b, c, p) >= 0 && grid_orient(c, a, p) >= 0;
}

// cv::Subdiv2D loses convex-hull triangles whose circumcircle reaches its bounding triangle: the
// boundary then has notches. Fill them by clipping reflex boundary vertices (an ear on the outside)
// until the boundary is convex. Throws when a notch cannot be filled, so that the caller falls back.
void fill_hull_notches(Triangulation& t, const std::vector<Point>& grid, std::size_t vertex_count) {
  using HalfEdge = Triangulation::HalfEdge;
  constexpr HalfEdge none = Triangulation::none;
  std::vector<HalfEdge> out(vertex_count, none);  // boundary half-edge leaving a vertex
  std::vector<Index> boundary;
  const auto half_edges = static_cast<HalfEdge>(t.twin.size());
  for (HalfEdge h = 0; h < half_edges; ++h) {
    if (t.twin_of(h) == none) {
      out[t.origin(h)] = h;
      boundary.push_back(t.origin(h));
    }
  }
  std::vector<Index> prev(vertex_count, 0);
  for (Index v : boundary) prev[t.target(out[v])] = v;
  auto reflex = [&](Index b) {
    return grid_orient(grid[prev[b]], grid[b], grid[t.target(out[b])]) < 0;
  };
  std::vector<Index> work;
  for (Index v : boundary) {
    if (reflex(v)) work.push_back(v);
  }
  if (work.empty()) return;
  if (work.size() > 4096) throw Error(ErrorCode::triangulation_failed, "cv::Subdiv2D lost too many hull triangles");
  std::vector<std::uint8_t> on_boundary(vertex_count, 0);
  for (Index v : boundary) on_boundary[v] = 1;
  std::vector<Index> by_x(boundary);
  std::sort(by_x.begin(), by_x.end(), [&](Index l, Index r) { return grid[l].x < grid[r].x; });
  std::size_t stalled = 0;
  while (!work.empty()) {
    const Index b = work.back();
    work.pop_back();
    if (!on_boundary[b] || !reflex(b)) continue;
    const Index a = prev[b];
    const Index c = t.target(out[b]);
    // The ear (a, c, b) must not contain another boundary vertex; only those within its x range
    // can, found by binary search in the boundary sorted by x.
    bool empty = true;
    const double lo = std::min({grid[a].x, grid[b].x, grid[c].x});
    const double hi = std::max({grid[a].x, grid[b].x, grid[c].x});
    auto first = std::lower_bound(by_x.begin(), by_x.end(), lo, [&](Index v, double x) { return grid[v].x < x; });
    for (auto it = first; it != by_x.end() && grid[*it].x <= hi; ++it) {
      const Index v = *it;
      if (on_boundary[v] && v != a && v != b && v != c && inside_triangle(grid[a], grid[c], grid[b], grid[v])) {
        empty = false;
        break;
      }
    }
    if (!empty) {
      if (++stalled > work.size() + 1) throw Error(ErrorCode::triangulation_failed, "hull notch cannot be filled");
      work.insert(work.begin(), b);
      continue;
    }
    stalled = 0;
    const auto tri = static_cast<HalfEdge>(t.triangles.size());
    t.triangles.push_back({a, c, b});
    t.twin.insert(t.twin.end(), {none, out[b], out[a]});
    t.twin[static_cast<std::size_t>(out[b])] = 3 * tri + 1;
    t.twin[static_cast<std::size_t>(out[a])] = 3 * tri + 2;
    out[a] = 3 * tri;
    prev[c] = a;
    on_boundary[b] = 0;
    work.push_back(a);
    work.push_back(c);
  }
}

}  // namespace

void triangulate_subdiv2d(const std::vector<Point>& points, const std::vector<Index>& distinct,
                          std::uint64_t seed, Triangulation& out,
                          std::vector<std::pair<Index, Index>>& merged, std::vector<Point>& grid_points) {
  const Grid grid = make_grid(points, distinct);
  std::vector<cv::Point2f> mapped(points.size());
  for (Index i : distinct) mapped[i] = grid.map(points[i]);
  grid_points.assign(points.size(), Point{});
  for (Index i : distinct) grid_points[i] = {mapped[i].x, mapped[i].y};

  // Merge points that share a grid cell, keeping the lowest index.
  std::vector<Index> by_cell(distinct);
  std::sort(by_cell.begin(), by_cell.end(), [&](Index a, Index b) {
    const cv::Point2f &p = mapped[a], &q = mapped[b];
    if (p.x != q.x) return p.x < q.x;
    if (p.y != q.y) return p.y < q.y;
    return a < b;
  });
  std::vector<Index> kept;
  kept.reserve(by_cell.size());
  for (std::size_t i = 0; i < by_cell.size();) {
    std::size_t j = i + 1;
    while (j < by_cell.size() && mapped[by_cell[j]] == mapped[by_cell[i]]) {
      merged.emplace_back(by_cell[j], by_cell[i]);
      ++j;
    }
    kept.push_back(by_cell[i]);
    i = j;
  }
  std::vector<Index>().swap(by_cell);
  if (kept.size() < 3) throw Error(ErrorCode::triangulation_failed, "fewer than 3 points at grid precision");

  out.triangles.clear();
  // While cv::Subdiv2D is alive, twin[] holds for each of our half-edges the cv::Subdiv2D edge it
  // runs along; the subdivision is freed before neighbours are linked, to keep peak memory low.
  std::vector<Triangulation::HalfEdge>& along = out.twin;
  along.clear();
  {
    const std::vector<Index> order = brio_order(points, std::move(kept), seed);
    Subdivision subdiv(cv::Rect(-rect_half, -rect_half, 2 * rect_half, 2 * rect_half));
    std::vector<Index> input_of;  // cv::Subdiv2D vertex id -> input index
    input_of.reserve(order.size() + first_real_vertex);
    input_of.resize(first_real_vertex, 0);
    for (Index i : order) {
      const int id = subdiv.insert(mapped[i]);
      if (id != static_cast<int>(input_of.size())) {
        throw Error(ErrorCode::triangulation_failed, "cv::Subdiv2D merged or lost a point");
      }
      input_of.push_back(i);
    }
    std::vector<cv::Point2f>().swap(mapped);

    std::vector<int> leading;
    subdiv.getLeadingEdgeList(leading);
    out.triangles.reserve(2 * order.size());
    along.reserve(6 * order.size());
    int orientation = 0;
    for (int e0 : leading) {
      if (subdiv.is_free(e0)) continue;
      const int e1 = subdiv.getEdge(e0, cv::Subdiv2D::NEXT_AROUND_LEFT);
      const int e2 = subdiv.getEdge(e1, cv::Subdiv2D::NEXT_AROUND_LEFT);
      if (subdiv.getEdge(e2, cv::Subdiv2D::NEXT_AROUND_LEFT) != e0) continue;  // not a triangle
      const std::array<int, 3> v{subdiv.edgeOrg(e0), subdiv.edgeOrg(e1), subdiv.edgeOrg(e2)};
      if (*std::min_element(v.begin(), v.end()) < first_real_vertex) continue;  // touches the bounding triangle
      const std::array<Index, 3> c{input_of[static_cast<std::size_t>(v[0])], input_of[static_cast<std::size_t>(v[1])],
                                   input_of[static_cast<std::size_t>(v[2])]};
      const double area = grid_orient(grid_points[c[0]], grid_points[c[1]], grid_points[c[2]]);
      const int sign = (area > 0) - (area < 0);
      if (sign == 0) throw Error(ErrorCode::triangulation_failed, "cv::Subdiv2D produced a degenerate triangle");
      if (orientation == 0) orientation = sign;
      if (sign != orientation) throw Error(ErrorCode::triangulation_failed, "cv::Subdiv2D produced a folded triangle");
      if (orientation > 0) {
        out.triangles.push_back(c);
        along.insert(along.end(), {e0, e1, e2});
      } else {
        // Clockwise: reverse the vertex order. Our half-edge k then runs against cycle edge 2 - k.
        out.triangles.push_back({c[0], c[2], c[1]});
        along.insert(along.end(), {e2, e1, e0});
      }
    }
  }
  // Primal cv::Subdiv2D edges are 4q and 4q + 2 (its symEdge is e ^ 2): index them by e >> 1.
  Triangulation::HalfEdge max_edge = 0;
  for (auto e : along) max_edge = std::max(max_edge, e);
  std::vector<Triangulation::HalfEdge> half_edge_of(static_cast<std::size_t>(max_edge >> 1) + 2, Triangulation::none);
  for (std::size_t h = 0; h < along.size(); ++h) {
    half_edge_of[static_cast<std::size_t>(along[h] >> 1)] = static_cast<Triangulation::HalfEdge>(h);
  }
  for (auto& e : along) e = half_edge_of[static_cast<std::size_t>((e ^ 2) >> 1)];
  fill_hull_notches(out, grid_points, points.size());
}

}  // namespace connect2d::detail
