#include "connect2d/io/svg.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

namespace connect2d::io {
namespace {

constexpr double kCanvas = 1000;  // larger side of the data area, in canvas units
constexpr double kFont = 16;
constexpr double kCaptionBand = 32;

const char* const kCurveColour = "#1f4e9c";
const char* const kFillColour = "#9ec5fe";
const char* const kPointColour = "#222222";
const char* const kUncoveredColour = "#d62728";
const char* const kDuplicateColour = "#ff7f0e";
const char* const kOutlierColour = "#7f7f7f";

struct StageLayer {
  const char* id;
  const char* label;
  const char* colour;
  double width;  // relative to the curve's stroke width
  const std::vector<Edge>* edges;
};

// Appends `v` with two decimals, without trailing zeros: 1/100 of a canvas unit is 1e-5 of the
// data extent, below anything a viewer can show.
void put(std::string& out, double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 2);
  if (ec != std::errc()) {
    out += '0';
    return;
  }
  char* e = end;
  while (e[-1] == '0') --e;
  if (e[-1] == '.') --e;
  if (e - buf == 2 && buf[0] == '-' && buf[1] == '0') {  // "-0.00"
    out += '0';
    return;
  }
  out.append(buf, e);
}

void put_attr(std::string& out, const char* name, double v) {
  out += ' ';
  out += name;
  out += "=\"";
  put(out, v);
  out += '"';
}

void put_escaped(std::string& out, std::string_view text) {
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20) out += c;
    }
  }
}

std::string with_thousands(std::size_t n) {
  std::string digits = std::to_string(n);
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
    out += digits[i];
  }
  return out;
}

std::string format_ms(double ms) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, ms, std::chars_format::fixed, ms < 10 ? 2 : 1);
  return std::string(buf, r.ec == std::errc() ? r.ptr : buf) + " ms";
}

// Data coordinates to canvas coordinates, y up.
struct Frame {
  double min_x = 0;
  double min_y = 0;
  double max_y = 0;
  double scale = 1;
  double offset_x = 0;
  double offset_y = 0;
  bool y_down = false;
  double x(const Point& p) const { return offset_x + (p.x - min_x) * scale; }
  double y(const Point& p) const { return offset_y + (y_down ? p.y - min_y : max_y - p.y) * scale; }
};

void put_xy(std::string& out, const Frame& f, const Point& p) {
  put(out, f.x(p));
  out += ' ';
  put(out, f.y(p));
}

// "M x0 y0 x1 y1 ...": the vertices in order, without closing; nothing for no vertices.
void put_polyline(std::string& out, const Frame& f, const std::vector<Point>& points,
                  const std::vector<Index>& indices) {
  for (std::size_t i = 0; i < indices.size(); ++i) {
    out += i == 0 ? 'M' : ' ';
    put_xy(out, f, points[indices[i]]);
  }
}

void open_layer(std::string& out, const char* id, const char* label) {
  out += "<g id=\"";
  out += id;
  out += "\" class=\"layer\" inkscape:groupmode=\"layer\" inkscape:label=\"";
  out += label;
  out += "\"";
}

// A layer drawn in one stroke colour and width; the caller ends the start tag.
void open_stroked_layer(std::string& out, const char* id, const char* label, const char* colour, double width) {
  open_layer(out, id, label);
  out += " stroke=\"";
  out += colour;
  out += '"';
  put_attr(out, "stroke-width", width);
}

}  // namespace

