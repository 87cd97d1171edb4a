// connect2d: closed boundaries through unorganised 2D points.
//
// Implements Connect2D (Ohrhallinger and Mudur, "An Efficient Algorithm for Determining an
// Aesthetic Shape Connecting Unorganised 2D Points", 2013): Delaunay graph -> BC0 -> enclosing
// boundary -> inflating -> sculpturing, O(n log n) overall. Pure and deterministic: the same points
// and options give the same result.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "connect2d/types.hpp"

namespace connect2d {

// Stray points (see outliers.hpp).
enum class NoiseHandling {
  automatic,  // points far from every curve are left off the curves and listed as outliers
  off,        // every point goes on a curve
};

struct Options {
  Mode mode = Mode::single;
  DelaunayEngine delaunay = DelaunayEngine::automatic;
  // Keep the intermediate graphs (BC0, enclosing, inflated and sculptured boundary) in Result::stages.
  bool stages = false;
  // Remove edges from BC0 that are redundant under its constraints (see prune_boundary_complex).
  // Off gives the paper's Algorithm 1 unchanged.
  bool prune = true;
  // Repair the sculptured boundary toward B_min: insert the points sculpturing left interior and
  // apply shortening edge exchanges (see refine.hpp); on sparse samples, read the curve that turns
  // least when that differs clearly (see smooth.hpp). Off gives the paper's B_out unchanged.
  bool repair = true;
  // Also fit denoised positions for the points with the connectivity found (see denoise.hpp), in
  // Result::fitted. The curves themselves do not change.
  bool denoise = false;
  // In Mode::single and Mode::components: stray points far from every curve end in
  // Result::outliers instead of pulling a curve out to them (Mode::curves keeps every point: a
  // lone point is a curve of its own there). Samples without stray points give the same result
  // either way.
  NoiseHandling noise = NoiseHandling::automatic;
  // The scale of the noise, in input units, when known: no point within 4 times it of a curve is
  // an outlier. 0: decided from the points alone.
  double noise_scale = 0;
  // With DelaunayEngine::automatic, inputs larger than this use CGAL directly (see DelaunayOptions).
  std::size_t cgal_above = 5000;
  // Seeds the insertion order of the subdiv2d engine. Results do not depend on it for inputs in
  // general position; it exists so that every run is reproducible.
  std::uint64_t seed = 0x436f6e6e65637432ULL;
  // Asked at the start and between the stages (the triangulation, BC0, each stage after it); when
  // it returns true, reconstruct() stops and throws Error(ErrorCode::cancelled). For time budgets:
  // it can stop the work, never change its result.
  std::function<bool()> cancel;
};

struct StageTimes {
  double delaunay_ms = 0;
  double boundary_complex_ms = 0;
  double enclosing_boundary_ms = 0;
  double inflate_ms = 0;
  double sculpture_ms = 0;
  double refine_ms = 0;  // the repair stage (refine.hpp and smooth.hpp)
  double curves_ms = 0;  // Mode::curves: finding the open curves (open_curves.hpp)
  double total_ms = 0;
};

struct Stats {
  std::size_t points = 0;           // input points
  std::size_t distinct_points = 0;  // after merging duplicates
  std::size_t triangles = 0;
  std::size_t hull_points = 0;
  // Edges the engine's triangulation had to flip to become the canonical Delaunay triangulation
  // (see DelaunayResult::flips); with subdiv2d, more than ties means its float grid erred.
  std::size_t delaunay_flips = 0;
  std::size_t boundary_complex_edges = 0;
  std::size_t boundary_complex_components = 0;
  std::size_t pruned_edges = 0;  // removed from BC0 by pruning
  std::size_t closing_edges = 0;  // added to BC0 so that every edge lies on a cycle
  std::size_t enclosing_triangles = 0;  // triangles inside B_e before inflating
  std::size_t inflated_triangles = 0;   // triangles added by inflating (and hole filling)
  std::size_t sculptured_triangles = 0;
  std::size_t repairs = 0;   // edge exchanges that shortened the sculptured boundary (see refine.hpp)
  std::size_t inserted = 0;  // points sculpturing left interior that the repair put on the curve
  // Edges replaced by the smooth reading of sparse samples (see smooth.hpp); 0 when none was needed.
  std::size_t smoothed_edges = 0;
  std::size_t joined_holes = 0;
  std::size_t outliers = 0;  // stray points left off the curves (see Options::noise)  // holes in BC0 joined to the curve by a channel (see refine.hpp, join_loops)
  std::size_t open_curves = 0;      // Mode::curves: curves that are open
  std::size_t replaced_curves = 0;  // Mode::curves: closed curves that became open ones
  double boundary_length = 0;  // of all curves (open ones without a closing edge)
  DelaunayEngine engine = DelaunayEngine::subdiv2d;  // the engine that produced the triangulation
  // Why `auto` did not use subdiv2d; or, when subdiv2d ran, why its result holds only at its grid
  // precision. Empty otherwise.
  std::string fallback_reason;
  StageTimes times;
};

struct Stages {
  std::vector<Edge> boundary_complex;    // BC0
  std::vector<Edge> enclosing_boundary;  // B_e of BC0
  std::vector<Edge> inflated_boundary;   // B_e after inflating (BC_infl without interior points)
  // B_e right after sculpturing: before the repair of non-conforming vertices (section 4) and,
  // on sparse samples, before the smooth reading.
  std::vector<Edge> sculptured_boundary;
};

struct Result {
  std::vector<Curve> curves;
  std::vector<Index> uncovered;                     // points on no curve (ascending)
  std::vector<Index> outliers;                      // stray points far from every curve (ascending)
  std::vector<std::pair<Index, Index>> duplicates;  // (dropped, kept)
  Stats stats;
  std::optional<Stages> stages;
  // With Options::denoise: one position per input point, fitted along its curve (points on no
  // curve, or on one of fewer than 5 points, keep their own). Empty otherwise.
  std::vector<Point> fitted;
};

// Throws connect2d::Error for degenerate input (fewer than 3 distinct points, all collinear,
// non-finite coordinates) and when the requested engine is unavailable or fails. In Mode::curves
// one distinct point or more is enough: points on one line give open curves along it.
Result reconstruct(const std::vector<Point>& points, const Options& options = {});

}  // namespace connect2d
