#include "connect2d/smooth.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>
#include <utility>
#include <vector>

#include "cyclic_order.hpp"
#include "parallel.hpp"
#include "splitmix.hpp"

namespace connect2d {
namespace {

constexpr Index no_vertex = std::numeric_limits<Index>::max();

// The weights of the search, in squared radians: length per mean edge length of the given
// boundary, and each cycle beyond the first. Length keeps the sharp corners of a shape where its
// samples are dense (a shorter pair of edges against a smoother, longer one); the cycle cost lets
// the search split a zigzag into loops and join them again along the arms.
constexpr double length_weight = 3;
constexpr double cycle_cost = 3;
// Hot enough for a run to leave the repaired boundary's basin: from 3, about half the runs on the
// sparsest public set ended above the lowest reading they can reach, and from 6 the sparse spiral
// rows of the robustness tables read about 2% more of the area right.
constexpr double start_temperature = 6;
constexpr double end_temperature = 1e-3;
constexpr std::size_t steps_per_point = 8000;
// The mean squared turning per point from which a boundary is searched, and the factor by which
// the smooth reading must turn less to replace it. On the public eps-sampled sets the boundaries
// that need it turn 4.8 to 6.9 times as much as the smooth reading; all others at most 1.6 times.
constexpr double sparse_turning = 1;
constexpr double clear_change = 2.5;
// Annealing runs from the same start; their best is kept (one run misses the smooth reading now
// and then).
constexpr std::size_t smooth_runs = 2;
// Where two narrow parts meet, the energy can hardly tell the true reading, with its sharp corners,
// from a smoother one that runs a long edge past a point of the other part: on the public set
// complex_e1.2 the true reading is 2.73 above. That edge is not a Gabriel edge (the point lies in
// the circle over it as diameter); every true edge of the public noise-free sets is one (seen from
// every other point under at most 67 degrees). So a second, short annealing from the smooth reading
// counts gabriel_cost more for each edge that is not a Gabriel edge, and its reading is taken when
// it is at most near_energy above the smooth one in the energy without that cost. A cost in the
// first search instead loses most smooth readings of sparse spirals, whose arms come closer than
// their spacing: their true edges are often not Gabriel edges. Here, with a cost from 3 to 8 and a
// margin from 3 to 6, the public sets give the same results; with 5 and 4, 2 of the 27 sparse
// spiral cases of the robustness tables that take the smooth reading change (both were wrong, and
// stay so).
constexpr double gabriel_cost = 5;
constexpr double near_energy = 4;
// The second annealing starts cold from the smooth reading, so that it only moves near it, and takes
// an eighth of the first one's steps.
constexpr double near_temperature = 0.5;
constexpr std::size_t near_steps_per_point = 1000;

// atan2(y, x) for y >= 0 within 1.2e-5 radians (Abramowitz and Stegun 4.4.49 on [0, 1], then the
// octant): the search evaluates it up to 64,000 times per point, and needs no more precision.
double angle_of(double y, double x) {
  const double ax = std::abs(x);
  const bool steep = y > ax;
  const double z = steep ? ax / y : (ax > 0 ? y / ax : 0);
  const double z2 = z * z;
  double a = z * (0.9998660 + z2 * (-0.3302995 + z2 * (0.1801410 + z2 * (-0.0851330 + z2 * 0.0208351))));
  if (steep) a = 1.5707963267948966 - a;
  return x < 0 ? 3.141592653589793 - a : a;
}

// The squared turning angle at v from p to q, with `angle` for atan2 (on a y >= 0).
template <typename Angle>
double squared_turning_at(const Point& p, const Point& v, const Point& q, Angle angle) {
  const double ux = v.x - p.x, uy = v.y - p.y, wx = q.x - v.x, wy = q.y - v.y;
  const double a = angle(std::abs(ux * wy - uy * wx), ux * wx + uy * wy);
  return a * a;
}

double exact_angle(double y, double x) { return std::atan2(y, x); }

using detail::SplitMix64;

// In [0, n): the top 32 bits scaled, which needs no division in the annealing's inner loop.
std::uint32_t pick(SplitMix64& random, std::uint32_t n) {
  return static_cast<std::uint32_t>((random.next() >> 32) * n >> 32);
}

// Disjoint cycles covering the vertices 0..m-1, each stored as an array with the position of every
// vertex in it, so that the kind of an exchange is known in constant time.
class Cycles {
 public:
  explicit Cycles(std::vector<Index> first)
      : cycle_(first.size(), 0), pos_(first.size()), succ_(first.size()), pred_(first.size()) {
    cycles_.push_back(std::move(first));
    index(0);
    count_ = 1;
  }