std::string to_svg(const std::vector<Point>& points, const Result& result, const SvgOptions& options) {
  // Bounding box and mapping.
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = min_x;
  double max_x = -min_x;
  double max_y = -min_x;
  for (const Point& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  const bool background = !options.background_href.empty() && options.background_width > 0 &&
                          options.background_height > 0 && std::isfinite(options.background_x) &&
                          std::isfinite(options.background_y) && std::isfinite(options.background_width) &&
                          std::isfinite(options.background_height);
  if (background) {
    min_x = std::min(min_x, options.background_x);
    max_x = std::max(max_x, options.background_x + options.background_width);
    min_y = std::min(min_y, options.background_y);
    max_y = std::max(max_y, options.background_y + options.background_height);
  }
  if (!(min_x <= max_x)) min_x = max_x = min_y = max_y = 0;
  double extent = std::max(max_x - min_x, max_y - min_y);
  if (!(extent > 0) || !std::isfinite(extent)) extent = 1;
  Frame f;
  f.min_x = min_x;
  f.min_y = min_y;
  f.max_y = max_y;
  f.y_down = options.y_down;
  f.scale = kCanvas / extent;
  const double margin = std::max(0.0, options.margin) * kCanvas;
  const double data_w = (max_x - min_x) * f.scale;
  const double data_h = (max_y - min_y) * f.scale;
  const double width = std::max(data_w + 2 * margin, 600.0);  // room for the caption
  const double height = std::max(data_h + 2 * margin, 200.0) + kCaptionBand;
  f.offset_x = (width - data_w) / 2;
  f.offset_y = (height - kCaptionBand - data_h) / 2;

  // Stroke widths follow the mean length of the curve edges on the canvas, so dense inputs get
  // fine lines and sparse ones visible dots. An open curve of n points has n - 1 edges.
  std::size_t curve_vertices = 0;
  std::size_t curve_edges = 0;
  std::size_t open_curves = 0;
  for (const Curve& c : result.curves) {
    curve_vertices += c.indices.size();
    if (c.closed) {
      curve_edges += c.indices.size();
    } else {
      ++open_curves;
      if (!c.indices.empty()) curve_edges += c.indices.size() - 1;
    }
  }
  double spacing = curve_edges > 0
                       ? result.stats.boundary_length * f.scale / static_cast<double>(curve_edges)
                       : kCanvas / std::sqrt(static_cast<double>(std::max<std::size_t>(points.size(), 1)));
  if (!std::isfinite(spacing)) spacing = 10;
  const double line_w = std::clamp(0.2 * spacing, 0.15, 2.5);
  const double dot_d = std::clamp(0.45 * spacing, 0.4, 7.0);
  // The end points of open curves, larger than the point dots so that a stroke reads as a stroke
  // and not as an outline that lost an edge.
  const double end_d = std::clamp(0.9 * spacing, 0.8, 12.0);

  std::vector<StageLayer> stages;
  if (options.draw_stages && result.stages) {
    // Drawn in this order, widest first, so each stays visible under the next.
    stages.push_back(
        {"enclosing_boundary", "enclosing boundary B_e", "#f4a261", 3.0, &result.stages->enclosing_boundary});
    stages.push_back(
        {"inflated_boundary", "inflated boundary", "#2a9d8f", 2.0, &result.stages->inflated_boundary});
    stages.push_back({"sculptured_boundary", "sculptured boundary (before the repair)", "#be185d", 1.5,
                      &result.stages->sculptured_boundary});
    stages.push_back(
        {"boundary_complex", "boundary complex BC0", "#9b5de5", 1.0, &result.stages->boundary_complex});
  }

  std::string out;
  std::size_t estimate = 4096 + points.size() * 16 + curve_vertices * 30 + open_curves * 40 +
                         (result.uncovered.size() + result.outliers.size()) * 64 +
                         result.duplicates.size() * 48;
  for (const StageLayer& s : stages) estimate += s.edges->size() * 30;
  if (background) estimate += options.background_href.size() + 256;
  out.reserve(estimate);

  out +=
      "<svg xmlns=\"http://www.w3.org/2000/svg\" "
      "xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
      "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" version=\"1.1\"";
  put_attr(out, "width", std::max(1.0, options.width_px));
  put_attr(out, "height", std::max(1.0, options.width_px) * height / width);
  out += " viewBox=\"0 0 ";
  put(out, width);
  out += ' ';
  put(out, height);
  out += "\">\n<title>connect2d reconstruction</title>\n";
  out +=
      "<style>.layer{fill:none;stroke-linejoin:round;stroke-linecap:round}"
      "text{font-family:sans-serif;fill:#333}</style>\n";
  out += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  if (background) {
    const Point corner{options.background_x, options.y_down
                                                 ? options.background_y
                                                 : options.background_y + options.background_height};
    out += "<image id=\"background\"";
    put_attr(out, "x", f.x(corner));
    put_attr(out, "y", f.y(corner));
    put_attr(out, "width", options.background_width * f.scale);
    put_attr(out, "height", options.background_height * f.scale);
    out += " preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" xlink:href=\"";
    put_escaped(out, options.background_href);
    out += "\"/>\n";
  }

  // Each curve's path is written once, in <defs>, and drawn by reference: as the outline above the
  // stages and, when it is the only closed curve, as the fill beneath them. An open curve has no
  // closing segment (no Z) and is never filled; one of a single point is a zero-length segment,
  // which the round caps draw as a dot.
  std::size_t closed_curves = 0;
  std::size_t only_closed = 0;
  // With fitted positions (Options::denoise) the curves go through them; the dots stay at the input.
  const std::vector<Point>& curve_points = result.fitted.size() == points.size() ? result.fitted : points;
  out += "<defs>\n";
  for (std::size_t k = 0; k < result.curves.size(); ++k) {
    const Curve& c = result.curves[k];
    out += "<path id=\"curve-" + std::to_string(k) + "\" class=\"curve";
    if (!c.closed) out += " open";
    out += "\" d=\"";
    put_polyline(out, f, curve_points, c.indices);
    if (c.closed && !c.indices.empty()) {
      out += 'Z';
      ++closed_curves;
      only_closed = k;
    } else if (c.indices.size() == 1) {
      out += "h0";
    }
    out += "\"/>\n";
  }
  out += "</defs>\n";

  // Fill beneath everything. Several closed curves go into one even-odd path, so holes stay empty.
  open_layer(out, "fill", "fill");
  out += " style=\"fill:";
  out += kFillColour;
  out += ";fill-opacity:0.35;fill-rule:evenodd;stroke:none\">\n";
  if (closed_curves == 1) {
    out += "<use xlink:href=\"#curve-" + std::to_string(only_closed) + "\"/>\n";
  } else if (closed_curves > 1) {
    out += "<path d=\"";
    for (const Curve& c : result.curves) {
      if (!c.closed || c.indices.empty()) continue;
      put_polyline(out, f, curve_points, c.indices);
      out += 'Z';
    }
    out += "\"/>\n";
  }
  out += "</g>\n";

  for (const StageLayer& s : stages) {
    open_stroked_layer(out, s.id, s.label, s.colour, line_w * s.width);
    out += " stroke-opacity=\"0.85\">\n<path d=\"";
    for (const Edge& e : *s.edges) {
      out += 'M';
      put_xy(out, f, points[e.a]);
      out += 'L';
      put_xy(out, f, points[e.b]);
    }
    out += "\"/>\n</g>\n";
  }

  open_stroked_layer(out, "curves", "curves", kCurveColour, line_w);
  out += ">\n";
  for (std::size_t k = 0; k < result.curves.size(); ++k) {
    out += "<use xlink:href=\"#curve-" + std::to_string(k) + "\"/>\n";
  }
  out += "</g>\n";

  // Both ends of every open curve (the one point of a one-point curve), beneath the points so that
  // the input point stays visible on its end marker.
  if (open_curves > 0) {
    open_stroked_layer(out, "curve_ends", "ends of open curves", kCurveColour, end_d);
    out += ">\n<path d=\"";
    for (const Curve& c : result.curves) {
      if (c.closed || c.indices.empty()) continue;
      for (Index end : {c.indices.front(), c.indices.back()}) {
        out += 'M';
        put_xy(out, f, points[end]);
        out += "h0";
        if (c.indices.size() == 1) break;
      }
    }
    out += "\"/>\n</g>\n";
  }

  // Points as zero-length round-capped segments: one path instead of a million circles.
  if (options.draw_points) {
    open_stroked_layer(out, "points", "points", kPointColour, dot_d);
    out += ">\n<path d=\"";
    for (const Point& p : points) {
      out += 'M';
      put_xy(out, f, p);
      out += "h0";
    }
    out += "\"/>\n</g>\n";
  }

  if (!result.duplicates.empty()) {
    std::vector<Index> kept;
    kept.reserve(result.duplicates.size());
    for (const auto& d : result.duplicates) kept.push_back(d.second);
    std::sort(kept.begin(), kept.end());
    kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
    const double r = std::max(1.5 * dot_d, 1.5);
    open_stroked_layer(out, "duplicates", "duplicates", kDuplicateColour, std::max(0.5 * dot_d, 0.3));
    out += ">\n<path d=\"";
    for (Index i : kept) {
      out += 'M';
      put(out, f.x(points[i]) - r);
      out += ' ';
      put(out, f.y(points[i]) - r);
      out += 'l';
      put(out, 2 * r);
      out += ' ';
      put(out, 2 * r);
      out += 'm';
      put(out, -2 * r);
      out += " 0l";
      put(out, 2 * r);
      out += ' ';
      put(out, -2 * r);
    }
    out += "\"/>\n</g>\n";
  }

  // Points on no curve, each in a ring: uncovered ones, and stray points left off the curves.
  auto rings = [&](const char* id, const char* title, const char* colour, const std::vector<Index>& indices) {
    if (indices.empty()) return;
    const double r = std::max(2.0 * dot_d, 2.0);
    open_stroked_layer(out, id, title, colour, std::max(0.4 * dot_d, 0.4));
    out += ">\n";
    for (Index i : indices) {
      out += "<circle";
      put_attr(out, "cx", f.x(points[i]));
      put_attr(out, "cy", f.y(points[i]));
      put_attr(out, "r", r);
      out += "/>\n";
    }
    out += "</g>\n";
  };
  rings("uncovered", "uncovered points", kUncoveredColour, result.uncovered);
  rings("outliers", "outliers (stray points left off the curves)", kOutlierColour, result.outliers);

  // Legend, top left, listing what is drawn.
  struct Entry {
    std::string label;
    std::string colour;
    char kind;  // 'l' line, 'd' dot, 'r' ring, 'x' cross
  };
  std::vector<Entry> entries;
  entries.push_back({"curve", kCurveColour, 'l'});
  if (open_curves > 0) entries.push_back({"end of an open curve", kCurveColour, 'd'});
  for (const StageLayer& s : stages) entries.push_back({s.label, s.colour, 'l'});
  if (options.draw_points) entries.push_back({"points", kPointColour, 'd'});
  if (!result.uncovered.empty()) entries.push_back({"uncovered", kUncoveredColour, 'r'});
  if (!result.outliers.empty()) entries.push_back({"outlier", kOutlierColour, 'r'});
  if (!result.duplicates.empty()) entries.push_back({"duplicate", kDuplicateColour, 'x'});
  const double row = kFont * 1.35;
  out += "<g id=\"legend\" font-size=\"";
  put(out, kFont);
  out += "\">\n<rect x=\"6\" y=\"6\" width=\"220\"";
  put_attr(out, "height", row * static_cast<double>(entries.size()) + 10);
  out += " fill=\"#ffffff\" fill-opacity=\"0.8\" stroke=\"#cccccc\"/>\n";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const Entry& e = entries[i];
    const double cy = 11 + row * (static_cast<double>(i) + 0.5);
    switch (e.kind) {
      case 'l':
        out += "<line x1=\"14\" x2=\"40\"";
        put_attr(out, "y1", cy);
        put_attr(out, "y2", cy);
        out += " stroke=\"" + e.colour + "\" stroke-width=\"3\"/>\n";
        break;
      case 'd':
        out += "<circle cx=\"27\"";
        put_attr(out, "cy", cy);
        out += " r=\"3\" fill=\"" + e.colour + "\"/>\n";
        break;
      case 'r':
        out += "<circle cx=\"27\"";
        put_attr(out, "cy", cy);
        out += " r=\"5\" fill=\"none\" stroke=\"" + e.colour + "\" stroke-width=\"2\"/>\n";
        break;
      default:
        out += "<path d=\"M22 ";
        put(out, cy - 5);
        out += "l10 10m-10 0l10 -10\" stroke=\"" + e.colour + "\" stroke-width=\"2\"/>\n";
    }
    out += "<text x=\"48\"";
    put_attr(out, "y", cy + kFont * 0.35);
    out += '>';
    put_escaped(out, e.label);
    out += "</text>\n";
  }
  out += "</g>\n";

  // Caption: what was reconstructed, by which engine, how fast.
  std::string caption;
  if (!options.title.empty()) caption += options.title + " \u00b7 ";
  caption += with_thousands(result.stats.points) + " points \u00b7 " + with_thousands(result.curves.size()) +
             (result.curves.size() == 1 ? " curve" : " curves");
  if (open_curves > 0) caption += " (" + with_thousands(open_curves) + " open)";
  if (!result.uncovered.empty())
    caption += " \u00b7 " + with_thousands(result.uncovered.size()) + " uncovered";
  if (!result.outliers.empty())
    caption += " \u00b7 " + with_thousands(result.outliers.size()) +
               (result.outliers.size() == 1 ? " outlier" : " outliers");
  caption += " \u00b7 engine " + std::string(to_string(result.stats.engine));
  if (options.show_time) caption += " \u00b7 " + format_ms(result.stats.times.total_ms);
  out += "<text id=\"caption\" x=\"10\"";
  put_attr(out, "y", height - kCaptionBand / 2 + kFont * 0.35);
  out += " font-size=\"";
  put(out, kFont);
  out += "\">";
  put_escaped(out, caption);
  out += "</text>\n</svg>\n";
  return out;
}

}  // namespace connect2d::io
