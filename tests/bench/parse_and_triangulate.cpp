// The whole-process baseline for scripts/bench-whole.sh: what a user of CGAL would write to
// triangulate a file of points. Reads "x y" lines (whitespace separated, '#' comments) with
// std::from_chars, builds CGAL::Delaunay_triangulation_2 (exact predicates, inexact
// constructions) by one range insert and prints the number of points and faces.
//
// usage: connect2d_parse_and_triangulate FILE
#include <charconv>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

bool space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == ',' || c == ';'; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: connect2d_parse_and_triangulate FILE\n");
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", argv[1]);
    return 1;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  std::vector<Kernel::Point_2> points;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    const char* line_end = p;
    while (line_end < end && *line_end != '\n') ++line_end;
    double v[2];
    int got = 0;
    while (p < line_end && got < 2 && *p != '#') {
      while (p < line_end && space(*p)) ++p;
      if (p == line_end || *p == '#') break;
      const auto [next, ec] = std::from_chars(p, line_end, v[got]);
      if (ec != std::errc()) {
        std::fprintf(stderr, "not a number at byte %td\n", p - text.data());
        return 1;
      }
      p = next;
      ++got;
    }
    if (got == 2) points.emplace_back(v[0], v[1]);
    p = line_end + 1;
  }
  CGAL::Delaunay_triangulation_2<Kernel> dt;
  dt.insert(points.begin(), points.end());
  std::printf("%zu points, %zu faces\n", points.size(), static_cast<std::size_t>(dt.number_of_faces()));
  return 0;
}