  Index succ(Index v) const { return succ_[v]; }
  Index pred(Index v) const { return pred_[v]; }
  bool joined(Index a, Index b) const { return succ(a) == b || pred(a) == b; }
  // The neighbour of v other than w (w a neighbour of v).
  Index other(Index v, Index w) const { return succ(v) == w ? pred(v) : succ(v); }
  std::size_t count() const { return count_; }
  const std::vector<Index>& cycle_of(Index v) const { return cycles_[cycle_[v]]; }

  // How replacing edges a-b and c-d by a-c and b-d changes the number of cycles.
  int change(Index a, Index b, Index c, Index d) const {
    if (cycle_[a] != cycle_[c]) return -1;
    return (succ(a) == b) == (succ(c) == d) ? 0 : 1;
  }

  void exchange(Index a, Index b, Index c, Index d) {
    const bool forward_ab = succ(a) == b, forward_cd = succ(c) == d;
    if (cycle_[a] != cycle_[c]) {
      merge(a, b, c, d);
    } else if (forward_ab == forward_cd) {
      // a b .. c d becomes a c .. b d; b a .. d c becomes b d .. a c.
      if (forward_ab) {
        reverse(b, c);
      } else {
        reverse(a, d);
      }
    } else if (forward_ab) {
      split(b, d);  // a b .. d c ..: cycles b .. d and c .. a
    } else {
      split(a, c);  // b a .. c d ..: cycles a .. c and d .. b
    }
  }

 private:
  std::size_t span(Index from, Index to) const {
    const std::size_t len = cycles_[cycle_[from]].size();
    return (pos_[to] + len - pos_[from]) % len + 1;
  }

  // Reverses the path from `from` forward to `to`, or the rest of the cycle when that is shorter
  // (the same cycle read the other way round).
  void reverse(Index from, Index to) {
    std::vector<Index>& c = cycles_[cycle_[from]];
    const std::size_t len = c.size(), k = span(from, to);
    const std::size_t first = 2 * k > len ? (pos_[to] + 1) % len : pos_[from];
    const std::size_t count = 2 * k > len ? len - k : k;
    detail::reverse_cyclic(c, pos_, first, count);
    // The neighbours change along the reversed path and at its two ends.
    for (std::size_t s = 0, i = (first + len - 1) % len; s < count + 2; ++s, i = i + 1 == len ? 0 : i + 1) link(c, i);
  }

  void link(const std::vector<Index>& c, std::size_t i) {
    const std::size_t len = c.size();
    succ_[c[i]] = c[i + 1 == len ? 0 : i + 1];
    pred_[c[i]] = c[i == 0 ? len - 1 : i - 1];
  }

  // The path from `from` forward to `to` becomes a cycle of its own.
  void split(Index from, Index to) {
    const std::uint32_t old = cycle_[from];
    std::vector<Index> path, rest;
    const std::vector<Index>& c = cycles_[old];
    const std::size_t len = c.size(), k = span(from, to);
    path.reserve(k);
    rest.reserve(len - k);
    for (std::size_t s = 0, i = pos_[from]; s < len; ++s, i = i + 1 == len ? 0 : i + 1) {
      (s < k ? path : rest).push_back(c[i]);
    }
    cycles_[old] = std::move(rest);
    index(old);
    std::uint32_t id;
    if (!free_.empty()) {
      id = free_.back();
      free_.pop_back();
      cycles_[id] = std::move(path);
    } else {
      id = static_cast<std::uint32_t>(cycles_.size());
      cycles_.push_back(std::move(path));
    }
    index(id);
    ++count_;
  }

