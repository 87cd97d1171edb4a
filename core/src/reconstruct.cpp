#include "connect2d/reconstruct.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>

#include "connect2d/boundary.hpp"
#include "connect2d/boundary_complex.hpp"
#include "connect2d/delaunay.hpp"
#include "connect2d/denoise.hpp"
#include "connect2d/enclosing_boundary.hpp"
#include "connect2d/inflate.hpp"
#include "connect2d/open_curves.hpp"
#include "connect2d/outliers.hpp"
#include "connect2d/predicates.hpp"
#include "connect2d/refine.hpp"
#include "connect2d/sculpture.hpp"
#include "connect2d/smooth.hpp"
#include "parallel.hpp"
#include "spatial_order.hpp"

namespace connect2d {
namespace {

class Stopwatch {
 public:
  double lap_ms() {
    const auto now = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

void check_cancel(const Options& options) {
  if (options.cancel && options.cancel()) throw Error(ErrorCode::cancelled, "the reconstruction was cancelled");
}

// The length of all curves, open ones without a closing edge.
double total_length(const std::vector<Point>& points, const std::vector<Curve>& curves) {
  double length = 0;
  for (const Curve& c : curves) {
    const std::size_t k = c.indices.size();
    for (std::size_t i = 0; i < edge_count(c); ++i) length += distance(points[c.indices[i]], points[c.indices[(i + 1) % k]]);
  }
  return length;
}

// Mode::curves on points that span no triangulation (see collinear_curves).
Result collinear_result(const std::vector<Point>& points) {
  Result r;
  r.stats.points = points.size();
  r.curves = collinear_curves(points, r.duplicates);
  r.stats.distinct_points = points.size() - r.duplicates.size();
  for (const Curve& c : r.curves) r.stats.open_curves += !c.closed;
  r.stats.boundary_length = total_length(points, r.curves);
  return r;
}

// Stages 3 to 6 on a given BC0: enclosing boundary, inflating, sculpturing, repair. Fills the
// curves, uncovered points, their stats and stages of `result`; the time each stage took is added
// to `times`.
// With `holes`, `inside` is enclosing_boundary_with_holes: the holes stay open through inflating
// and sculpturing, and in Mode::single the loops are then joined into one.
// `neighbours` is shared by the repairs of every reading on `t` (see refine()).
void run_stages(const Triangulation& t, const std::vector<Point>& points, const Options& options,
                const BoundaryComplex& bc, std::vector<std::uint8_t> inside, bool holes, Result& result,
                Stopwatch& clock, StageTimes& times, DelaunayNeighbours& neighbours) {
  Stats& stats = result.stats;
  stats.boundary_complex_edges = bc.edge_count;
  stats.boundary_complex_components = bc.component_count;
  Boundary boundary(t, points, std::move(inside), &bc);
  stats.enclosing_triangles = boundary.inside_count();
  if (options.stages) {
    result.stages.emplace();
    result.stages->boundary_complex = edges_of(t, bc);
    result.stages->enclosing_boundary = boundary.edges();
  }
  times.enclosing_boundary_ms += clock.lap_ms();
  check_cancel(options);

  stats.inflated_triangles = inflate(boundary);
  boundary.forget_complex();
  if (options.mode == Mode::single && !holes) stats.inflated_triangles += fill_holes(boundary);
  if (options.stages) result.stages->inflated_boundary = boundary.edges();
  times.inflate_ms += clock.lap_ms();
  check_cancel(options);

  stats.sculptured_triangles = sculpture(boundary);
  if (options.stages) result.stages->sculptured_boundary = boundary.edges();
  result.curves = boundary.loops();
  if (holes && options.mode == Mode::single && result.curves.size() > 1) {
    if (std::optional<Curve> joined = join_loops(t, points, result.curves)) {
      stats.joined_holes = result.curves.size() - 1;
      result.curves = {std::move(*joined)};
    }
  }
  // Every triangulated point not on a curve is reported: normally the interior points sculpturing
  // could not reach, but whatever the cause, no point is dropped silently.
  std::vector<std::uint8_t> on_curve(t.vertex_count(), 0);
  for (const Curve& c : result.curves) {
    for (Index v : c.indices) on_curve[v] = 1;
  }
  result.uncovered.clear();
  for (Index v = 0; v < t.vertex_count(); ++v) {
    if (!on_curve[v] && t.vertex_edge[v] != Triangulation::none) result.uncovered.push_back(v);
  }
  times.sculpture_ms += clock.lap_ms();
  check_cancel(options);

  if (options.repair && options.mode == Mode::single && result.curves.size() == 1) {
    const RefineStats repaired = refine(t, points, result.curves[0], result.uncovered,
                                        suspects(t, bc, result.curves[0]), &neighbours);
    stats.repairs = repaired.repairs;
    stats.inserted = repaired.inserted;
  }
  stats.boundary_length = total_length(points, result.curves);
  times.refine_ms += clock.lap_ms();
}

// The fewest triangles of a region of BC0 read as a hole (enclosing_boundary_with_holes): fewer
// are the small cycles that close triples of samples form. The most holes read is 16 + n / 1000.
constexpr std::size_t hole_triangles = 4;

// The closed pipeline (every mode but Mode::curves); the triangulation is left in *keep when given,
// and taken from *given (moved from) instead of computed when given.
Result reconstruct_closed(const std::vector<Point>& points, const Options& options, bool presorted,
                          DelaunayResult* keep, DelaunayResult* given = nullptr);

// The closed pipeline with stray points found first and left off the curves (see outliers.hpp).
Result reconstruct_without_outliers(const std::vector<Point>& points, const Options& options, bool presorted);

// reconstruct() without the denoising, rescaling and spatial order it does. `presorted`: the points
// are in spatial order (DelaunayOptions::presorted), and so is every subset of them in their order.
Result reconstruct_as_given(const std::vector<Point>& points, const Options& options, bool presorted);

// From this many points the pipeline works on them in spatial order (see reconstruct()).
constexpr std::size_t spatial_order_from = std::size_t{1} << 16;

// `r`, a result for points[order[i]], in the indices of `points`, with the orders a result of
// reconstruct_as_given(points) has: lists ascending, each closed curve from its lowest index,
// each open one from its lower-indexed end, curves by their first index.
void in_input_order(Result& r, const std::vector<Index>& order);

}  // namespace

Result reconstruct(const std::vector<Point>& input, const Options& options) {
  if (options.denoise) {
    Options plain = options;
    plain.denoise = false;
    Result r = reconstruct(input, plain);
    r.fitted = denoise(input, r.curves);
    return r;
  }
  const int exponent = rescale_exponent(input);
  if (exponent != 0) {
    Options scaled_options = options;
    scaled_options.noise_scale = std::ldexp(options.noise_scale, -exponent);
    Result r = reconstruct(scaled(input, exponent), scaled_options);
    r.stats.boundary_length = std::ldexp(r.stats.boundary_length, exponent);
    // Points near the largest doubles can have a boundary longer than any double: refused rather
    // than answered with a length that no output format can write.
    if (!std::isfinite(r.stats.boundary_length)) {
      throw Error(ErrorCode::out_of_range,
                  "the boundary is longer than the largest double (about 1.8e308); scale the coordinates down");
    }
    return r;
  }
  // Large inputs are put in the order of a Hilbert curve through them: the input order is often
  // random (shuffled, or random points), and every stage then fetches each neighbour's data from
  // memory. In spatial order neighbours are near in every per-point array (a million uniform
  // random points: 2.8 times as fast end to end). Exact ties (equal lengths, cocircular points),
  // broken by index, are then broken by that order: a function of the positions, not of the order
  // the points came in.
  if (input.size() >= spatial_order_from &&
      std::all_of(input.begin(), input.end(), [](const Point& p) { return std::isfinite(p.x) && std::isfinite(p.y); })) {
    check_cancel(options);
    Stopwatch clock;
    const std::vector<Index> order = detail::hilbert_order(input);
    std::vector<Point> sorted(input.size());
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = input[order[k]];
    double ordering_ms = clock.lap_ms();
    Result r = reconstruct_as_given(sorted, options, true);
    clock.lap_ms();
    in_input_order(r, order);
    r.stats.boundary_length = total_length(input, r.curves);  // summed from where the curves now start
    ordering_ms += clock.lap_ms();
    r.stats.times.delaunay_ms += ordering_ms;  // counted with the triangulation, which it serves
    r.stats.times.total_ms += ordering_ms;
    return r;
  }
  return reconstruct_as_given(input, options, false);
}

namespace {

Result reconstruct_as_given(const std::vector<Point>& points, const Options& options, bool presorted) {
  check_cancel(options);
  if (options.mode == Mode::curves) {
    // The closed pipeline runs in Mode::components; its loops around strokes become open curves.
    Options closed = options;
    closed.mode = Mode::components;
    DelaunayResult dg;
    Result result;
    try {
      result = reconstruct_closed(points, closed, presorted, &dg);
    } catch (const Error& e) {
      if (e.code() != ErrorCode::too_few_points && e.code() != ErrorCode::collinear) throw;
      return collinear_result(points);
    }
    check_cancel(options);
    Stopwatch clock;
    OpenCurvesStats open;
    result.curves = open_curves(dg.triangulation, points, result.curves, result.uncovered, &open);
    result.uncovered.clear();
    result.stats.open_curves = open.open;
    result.stats.replaced_curves = open.replaced;
    result.stats.boundary_length = total_length(points, result.curves);
    result.stats.times.curves_ms = clock.lap_ms();
    result.stats.times.total_ms += result.stats.times.curves_ms;
    return result;
  }
  if (options.noise == NoiseHandling::automatic) return reconstruct_without_outliers(points, options, presorted);
  return reconstruct_closed(points, options, presorted, nullptr);
}

DelaunayOptions delaunay_options(const Options& options, bool presorted) {
  DelaunayOptions dopt;
  dopt.engine = options.delaunay;
  dopt.cgal_above = options.cgal_above;
  dopt.seed = options.seed;
  dopt.presorted = presorted;
  return dopt;
}

// `r`, a result for points[kept[i]], in the indices of `points`.
void renumber(Result& r, const std::vector<Index>& kept) {
  for (Curve& c : r.curves) {
    for (Index& i : c.indices) i = kept[i];
  }
  for (Index& i : r.uncovered) i = kept[i];
  for (auto& [dropped, kept_one] : r.duplicates) {
    dropped = kept[dropped];
    kept_one = kept[kept_one];
  }
  if (r.stages) {
    for (std::vector<Edge>* edges :
         {&r.stages->boundary_complex, &r.stages->enclosing_boundary, &r.stages->inflated_boundary,
          &r.stages->sculptured_boundary}) {
      for (Edge& e : *edges) e = {kept[e.a], kept[e.b]};
    }
  }
}

void in_input_order(Result& r, const std::vector<Index>& order) {
  renumber(r, order);
  for (Index& i : r.outliers) i = order[i];
  std::sort(r.uncovered.begin(), r.uncovered.end());
  std::sort(r.outliers.begin(), r.outliers.end());
  std::sort(r.duplicates.begin(), r.duplicates.end());
  for (Curve& c : r.curves) {
    std::vector<Index>& v = c.indices;
    if (v.empty()) continue;
    if (c.closed) {
      std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
    } else if (v.back() < v.front()) {
      std::reverse(v.begin(), v.end());
    }
  }
  std::stable_sort(r.curves.begin(), r.curves.end(), [](const Curve& a, const Curve& b) {
    return !a.indices.empty() && (b.indices.empty() || a.indices.front() < b.indices.front());
  });
}

// Rounds of looking for outliers among the points left (see outliers.hpp).
constexpr int kOutlierRounds = 3;

Result reconstruct_without_outliers(const std::vector<Point>& points, const Options& options, bool presorted) {
  check_cancel(options);
  Stopwatch clock;
  OutlierOptions oo;
  oo.floor = 4 * options.noise_scale;
  Options inner = options;
  inner.noise = NoiseHandling::off;
  // Kept to the end, not freed before the pipeline runs: a large block freed early raises
  // glibc's threshold for serving allocations from fresh mappings, so that the pipeline's buffers
  // would land in the heap and stay resident after it.
  std::vector<double> scratch;

  // The points without those marked, and their indices.
  auto without = [&](const std::vector<char>& marked, std::vector<Index>& kept) {
    std::vector<Point> subset;
    kept.clear();
    for (Index i = 0; i < points.size(); ++i) {
      if (marked[i]) continue;
      kept.push_back(i);
      subset.push_back(points[i]);
    }
    return subset;
  };
  std::vector<char> outlier(points.size(), 0);
  std::size_t outliers = 0;
  std::vector<Index> current_kept(points.size());  // the input index of each point of `current`
  for (Index i = 0; i < points.size(); ++i) current_kept[i] = i;
  std::vector<Point> current_points;  // empty for all the points
  DelaunayResult current = delaunay(points, delaunay_options(options, presorted));
  double search_ms = 0;  // all but the final reconstruction
  Result plain;             // the curves through every point
  auto with_search_time = [&](Result r, double ms) {
    r.stats.times.delaunay_ms += ms;
    r.stats.times.total_ms += ms;
    return r;
  };
  // The suspects among all the points, which round 0 below starts from, and the curves through
  // every point: where no suspect stands out of them, they are the answer. A point in a chance gap
  // of the samples sits on the curve between its neighbours; a stray point pulls the curve out to
  // it, or into a ladder of chords through several. Both are needed whatever the other gives, so
  // on large inputs the suspects are looked for on another core meanwhile (both only read the
  // triangulation).
  std::vector<Index> first_suspects;
  {
    const double triangulation_ms = clock.lap_ms();
    detail::run_both(
        points.size(), [&] { plain = reconstruct_closed(points, options, presorted, &current, &current); },
        [&] { first_suspects = suspects(current.triangulation, points, oo, scratch); });
    const double waited_ms = clock.lap_ms() - plain.stats.times.total_ms;  // for the suspects
    const std::vector<Index>& suspected = first_suspects;
    const double before_ms = triangulation_ms + std::max(0.0, waited_ms);
    if (suspected.empty()) return with_search_time(std::move(plain), before_ms);
    const bool strays = stands_out(points, plain.curves, suspected) &&
                        may_be_far(current.triangulation, points, plain.curves, suspected, oo);
    if (!strays) return with_search_time(std::move(plain), before_ms + clock.lap_ms());
    search_ms = before_ms + clock.lap_ms();
  }
  for (int round = 0; round < kOutlierRounds; ++round) {
    const std::vector<Point>& here = round == 0 ? points : current_points;
    const std::vector<Index> suspected =
        round == 0 ? std::move(first_suspects) : suspects(current.triangulation, here, oo, scratch);
    if (suspected.empty()) break;
    // The curves of the others, and the suspects far from them.
    std::vector<char> left_out = outlier;
    for (Index c : suspected) left_out[current_kept[c]] = 1;
    std::vector<Index> kept;
    const std::vector<Point> others = without(left_out, kept);
    DelaunayResult others_dg;
    Result first;
    check_cancel(options);
    try {
      first = reconstruct_closed(others, inner, presorted, &others_dg);
    } catch (const Error& e) {
      if (e.code() != ErrorCode::too_few_points && e.code() != ErrorCode::collinear) throw;
      break;  // the suspects are most of what there is
    }
    std::vector<Index> place(points.size(), 0);  // input index to index among `others`
    for (Index k = 0; k < kept.size(); ++k) place[kept[k]] = k;
    std::vector<Point> queries;
    std::vector<Index> starts;
    for (Index c : suspected) {
      queries.push_back(here[c]);
      Index start = 0;
      current.triangulation.for_each_neighbour(c, [&](Index w) {
        if (!left_out[current_kept[w]]) start = place[current_kept[w]];
      });
      starts.push_back(start);
    }
    const std::vector<bool> far = far_from_curves(others_dg.triangulation, others, first.curves, queries, starts, oo);
    std::size_t found = 0;
    for (std::size_t k = 0; k < suspected.size(); ++k) {
      if (!far[k]) continue;
      outlier[current_kept[suspected[k]]] = 1;
      ++found;
    }
    if (found == 0) break;
    outliers += found;
    if (round + 1 == kOutlierRounds) break;
    current_points = without(outlier, current_kept);
    check_cancel(options);
    current = delaunay(current_points, delaunay_options(options, presorted));
  }
  search_ms += clock.lap_ms();

  // No suspect far from the curves of the others after all: the curves through every point.
  if (outliers == 0) return with_search_time(std::move(plain), search_ms);
  Result result;
  {
    current = {};
    std::vector<Index> kept;
    check_cancel(options);
    result = reconstruct_closed(without(outlier, kept), inner, presorted, nullptr);
    renumber(result, kept);
    std::sort(result.duplicates.begin(), result.duplicates.end());
    for (Index i = 0; i < points.size(); ++i) {
      if (outlier[i]) result.outliers.push_back(i);
    }
    result.stats.outliers = outliers;
    result.stats.points = points.size();
    result.stats.distinct_points += outliers;
    search_ms += plain.stats.times.total_ms;  // spent on the curves through every point
  }
  // The search counts as part of the Delaunay stage (with no outliers, it holds the triangulation).
  result.stats.times.delaunay_ms += search_ms;
  result.stats.times.total_ms += search_ms;
  return result;
}

Result reconstruct_closed(const std::vector<Point>& points, const Options& options, bool presorted,
                          DelaunayResult* keep, DelaunayResult* given) {
  check_cancel(options);
  Stopwatch clock;
  Result result;
  Stats& stats = result.stats;
  stats.points = points.size();

  DelaunayResult local_dg;
  DelaunayResult& dg = keep ? *keep : local_dg;
  if (given == nullptr) {
    dg = delaunay(points, delaunay_options(options, presorted));
  } else if (given != &dg) {
    dg = std::move(*given);
  }
  const Triangulation& t = dg.triangulation;
  result.duplicates = std::move(dg.duplicates);
  stats.engine = dg.engine;
  stats.fallback_reason = std::move(dg.fallback_reason);
  stats.distinct_points = points.size() - result.duplicates.size();
  stats.triangles = t.triangle_count();
  stats.hull_points = dg.hull_vertices;
  stats.delaunay_flips = dg.flips;
  stats.times.delaunay_ms = clock.lap_ms();
  check_cancel(options);

  // The edges in length order, for BC0 and its pruning (freed once they have them).
  std::vector<EdgeByLength> by_length = edges_by_length(t, points);
  BoundaryComplex bc = boundary_complex(t, by_length, options.mode);
  if (options.prune) stats.pruned_edges = prune_boundary_complex(t, points, by_length, options.mode, bc);
  std::vector<EdgeByLength>().swap(by_length);  // its memory back (assigning {} would keep it)
  stats.times.boundary_complex_ms = clock.lap_ms();
  check_cancel(options);

  // The stages of two readings may run at once on two threads (below): the cancel hook, which
  // need not be thread-safe, is then asked by one of them at a time.
  std::mutex cancel_mutex;
  Options staged = options;
  if (options.cancel) {
    staged.cancel = [&] {
      const std::lock_guard<std::mutex> lock(cancel_mutex);
      return options.cancel();
    };
  }
  DelaunayNeighbours neighbours;
  auto stages = [&](const BoundaryComplex& complex, Result& into, Stopwatch& watch, StageTimes& times,
                    DelaunayNeighbours& lists) {
    run_stages(t, points, staged, complex, enclosing_boundary(t, complex, options.mode), false, into, watch, times,
               lists);
  };
  if (!options.repair) {
    stages(bc, result, clock, stats.times, neighbours);
  } else {
    // Where BC0 has bridges there are two ways to close it (see close_boundary_complex): ends of
    // chains first, which closes a chain open at a gap, or shortest edges first, which keeps
    // small spurs local. Both run; the result with fewer uncovered points, then the shorter
    // boundary, is kept (ends first on a tie).
    BoundaryComplex ends = bc;
    const std::size_t edges = bc.edge_count;
    const std::size_t added = close_boundary_complex(t, points, bc, &ends);
    stats.times.boundary_complex_ms += clock.lap_ms();
    // Another candidate starts from what every candidate shares: the duplicates and the stats so far.
    auto candidate = [&] {
      Result r;
      r.duplicates = result.duplicates;
      r.stats = result.stats;
      return r;
    };
    auto keep_better = [&](Result& other) {
      if (std::make_pair(other.uncovered.size(), other.stats.boundary_length) <
          std::make_pair(result.uncovered.size(), result.stats.boundary_length)) {
        other.stats.times = result.stats.times;  // the time all took
        result = std::move(other);
      }
    };
    // Where BC0 holds loops inside loops (a curve that comes back close to itself), also the
    // reading with holes (see enclosing_boundary_with_holes), in Mode::single joined into one
    // loop. A hole needs a face of BC0 inside another, and BC0 bounds edges - points + components
    // faces (Euler), so a BC0 that is one cycle, as on every tidy sample, is read once. Both
    // readings come from one labelling of the regions.
    const std::size_t faces =
        bc.edge_count + bc.component_count - std::min(bc.edge_count + bc.component_count, stats.distinct_points);
    EnclosingReadings readings = enclosing_readings(t, bc, options.mode, options.mode != Mode::curves && faces >= 2,
                                                    hole_triangles, 16 + t.vertex_count() / 1000);
    const std::size_t largest_region = readings.largest_region;
    stats.times.enclosing_boundary_ms += clock.lap_ms();  // the readings' regions
    auto stages_of_bc = [&](Result& into, Stopwatch& watch, StageTimes& times, DelaunayNeighbours& lists) {
      run_stages(t, points, staged, bc, std::move(readings.inside), false, into, watch, times, lists);
    };
    if (added == 0) {
      stages_of_bc(result, clock, stats.times, neighbours);
    } else {
      Result local = result;
      local.stats.closing_edges = added;
      stats.closing_edges = ends.edge_count - edges;
      // The two closings are read independently: from a few thousand points side by side on two
      // cores, and each stage then counts the longer of its two times (the time it held the call up).
      StageTimes local_times, ends_times;
      const bool side_by_side = detail::worker_count(t.vertex_count(), detail::kReadingsInParallelFrom) > 1;
      detail::run_both(
          t.vertex_count(),
          [&] {
            Stopwatch watch;
            stages_of_bc(local, watch, local_times, neighbours);
          },
          [&] {
            Stopwatch watch;
            stages(ends, result, watch, ends_times, neighbours);
          },
          detail::kReadingsInParallelFrom);
      clock.lap_ms();
      for (double StageTimes::*stage : {&StageTimes::enclosing_boundary_ms, &StageTimes::inflate_ms,
                                        &StageTimes::sculpture_ms, &StageTimes::refine_ms}) {
        stats.times.*stage += side_by_side ? std::max(local_times.*stage, ends_times.*stage)
                                           : local_times.*stage + ends_times.*stage;
      }
      keep_better(local);
    }
    // A complex without bridges can still be a chain of blocks open at a gap (see
    // join_leaf_blocks): then also the complex with the chain's ends joined. A closed chain
    // encloses the shape's inside as one region of about as many triangles as points; an open one
    // leaves only the small regions inside its blocks.
    if (options.mode == Mode::single && largest_region < stats.distinct_points / 4) {
      BoundaryComplex chain = added == 0 ? bc : ends;
      const std::size_t joins = join_leaf_blocks(t, points, chain);
      stats.times.enclosing_boundary_ms += clock.lap_ms();  // finding the chain's ends
      if (joins > 0) {
        Result joined = candidate();
        joined.stats.closing_edges = chain.edge_count - edges;
        stages(chain, joined, clock, stats.times, neighbours);
        keep_better(joined);
      }
    }
    // The reading with holes is kept when it leaves fewer points uncovered, or as few and gives a
    // shorter boundary.
    if (!readings.with_holes.empty()) {
      Result holed = candidate();
      run_stages(t, points, options, bc, std::move(readings.with_holes), true, holed, clock, stats.times,
                 neighbours);
      if (options.mode != Mode::single || holed.curves.size() == 1) keep_better(holed);
    }
    // On the reading kept: the smooth reading of sparse samples, where length no longer decides.
    // Mode::single only: in the other modes a thin loop around a stroke is the closed pipeline's
    // right answer for Mode::curves to open, and turns as much as a zigzag.
    if (options.mode == Mode::single && result.curves.size() == 1 && result.uncovered.empty()) {
      clock.lap_ms();
      stats.smoothed_edges = smooth(t, points, result.curves[0]).changed;
      if (stats.smoothed_edges > 0) stats.boundary_length = total_length(points, result.curves);
      stats.times.refine_ms += clock.lap_ms();
    }
  }
  const StageTimes& s = stats.times;
  stats.times.total_ms =
      s.delaunay_ms + s.boundary_complex_ms + s.enclosing_boundary_ms + s.inflate_ms + s.sculpture_ms + s.refine_ms;
  return result;
}

}  // namespace

}  // namespace connect2d
