#include "connect2d/io/json.hpp"

#include "connect2d/io/curve_roles.hpp"

namespace connect2d::io {
namespace {

nlohmann::json edge_list(const std::vector<Edge>& edges) {
  nlohmann::json out = nlohmann::json::array();
  out.get_ref<nlohmann::json::array_t&>().reserve(edges.size());
  for (const Edge& e : edges) out.push_back({e.a, e.b});
  return out;
}

nlohmann::json stats_json(const Stats& s, bool with_times) {
  nlohmann::json out = {
      {"points", s.points},
      {"distinct_points", s.distinct_points},
      {"triangles", s.triangles},
      {"hull_points", s.hull_points},
      {"delaunay_flips", s.delaunay_flips},
      {"boundary_complex_edges", s.boundary_complex_edges},
      {"boundary_complex_components", s.boundary_complex_components},
      {"pruned_edges", s.pruned_edges},
      {"enclosing_triangles", s.enclosing_triangles},
      {"inflated_triangles", s.inflated_triangles},
      {"sculptured_triangles", s.sculptured_triangles},
      {"closing_edges", s.closing_edges},
      {"repairs", s.repairs},
      {"inserted", s.inserted},
      {"smoothed_edges", s.smoothed_edges},
      {"joined_holes", s.joined_holes},
      {"outliers", s.outliers},
      {"open_curves", s.open_curves},
      {"replaced_curves", s.replaced_curves},
      {"boundary_length", s.boundary_length},
      {"engine", to_string(s.engine)},
  };
  if (!s.fallback_reason.empty()) out["fallback_reason"] = s.fallback_reason;
  if (!with_times) return out;
  out["times_ms"] = {
      {"delaunay", s.times.delaunay_ms},
      {"boundary_complex", s.times.boundary_complex_ms},
      {"enclosing_boundary", s.times.enclosing_boundary_ms},
      {"inflate", s.times.inflate_ms},
      {"sculpture", s.times.sculpture_ms},
      {"repair", s.times.refine_ms},
      {"curves", s.times.curves_ms},
      {"total", s.times.total_ms},
  };
  return out;
}

}  // namespace

nlohmann::json to_json(const Result& result, bool with_stages, bool with_times) {
  nlohmann::json curves = nlohmann::json::array();
  for (const Curve& c : result.curves) curves.push_back({{"closed", c.closed}, {"indices", c.indices}});

  nlohmann::json duplicates = nlohmann::json::array();
  for (const auto& [dropped, kept] : result.duplicates) duplicates.push_back({dropped, kept});

  nlohmann::json out = {
      {"curves", std::move(curves)},
      {"uncovered", result.uncovered},
      {"outliers", result.outliers},
      {"duplicates", std::move(duplicates)},
      {"stats", stats_json(result.stats, with_times)},
  };
  if (!result.fitted.empty()) {
    nlohmann::json fitted = nlohmann::json::array();
    for (const Point& p : result.fitted) fitted.push_back({p.x, p.y});
    out["fitted"] = std::move(fitted);
  }
  if (with_stages && result.stages) {
    out["stages"] = {
        {"boundary_complex", edge_list(result.stages->boundary_complex)},
        {"enclosing_boundary", edge_list(result.stages->enclosing_boundary)},
        {"inflated_boundary", edge_list(result.stages->inflated_boundary)},
        {"sculptured_boundary", edge_list(result.stages->sculptured_boundary)},
    };
  }
  return out;
}

nlohmann::json to_json(const std::vector<Point>& points, const Result& result, bool with_stages, bool with_times) {
  nlohmann::json out = to_json(result, with_stages, with_times);
  const std::vector<std::optional<std::uint32_t>> parent = enclosing_curves(points, result.curves);
  nlohmann::json& curves = out["curves"];
  for (std::size_t c = 0; c < result.curves.size(); ++c) {
    // As curve_roles() decides, from the chain of curves around this one.
    bool odd = false;
    for (std::optional<std::uint32_t> p = parent[c]; p; p = parent[*p]) odd = !odd;
    const CurveRole role = !result.curves[c].closed ? CurveRole::open : odd ? CurveRole::hole : CurveRole::outer;
    curves[c]["role"] = to_string(role);
    curves[c]["parent"] = parent[c] ? nlohmann::json(*parent[c]) : nlohmann::json(nullptr);
  }
  return out;
}

nlohmann::json error_to_json(const Error& error) {
  nlohmann::json body = {{"code", to_string(error.code())}, {"message", error.what()}};
  if (error.index()) body["details"] = {{"index", *error.index()}};
  return {{"error", std::move(body)}};
}

nlohmann::json error_to_json(const ParseError& error) {
  nlohmann::json details = {{"source", error.source()}};
  if (error.line() > 0) details["line"] = error.line();
  if (error.column() > 0) details["column"] = error.column();
  if (!error.field().empty()) details["field"] = error.field();
  return {{"error", {{"code", "parse_error"}, {"message", error.what()}, {"details", std::move(details)}}}};
}

}  // namespace connect2d::io
