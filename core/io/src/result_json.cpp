// Reading a Result back from the JSON that to_json writes (the answer of POST /v1/reconstruct).
// The document may come from another machine, so every member is type-checked and every index
// range-checked before it reaches a writer that indexes the points with it.
#include <cmath>
#include <limits>
#include <string>

#include "connect2d/io/json.hpp"

namespace connect2d::io {
namespace {

using nlohmann::json;

class Reader {
 public:
  Reader(std::string source, std::optional<std::size_t> point_count)
      : source_(std::move(source)), point_count_(point_count) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw ParseError(source_, 0, 0, field, field + " " + reason);
  }

  const json& member(const json& object, const std::string& field, const char* key) const {
    const auto it = object.find(key);
    if (it == object.end()) fail(join(field, key), "is missing");
    return *it;
  }

  const json* optional_member(const json& object, const char* key) const {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  const json& object(const json& v, const std::string& field) const {
    if (!v.is_object()) fail(field, "is not an object");
    return v;
  }

  const json& array(const json& v, const std::string& field) const {
    if (!v.is_array()) fail(field, "is not an array");
    return v;
  }

  bool boolean(const json& v, const std::string& field) const {
    if (!v.is_boolean()) fail(field, "is not true or false");
    return v.get<bool>();
  }

  std::string string(const json& v, const std::string& field) const {
    if (!v.is_string()) fail(field, "is not a string");
    return v.get<std::string>();
  }

  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "is not a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "is not finite");
    return d;
  }

  std::size_t count(const json& v, const std::string& field) const {
    if (v.is_number_unsigned()) return v.get<std::size_t>();
    if (v.is_number_integer() && v.get<std::int64_t>() >= 0) return static_cast<std::size_t>(v.get<std::int64_t>());
    fail(field, "is not a whole number of at least 0");
  }

  Index index(const json& v, const std::string& field) const {
    const std::size_t i = count(v, field);
    if (i > std::numeric_limits<Index>::max()) fail(field, "is not a point index");
    if (point_count_ && i >= *point_count_) {
      fail(field, "= " + std::to_string(i) + " is not below the number of points (" + std::to_string(*point_count_) +
                      ")");
    }
    return static_cast<Index>(i);
  }

  std::pair<Index, Index> pair(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 2) fail(field, "is not a pair of indices");
    return {index(v[0], field + "[0]"), index(v[1], field + "[1]")};
  }

  std::vector<Index> indices(const json& v, const std::string& field) const {
    array(v, field);
    std::vector<Index> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(index(v[i], item(field, i)));
    return out;
  }

  std::vector<Edge> edges(const json& v, const std::string& field) const {
    array(v, field);
    std::vector<Edge> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const auto [a, b] = pair(v[i], item(field, i));
      out.push_back({a, b});
    }
    return out;
  }

  void set_point_count(std::size_t n) { point_count_ = n; }
  bool has_point_count() const { return point_count_.has_value(); }

  static std::string join(const std::string& field, const char* key) {
    return field.empty() ? std::string(key) : field + "." + key;
  }
  static std::string item(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }

 private:
  std::string source_;
  std::optional<std::size_t> point_count_;
};