  // One cycle from a's and c's: a, away from b round to b, then d, away from c round to c.
  void merge(Index a, Index b, Index c, Index d) {
    const std::uint32_t first = cycle_[a], second = cycle_[c];
    std::vector<Index> joined;
    joined.reserve(cycles_[first].size() + cycles_[second].size());
    walk(a, b, joined);
    walk(d, c, joined);
    cycles_[first] = std::move(joined);
    cycles_[second].clear();
    free_.push_back(second);
    index(first);
    --count_;
  }

  // Appends the cycle of `from`, starting there and leaving away from its neighbour `last`, which
  // comes at the end.
  void walk(Index from, Index last, std::vector<Index>& out) const {
    const std::vector<Index>& c = cycles_[cycle_[from]];
    const std::size_t len = c.size();
    const bool backward = succ(from) == last;
    for (std::size_t s = 0, i = pos_[from]; s < len; ++s) {
      out.push_back(c[i]);
      i = backward ? (i == 0 ? len - 1 : i - 1) : (i + 1 == len ? 0 : i + 1);
    }
  }

  void index(std::uint32_t id) {
    const std::vector<Index>& c = cycles_[id];
    for (std::size_t i = 0; i < c.size(); ++i) {
      cycle_[c[i]] = id;
      pos_[c[i]] = static_cast<Index>(i);
      link(c, i);
    }
  }

  std::vector<std::vector<Index>> cycles_;
  std::vector<std::uint32_t> free_;
  std::vector<std::uint32_t> cycle_;
  std::vector<Index> pos_;
  std::vector<Index> succ_, pred_;  // the neighbours in each cycle's order, for constant-time steps
  std::size_t count_ = 0;
};

// The points of a boundary with local ids 0..m-1 in its order, and the Delaunay edges among them.
struct Graph {
  std::vector<Point> at;
  std::vector<std::uint32_t> first;  // the neighbours of v are neighbour[first[v]] .. neighbour[first[v + 1] - 1]
  std::vector<Index> neighbour;
  double per_length = 0;  // the weight of a unit of length
  // Empty, or the cost of each edge beyond its length, along `neighbour` (both ways round).
  std::vector<double> edge_cost;

