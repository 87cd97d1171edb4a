// The JSON form of a reconstruction and of its errors, shared by the command line and the server.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

#include <nlohmann/json.hpp>

#include "connect2d/io/points.hpp"
#include "connect2d/reconstruct.hpp"

namespace connect2d::io {

// {"curves": [{"closed": true, "indices": [...]}, ...], "uncovered": [...], "outliers": [...],
//  "duplicates": [[dropped, kept], ...], "stats": {...}}, plus, when `with_stages` and the result
// kept them, "stages": {"boundary_complex": [[a, b], ...], "enclosing_boundary": [...],
// "inflated_boundary": [...], "sculptured_boundary": [...]} (the last right after sculpturing,
// before the repair and the smooth reading). Indices refer to the input order. A closed curve
// lists each vertex once (the last connects back to the first); an open one ("closed": false, Mode::curves only)
// lists its vertices from one end to the other and may have a single point. "stats" holds the counts of
// connect2d::Stats under the same names (points, distinct_points, triangles, hull_points, delaunay_flips,
// boundary_complex_edges, boundary_complex_components, pruned_edges, closing_edges,
// enclosing_triangles, inflated_triangles, sculptured_triangles, repairs, inserted, smoothed_edges, joined_holes,
// outliers, open_curves, replaced_curves, boundary_length), "engine", "fallback_reason" (only when there is one) and
// "times_ms": {"delaunay", "boundary_complex", "enclosing_boundary", "inflate", "sculpture", "repair",
// "curves", "total"}. Keys come out in alphabetical order (nlohmann::json objects).
// Without `with_times` "times_ms" is left out: what remains depends only on the points and the
// options, so the same request gives byte-identical output on every run, machine and thread count.
nlohmann::json to_json(const Result& result, bool with_stages, bool with_times = true);

// As above, for a result of `points`, with two more members on every curve: "role", "outer" (it
// bounds a filled region from outside), "hole" (it cuts one out of the outer curve around it) or
// "open" (see curve_roles.hpp), and "parent", the index of the closed curve directly around it
// (the outer curve a hole is in, the hole an island is in), or null. This is what the command
// line and the daemon write. result_from_json ignores both, and to_json(points,
// result_from_json(d), with_stages, with_times) == d.
nlohmann::json to_json(const std::vector<Point>& points, const Result& result, bool with_stages,
                       bool with_times = true);

// The inverse of to_json: the Result a to_json document describes, so that a program talking to
// connect2d-server gets the same value a local reconstruct() call returns. "curves" is required;
// "uncovered", "outliers", "duplicates", "stats" and its members, "times_ms" and "stages" may be missing (they
// are then empty or zero); other members are ignored, so an image answer parses too. Curves are
// taken as given, open ones of any length included (the writers cope with any). Every index
// is checked: below `point_count` when given, else below stats.points when present. For documents
// from to_json, to_json(result_from_json(d), with_stages, with_times) == d. Throws ParseError
// naming `source_name` and the field ("curves[2].indices[5]").
Result result_from_json(const nlohmann::json& document, std::optional<std::size_t> point_count = std::nullopt,
                        std::string_view source_name = "result");

// {"error": {"code": "<ErrorCode name>", "message": "...", "details": {"index": i}}}; "details"
// only when the error names an input index.
nlohmann::json error_to_json(const Error& error);

// {"error": {"code": "parse_error", "message": "<what()>", "details": {"source", "line", "column",
// "field"}}}; details that are not known (line 0, empty field) are left out.
nlohmann::json error_to_json(const ParseError& error);

}  // namespace connect2d::io