Stats read_stats(const Reader& r, const json& v) {
  r.object(v, "stats");
  Stats s;
  const auto count_of = [&](const char* key, std::size_t& out) {
    if (const json* m = r.optional_member(v, key)) out = r.count(*m, Reader::join("stats", key));
  };
  count_of("points", s.points);
  count_of("distinct_points", s.distinct_points);
  count_of("triangles", s.triangles);
  count_of("hull_points", s.hull_points);
  count_of("delaunay_flips", s.delaunay_flips);
  count_of("boundary_complex_edges", s.boundary_complex_edges);
  count_of("boundary_complex_components", s.boundary_complex_components);
  count_of("pruned_edges", s.pruned_edges);
  count_of("enclosing_triangles", s.enclosing_triangles);
  count_of("inflated_triangles", s.inflated_triangles);
  count_of("sculptured_triangles", s.sculptured_triangles);
  count_of("closing_edges", s.closing_edges);
  count_of("repairs", s.repairs);
  count_of("inserted", s.inserted);
  count_of("smoothed_edges", s.smoothed_edges);
  count_of("joined_holes", s.joined_holes);
  count_of("outliers", s.outliers);
  count_of("open_curves", s.open_curves);
  count_of("replaced_curves", s.replaced_curves);
  if (const json* m = r.optional_member(v, "boundary_length")) s.boundary_length = r.number(*m, "stats.boundary_length");
  if (const json* m = r.optional_member(v, "engine")) {
    const std::string name = r.string(*m, "stats.engine");
    const std::optional<DelaunayEngine> engine = parse_engine(name);
    if (!engine) r.fail("stats.engine", "= \"" + name + "\" is not a Delaunay engine");
    s.engine = *engine;
  }
  if (const json* m = r.optional_member(v, "fallback_reason")) s.fallback_reason = r.string(*m, "stats.fallback_reason");
  if (const json* t = r.optional_member(v, "times_ms")) {
    r.object(*t, "stats.times_ms");
    const auto time_of = [&](const char* key, double& out) {
      if (const json* m = r.optional_member(*t, key)) out = r.number(*m, Reader::join("stats.times_ms", key));
    };
    time_of("delaunay", s.times.delaunay_ms);
    time_of("boundary_complex", s.times.boundary_complex_ms);
    time_of("enclosing_boundary", s.times.enclosing_boundary_ms);
    time_of("inflate", s.times.inflate_ms);
    time_of("sculpture", s.times.sculpture_ms);
    time_of("repair", s.times.refine_ms);
    time_of("curves", s.times.curves_ms);
    time_of("total", s.times.total_ms);
  }
  return s;
}

}  // namespace

Result result_from_json(const nlohmann::json& document, std::optional<std::size_t> point_count,
                        std::string_view source_name) {
  Reader r(std::string(source_name), point_count);
  r.object(document, "the document");
  Result result;
  // Stats first: without an explicit count, stats.points bounds the indices.
  if (const json* s = r.optional_member(document, "stats")) {
    result.stats = read_stats(r, *s);
    if (!r.has_point_count() && s->contains("points")) r.set_point_count(result.stats.points);
  }
  const json& curves = r.array(r.member(document, "", "curves"), "curves");
  result.curves.reserve(curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const std::string field = Reader::item("curves", c);
    const json& curve = r.object(curves[c], field);
    Curve out;
    out.closed = r.boolean(r.member(curve, field, "closed"), field + ".closed");
    out.indices = r.indices(r.member(curve, field, "indices"), field + ".indices");
    result.curves.push_back(std::move(out));
  }
  if (const json* u = r.optional_member(document, "uncovered")) result.uncovered = r.indices(*u, "uncovered");
  if (const json* o = r.optional_member(document, "outliers")) result.outliers = r.indices(*o, "outliers");
  if (const json* d = r.optional_member(document, "duplicates")) {
    r.array(*d, "duplicates");
    result.duplicates.reserve(d->size());
    for (std::size_t i = 0; i < d->size(); ++i) result.duplicates.push_back(r.pair((*d)[i], Reader::item("duplicates", i)));
  }
  if (const json* f = r.optional_member(document, "fitted")) {
    r.array(*f, "fitted");
    result.fitted.reserve(f->size());
    for (std::size_t i = 0; i < f->size(); ++i) {
      const std::string field = Reader::item("fitted", i);
      const json& p = r.array((*f)[i], field);
      if (p.size() != 2) r.fail(field, "is not a pair of coordinates");
      result.fitted.push_back({r.number(p[0], field + "[0]"), r.number(p[1], field + "[1]")});
    }
  }
  if (const json* st = r.optional_member(document, "stages")) {
    r.object(*st, "stages");
    Stages stages;
    stages.boundary_complex = r.edges(r.member(*st, "stages", "boundary_complex"), "stages.boundary_complex");
    stages.enclosing_boundary = r.edges(r.member(*st, "stages", "enclosing_boundary"), "stages.enclosing_boundary");
    stages.inflated_boundary = r.edges(r.member(*st, "stages", "inflated_boundary"), "stages.inflated_boundary");
    stages.sculptured_boundary =
        r.edges(r.member(*st, "stages", "sculptured_boundary"), "stages.sculptured_boundary");
    result.stages = std::move(stages);
  }
  return result;
}

}  // namespace connect2d::io