  std::size_t size() const { return at.size(); }
  // Where b is among a's neighbours, or first[a + 1] when it is not one.
  std::uint32_t slot(Index a, Index b) const {
    const auto from = neighbour.begin() + first[a], to = neighbour.begin() + first[a + 1];
    return static_cast<std::uint32_t>(std::find(from, to, b) - neighbour.begin());
  }
  bool delaunay_edge(Index a, Index b) const { return slot(a, b) != first[a + 1]; }
  double cost(Index a, Index b) const { return edge_cost[slot(a, b)]; }
  double turning(Index v, Index p, Index q) const { return squared_turning_at(at[p], at[v], at[q], angle_of); }
  double energy(const std::vector<Index>& cycle) const {
    const std::size_t m = cycle.size();
    double sum = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const Index p = cycle[(i + m - 1) % m], v = cycle[i], q = cycle[(i + 1) % m];
      sum += turning(v, p, q) + per_length * distance(at[v], at[q]);
      if (!edge_cost.empty()) sum += cost(v, q);
    }
    return sum;
  }
};

// gabriel_cost for each edge a-b that is not a Gabriel edge: a point w sees it under more than a
// right angle. For a Delaunay edge, if any point does, one of the two opposite corners of its
// triangles does, and those are neighbours of both a and b.
std::vector<double> gabriel_costs(const Graph& g) {
  std::vector<double> cost(g.neighbour.size(), 0.0);
  for (Index a = 0; a < g.size(); ++a) {
    for (std::uint32_t s = g.first[a]; s < g.first[a + 1]; ++s) {
      const Index b = g.neighbour[s];
      const Point &pa = g.at[a], &pb = g.at[b];
      for (std::uint32_t k = g.first[a]; k < g.first[a + 1]; ++k) {
        const Index w = g.neighbour[k];
        if (w == b || !g.delaunay_edge(b, w)) continue;
        const Point& pw = g.at[w];
        if ((pa.x - pw.x) * (pb.x - pw.x) + (pa.y - pw.y) * (pb.y - pw.y) < 0) {
          cost[s] = gabriel_cost;
          break;
        }
      }
    }
  }
  return cost;
}

// One annealing run from the cycle `start` (local ids), from temperature `hottest` down in
// per_point steps per point: the single cycle of lowest energy it met.
std::vector<Index> anneal(const Graph& g, std::uint64_t seed, std::vector<Index> start, double hottest,
                          std::size_t per_point) {
  const std::size_t m = g.size();
  Cycles cycles(start);
  std::vector<double> turning(m);
  for (Index v = 0; v < m; ++v) turning[v] = g.turning(v, cycles.pred(v), cycles.succ(v));
  SplitMix64 random{seed};
  double energy = 0, best = 0;  // relative to the start
  std::vector<Index> best_cycle = std::move(start);
  const std::size_t steps = per_point * m;
  const double cooling = std::pow(end_temperature / hottest, 1.0 / static_cast<double>(steps));
  double temperature = hottest;
  for (std::size_t step = 0; step < steps; ++step, temperature *= cooling) {
    // Edges a-b and c-d give way to a-c and b-d, with a-c a Delaunay edge at a.
    const Index a = pick(random, static_cast<std::uint32_t>(m));
    const Index b = random.next() & 1 ? cycles.succ(a) : cycles.pred(a);
    const std::uint32_t degree = g.first[a + 1] - g.first[a];
    const std::uint32_t ac = g.first[a] + pick(random, degree);
    const Index c = g.neighbour[ac];
    if (c == b || cycles.joined(a, c)) continue;
    const Index d = random.next() & 1 ? cycles.succ(c) : cycles.pred(c);
    if (d == a || d == b || cycles.joined(b, d)) continue;
    const std::uint32_t bd = g.slot(b, d);
    if (bd == g.first[b + 1]) continue;
    const double ta = g.turning(a, cycles.other(a, b), c), tb = g.turning(b, cycles.other(b, a), d);
    const double tc = g.turning(c, cycles.other(c, d), a), td = g.turning(d, cycles.other(d, c), b);
    double delta = ta + tb + tc + td - turning[a] - turning[b] - turning[c] - turning[d] +
                   g.per_length * (distance(g.at[a], g.at[c]) + distance(g.at[b], g.at[d]) -
                                   distance(g.at[a], g.at[b]) - distance(g.at[c], g.at[d])) +
                   cycle_cost * cycles.change(a, b, c, d);
    if (!g.edge_cost.empty()) delta += g.edge_cost[ac] + g.edge_cost[bd] - g.cost(a, b) - g.cost(c, d);
    // exp(-40) is below the resolution of unit(): no need to draw.
    if (delta > 0 && (delta > 40 * temperature || random.unit() >= std::exp(-delta / temperature))) continue;
    cycles.exchange(a, b, c, d);
    turning[a] = ta;
    turning[b] = tb;
    turning[c] = tc;
    turning[d] = td;
    energy += delta;
    if (cycles.count() == 1 && energy < best - 1e-9) {
      best = energy;
      best_cycle = cycles.cycle_of(0);
    }
  }
  return best_cycle;
}

}  // namespace

double squared_turning(const std::vector<Point>& points, const std::vector<Index>& cycle) {
  const std::size_t m = cycle.size();
  double sum = 0;
  for (std::size_t i = 0; i < m; ++i) {
    sum += squared_turning_at(points[cycle[(i + m - 1) % m]], points[cycle[i]], points[cycle[(i + 1) % m]], exact_angle);
  }
  return sum;
}

SmoothStats smooth(const Triangulation& t, const std::vector<Point>& points, Curve& curve,
                   std::uint64_t seed) {
  SmoothStats stats;
  const std::size_t m = curve.indices.size();
  if (!curve.closed || m < 4 || m > smooth_point_limit) return stats;
  stats.turning_before = stats.turning_after = squared_turning(points, curve.indices);
  if (stats.turning_before < sparse_turning * static_cast<double>(m)) return stats;

  Graph g;
  std::vector<Index> local(t.vertex_count(), no_vertex);
  for (std::size_t i = 0; i < m; ++i) local[curve.indices[i]] = static_cast<Index>(i);
  g.at.resize(m);
  g.first.assign(m + 1, 0);
  for (std::size_t i = 0; i < m; ++i) {
    g.at[i] = points[curve.indices[i]];
    t.for_each_neighbour(curve.indices[i], [&](Index w) {
      if (local[w] != no_vertex) g.neighbour.push_back(local[w]);
    });
    g.first[i + 1] = static_cast<std::uint32_t>(g.neighbour.size());
  }
  // Every edge must be a Delaunay edge, so that every cycle the search reaches is simple.
  double length = 0;
  for (Index i = 0; i < m; ++i) {
    const Index j = static_cast<Index>((i + 1) % m);
    if (!g.delaunay_edge(i, j)) return stats;
    length += distance(g.at[i], g.at[j]);
  }
  stats.tried = true;
  g.per_length = length_weight * static_cast<double>(m) / length;

  // Independent runs, on the cores there are; the lowest energy wins, the first run on a tie, so
  // that the result does not depend on the number of threads.
  const std::size_t threads = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, smooth_runs);
  const auto lowest_of = [&](const Graph& graph, const std::vector<Index>& start, double hottest,
                             std::size_t per_point, std::uint64_t first_seed) {
    std::vector<std::vector<Index>> runs(smooth_runs);
    detail::parallel_slices(smooth_runs, threads, [&](std::size_t from, std::size_t to) {
      for (std::size_t k = from; k < to; ++k) {
        runs[k] = anneal(graph, SplitMix64{first_seed + k}.next(), start, hottest, per_point);
      }
    });
    std::size_t chosen = 0;
    double lowest = graph.energy(runs[0]);
    for (std::size_t k = 1; k < runs.size(); ++k) {
      const double e = graph.energy(runs[k]);
      if (e < lowest) {
        lowest = e;
        chosen = k;
      }
    }
    return std::move(runs[chosen]);
  };
  std::vector<Index> given(m);
  for (Index i = 0; i < m; ++i) given[i] = i;
  std::vector<Index> best = lowest_of(g, given, start_temperature, steps_per_point, seed);
  const auto in_input_indices = [&](const std::vector<Index>& cycle) {
    std::vector<Index> order(m);
    for (std::size_t i = 0; i < m; ++i) order[i] = curve.indices[cycle[i]];
    return order;
  };
  const auto turning_of = [&](const std::vector<Index>& cycle) {
    return squared_turning(points, in_input_indices(cycle));
  };
  double after = turning_of(best);
  if (stats.turning_before < clear_change * after) return stats;

  // Near the smooth reading, one with Gabriel edges where the energy barely tells them apart.
  Graph gabriel = g;
  gabriel.edge_cost = gabriel_costs(g);
  const std::vector<Index> near =
      lowest_of(gabriel, best, near_temperature, near_steps_per_point, seed + smooth_runs);
  if (near != best && g.energy(near) <= g.energy(best) + near_energy) {
    const double near_after = turning_of(near);
    if (stats.turning_before >= clear_change * near_after) {
      best = near;
      after = near_after;
    }
  }
  std::vector<Index> order = in_input_indices(best);
  // Edges of the smooth reading that the given boundary does not have (local ids follow it).
  for (std::size_t i = 0; i < m; ++i) {
    const Index u = best[i], w = best[(i + 1) % m];
    stats.changed += (u + 1) % m != w && (w + 1) % m != u;
  }
  stats.turning_after = after;
  // The same way round as given: holes of Mode::components run clockwise.
  const bool ccw = detail::counter_clockwise(curve.indices, points);
  curve = detail::oriented(order, points);
  if (!ccw) std::reverse(curve.indices.begin() + 1, curve.indices.end());
  return stats;
}

}  // namespace connect2d
