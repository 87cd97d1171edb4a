#include "connect2d/io/points.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace connect2d::io {
namespace {

using Points = std::vector<Point>;

// Runs `fn`, expects a ParseError and returns it.
template <typename Fn>
ParseError parse_error_of(Fn fn) {
  try {
    fn();
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no ParseError thrown";
  return ParseError("", 0, 0, "", "");
}

ParseError text_error(const std::string& text) {
  return parse_error_of([&] { parse_points(text, "points.txt"); });
}

ParseError json_error(const std::string& text) {
  return parse_error_of([&] { parse_points(text, "points.json"); });
}

TEST(ParseText, SpacesTabsAndCommas) {
  const Points p = parse_points("1 2\n3\t4\n5,6\n7 , 8\n-1.5e1\t, +2.25\n", "t");
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p[0], (Point{1, 2}));
  EXPECT_EQ(p[1], (Point{3, 4}));
  EXPECT_EQ(p[2], (Point{5, 6}));
  EXPECT_EQ(p[3], (Point{7, 8}));
  EXPECT_EQ(p[4], (Point{-15, 2.25}));
}

TEST(ParseText, CommentsBlankLinesAndCrlf) {
  const Points p = parse_points("# header comment\r\n\r\n  1 2   # trailing\r\n\t\n#\n3 4\r\n5 6", "t");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], (Point{1, 2}));
  EXPECT_EQ(p[1], (Point{3, 4}));
  EXPECT_EQ(p[2], (Point{5, 6}));
}

TEST(ParseText, HeaderLineIsSkipped) {
  EXPECT_EQ(parse_points("x y\n1 2\n", "t").size(), 1u);
  EXPECT_EQ(parse_points("# comment first\nX,Y\r\n1,2\n", "t").size(), 1u);
  EXPECT_EQ(parse_points("\xEF\xBB\xBFx\ty\n1 2\n", "t").size(), 1u);
}

TEST(ParseText, HeaderOnlyOnTheFirstDataLine) {
  const ParseError e = text_error("1 2\nx y\n");
  EXPECT_EQ(e.line(), 2u);
}

TEST(ParseText, HeaderWithANumberIsAnError) {
  const ParseError e = text_error("x 1\n1 2\n");
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.column(), 1u);
}

TEST(ParseText, EmptyInputGivesNoPoints) {
  EXPECT_TRUE(parse_points("", "t").empty());
  EXPECT_TRUE(parse_points("# nothing\n\n", "t").empty());
}

TEST(ParseText, UnderflowBecomesZero) {
  const Points p = parse_points("1e-400 -1e-400\n", "t");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].x, 0.0);
  EXPECT_EQ(p[0].y, 0.0);
}

TEST(ParseText, ExampleDataFile) {
  std::ifstream in(std::string(CONNECT2D_TEST_DATA) + "/example-star.txt");
  ASSERT_TRUE(in) << "missing tests/data/example-star.txt";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(parse_points(text.str(), "example-star.txt").size(), 20u);
}

// Texts of several megabytes are read in two halves at once; the points, the header rule and the
// errors must be those of one reading from the start.
std::string large_text(std::size_t lines, const std::string& first = "") {
  std::string text = first;
  for (std::size_t i = 0; i < lines; ++i) text += std::to_string(i) + ".125 -" + std::to_string(i % 7) + "\n";
  return text;
}

TEST(ParseText, LargeTextsGiveEveryPointInOrder) {
  const std::string text = large_text(400000, "x y  # a header\n");
  ASSERT_GT(text.size(), std::size_t{5} << 20);
  const Points p = parse_points(text, "t");
  ASSERT_EQ(p.size(), 400000u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(p[i], (Point{static_cast<double>(i) + 0.125, -static_cast<double>(i % 7)})) << i;
  }
}

TEST(ParseText, LargeTextsWithOnlyCommentsInTheirFirstHalf) {
  std::string text(std::size_t{3} << 20, ' ');
  for (std::size_t i = 0; i < text.size(); i += 64) text[i] = '\n';
  text[1] = '#';  // the first line a comment, the others blank
  text += "X Y\n" + large_text(200000);
  const Points p = parse_points(text, "t");
  ASSERT_EQ(p.size(), 200000u);  // the header after the blank half is still skipped
  EXPECT_EQ(p[0], (Point{0.125, 0}));
}

TEST(ParseTextErrors, LargeTextsNameTheFirstErrorLine) {
  std::string text = large_text(400000);
  const std::size_t at = text.size() * 3 / 4;
  const std::size_t line = static_cast<std::size_t>(std::count(
                               text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n')) +
                           1;
  const std::size_t start = text.rfind('\n', at) + 1;
  text.replace(start, 1, "z");  // "z.125 -k": the line's first number is broken
  const ParseError e = text_error(text);
  EXPECT_EQ(e.line(), line);
  EXPECT_EQ(e.column(), 1u);
  // With an error in each half, the one in the first.
  text.replace(0, 1, "q");
  EXPECT_EQ(text_error(text).line(), 1u);
}

TEST(ParseTextErrors, NonNumericFieldNamesLineAndColumn) {
  const ParseError e = text_error("0 0\n1 0\n# comment\n1.0 abc\n");
  EXPECT_EQ(e.source(), "points.txt");
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.column(), 5u);
  EXPECT_STREQ(e.what(), "points.txt:4: expected two numbers, got \"1.0 abc\"");
}

TEST(ParseTextErrors, WrongNumberOfFields) {
  EXPECT_EQ(text_error("1 2\n3\n").line(), 2u);
  const ParseError three = text_error("1 2\n3 4 5\n");
  EXPECT_EQ(three.line(), 2u);
  EXPECT_EQ(three.column(), 5u);
  EXPECT_NE(std::string(three.what()).find("expected two numbers"), std::string::npos);
}

TEST(ParseTextErrors, MisplacedCommas) {
  EXPECT_EQ(text_error("1,,2\n").line(), 1u);
  EXPECT_EQ(text_error("0 0\n,1 2\n").line(), 2u);
  EXPECT_EQ(text_error("0 0\n0 1\n1 2,\n").line(), 3u);
}

TEST(ParseTextErrors, CrlfLineNumbers) {
  EXPECT_EQ(text_error("1 2\r\n3 4\r\n5 x\r\n").line(), 3u);
}

TEST(ParseTextErrors, PartialNumber) {
  EXPECT_EQ(text_error("1e 2\n").line(), 1u);
  EXPECT_EQ(text_error("0x10 2\n").line(), 1u);
  EXPECT_EQ(text_error("1 2\n+-1 2\n").line(), 2u);
}

TEST(ParseTextErrors, NanAndInfinityRejected) {
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "Infinity"}) {
    const ParseError e = text_error(std::string("0 0\n1 0\n0 ") + bad + "\n");
    EXPECT_EQ(e.line(), 3u) << bad;
    EXPECT_EQ(e.column(), 3u) << bad;
    EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("points.txt:3: ", 0), 0u) << e.what();
  }
}

TEST(ParseTextErrors, OutOfRangeRejected) {
  for (const char* bad : {"1e400", "-1e400", "1.7e309"}) {
    const ParseError e = text_error(std::string("0 0\n") + bad + " 1\n");
    EXPECT_EQ(e.line(), 2u) << bad;
    EXPECT_EQ(e.column(), 1u) << bad;
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
}

TEST(ParseTextErrors, LongLineIsCutInTheMessage) {
  const ParseError e = text_error("1 2\n" + std::string(500, 'a') + "\n");
  EXPECT_LT(std::string(e.what()).size(), 120u);
  EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
}

TEST(ParseJson, PointsObject) {
  const Points p =
      parse_points(R"({"points": [[0, 0], [1.5, -2], [3, 4e2]], "name": {"ignored": [1]}})", "j");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[1], (Point{1.5, -2}));
  EXPECT_EQ(p[2], (Point{3, 400}));
}

TEST(ParseJson, NulByteIsRefusedWhereItIs) {
  // nlohmann's reader would stop at the NUL and accept the document before it.
  const ParseError e = json_error(std::string("{\"points\": [[0,0],[1,0],[0,1]]}\n\0garbage", 40));
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.column(), 1u);
  EXPECT_NE(std::string(e.what()).find("NUL"), std::string::npos) << e.what();
}

TEST(ParseJson, CoordinateArrays) {
  const Points p = parse_points("  \n{\"x\": [0, 1, 2], \"y\": [5, 6, 7]}", "j");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], (Point{0, 5}));
  EXPECT_EQ(p[2], (Point{2, 7}));
}

TEST(ParseJson, BareArray) {
  const Points p = parse_points("[[0,0],[1,0],[0,1],[18446744073709551615, -9223372036854775807]]", "j");
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[2], (Point{0, 1}));
  EXPECT_DOUBLE_EQ(p[3].x, 18446744073709551615.0);
}

TEST(ParseJson, EmptyList) {
  EXPECT_TRUE(parse_points("[]", "j").empty());
}

TEST(ParseJson, DomMatchesStreaming) {
  const std::string text = R"({"x": [0, 1, 2], "y": [5, 6, 7]})";
  const Points streamed = parse_points(text, "j");
  const Points dom = points_from_json(nlohmann::json::parse(text), "j");
  ASSERT_EQ(streamed.size(), dom.size());
  for (std::size_t i = 0; i < dom.size(); ++i) EXPECT_EQ(streamed[i], dom[i]);
}

// The usual form (the point list first, numbers only) is read without the general JSON reader.
// Written with a key before "points", the same list goes through the general reader: both must
// give the same doubles, bit for bit (-0 is an integer there, and so 0).
TEST(ParseJson, UsualFormGivesTheGeneralReadersValues) {
  const std::string numbers[] = {"0",
                                 "-0",
                                 "-0.0",
                                 "7",
                                 "-7",
                                 "123456789012345678",
                                 "18446744073709551615",
                                 "18446744073709551616",
                                 "-9223372036854775808",
                                 "-9223372036854775809",
                                 "0.1",
                                 "-639.66042420064991",
                                 "1e5",
                                 "1E+5",
                                 "2.5e-3",
                                 "-1.7976931348623157e308",
                                 "4.9406564584124654e-324",
                                 "2.2250738585072014e-308",
                                 "123456789e-30",
                                 "0.30000000000000004",
                                 "99999999999999999999999999999e-10"};
  std::string list = "[";
  for (std::size_t i = 0; i < std::size(numbers); ++i) {
    list += (i ? ", [" : "[") + numbers[i] + ",\t" + numbers[(i * 7 + 3) % std::size(numbers)] + "]";
  }
  list += "]";
  const Points general = parse_points(R"({"name": "first", "points": )" + list + "}", "j");
  ASSERT_EQ(general.size(), std::size(numbers));
  for (const std::string& text :
       {list, "{\"points\": " + list + "}",
        "\xEF\xBB\xBF \n{ \"points\" :\r\n" + list + " , \"options\": {\"mode\": [1, 2]} }"}) {
    const PointsAndRest usual = parse_points_json_and_rest(text, "j");
    ASSERT_FALSE(usual.rest.empty()) << "not read in the usual form: " << text;
    ASSERT_EQ(usual.points.size(), general.size()) << text;
    for (std::size_t i = 0; i < general.size(); ++i) {
      EXPECT_EQ(std::signbit(usual.points[i].x), std::signbit(general[i].x)) << numbers[i];
      EXPECT_EQ(usual.points[i].x, general[i].x) << numbers[i];
      EXPECT_EQ(usual.points[i].y, general[i].y) << numbers[i];
    }
  }
  // Numbers too small for a double (0 or subnormal) are left to the general reader.
  EXPECT_EQ(parse_points("[[0, 1e-400]]", "j")[0].y, 0.0);
  EXPECT_FALSE(std::signbit(general[1].x));  // -0 as an integer
  EXPECT_TRUE(std::signbit(general[2].x));   // -0.0 as a double
}

// What is left for the reader of the other members: the document with the list written as [].
TEST(ParseJson, RestIsTheDocumentWithoutItsPointList) {
  EXPECT_EQ(
      parse_points_json_and_rest(R"({"points": [[0, 0], [1, 2]], "options": {"mode": "curves"}})", "j").rest,
      R"({"points": [], "options": {"mode": "curves"}})");
  EXPECT_EQ(parse_points_json_and_rest("[[0, 0], [1, 2]]\n", "j").rest, "[]\n");
  // Other forms are read by the general reader alone, and the document itself is what to read.
  const PointsAndRest other =
      parse_points_json_and_rest(R"({"options": {}, "points": [[0, 0], [1, 2]]})", "j");
  EXPECT_EQ(other.points.size(), 2u);
  EXPECT_TRUE(other.rest.empty());
  const PointsAndRest escaped = parse_points_json_and_rest(R"({"\u0070oints": [[0, 0], [1, 2]]})", "j");
  EXPECT_EQ(escaped.points.size(), 2u);
  EXPECT_TRUE(escaped.rest.empty());
}

// A document whose list is in the usual form but which is wrong after it gets the general
// reader's message, at the place in the document as sent.
TEST(ParseJsonErrors, UsualFormWithAnErrorAfterTheList) {
  const ParseError trailing = json_error("{\"points\": [[0, 0], [1, 0]]}\n  }");
  EXPECT_EQ(trailing.line(), 2u);
  EXPECT_EQ(trailing.column(), 3u);
  EXPECT_NE(std::string(json_error(R"({"points": [[0, 0]], "points": []})").what()).find("more than once"),
            std::string::npos);
  EXPECT_NE(std::string(json_error(R"({"points": [[0, 0]], "x": [1], "y": [2]})").what()).find("both"),
            std::string::npos);
  const ParseError late = json_error("{\"points\": [[0, 0], [1, 0]],\n \"options\": {\"mode\": tru}}");
  EXPECT_EQ(late.line(), 2u);
  EXPECT_EQ(std::string(late.what()).rfind("points.json:2:", 0), 0u) << late.what();
  // Numbers JSON does not allow are refused as before, wherever they are.
  EXPECT_EQ(json_error("[[0, 0], [01, 2]]").line(), 1u);
  EXPECT_EQ(json_error("[[0, 0], [1., 2]]").line(), 1u);
  EXPECT_EQ(json_error("[[0, 0], [+1, 2]]").line(), 1u);
  EXPECT_EQ(json_error("[[0, 0], [1, 2e]]").line(), 1u);
  EXPECT_EQ(json_error("[[0, 0], [1, 1e999]]").field(), "points[1][1]");
}

TEST(ParseJsonErrors, NonNumberNamesFieldAndIndex) {
  const ParseError e = json_error(R"({"points": [[0,0],[1,0],[0,1],[2,"a"]]})");
  EXPECT_EQ(e.field(), "points[3][1]");
  EXPECT_EQ(e.line(), 0u);
  EXPECT_STREQ(e.what(), "points.json: points[3][1] is not a number");
  EXPECT_EQ(json_error("[[0,0],[null,1]]").field(), "points[1][0]");
  EXPECT_EQ(json_error("[[0,0],[[1],1]]").field(), "points[1][0]");
  EXPECT_EQ(json_error(R"({"x": [0, true], "y": [0, 1]})").field(), "x[1]");
}

TEST(ParseJsonErrors, WrongShapes) {
  EXPECT_EQ(json_error("[[0,0],5]").field(), "points[1]");
  EXPECT_EQ(json_error("[[0,0],{\"x\":1}]").field(), "points[1]");
  EXPECT_EQ(json_error("[[0,0],[1]]").field(), "points[1]");
  EXPECT_EQ(json_error("[[0,0],[1,2,3]]").field(), "points[1]");
  EXPECT_EQ(json_error(R"({"points": 3})").field(), "points");
  EXPECT_EQ(json_error(R"({"points": {"a": 1}})").field(), "points");
  EXPECT_EQ(json_error(R"({"x": [1], "y": [1, 2]})").field(), "y");
  EXPECT_EQ(json_error(R"({"x": [1]})").field(), "y");
  EXPECT_NE(std::string(json_error(R"({"pts": []})").what()).find("expected"), std::string::npos);
  EXPECT_NE(std::string(json_error(R"({"points": [], "x": [], "y": []})").what()).find("both"),
            std::string::npos);
  EXPECT_NE(std::string(json_error(R"({"points": [], "points": []})").what()).find("more than once"),
            std::string::npos);
}

TEST(ParseJsonErrors, SyntaxErrorNamesLineAndColumn) {
  const ParseError e = json_error("{\"points\": [\n  [0, 0],\n  [1, 0],\n  [0, 1,\n]}");
  EXPECT_EQ(e.line(), 5u);
  EXPECT_EQ(e.column(), 1u);
  EXPECT_EQ(std::string(e.what()).rfind("points.json:5:1: invalid JSON: ", 0), 0u) << e.what();
  EXPECT_EQ(std::string(e.what()).find("[json.exception"), std::string::npos) << e.what();
  EXPECT_EQ(json_error("[[0,0]] trailing").line(), 1u);
}

TEST(ParseJsonErrors, NanAndInfinityAreNotJson) {
  EXPECT_EQ(json_error("[[0,0],\n[NaN,1]]").line(), 2u);
  EXPECT_EQ(json_error("[[0,0],\n[1,Infinity]]").line(), 2u);
}

TEST(ParseJsonErrors, OutOfRangeNamesFieldAndLine) {
  const ParseError e = json_error("{\"points\": [[0, 0],\n [1, 0],\n [0, 1e400]]}");
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.column(), 6u);
  EXPECT_EQ(e.field(), "points[2][1]");
  EXPECT_NE(std::string(e.what()).find("1e400"), std::string::npos);
  EXPECT_EQ(json_error(R"({"x": [0, -1e999], "y": [0, 1]})").field(), "x[1]");
}

TEST(ParseJsonErrors, DomVersionNamesField) {
  const nlohmann::json doc = nlohmann::json::parse(R"({"points": [[0,0],[1,0],[0,1],[2,"a"]]})");
  const ParseError e = parse_error_of([&] { points_from_json(doc, "body"); });
  EXPECT_EQ(e.field(), "points[3][1]");
  EXPECT_STREQ(e.what(), "body: points[3][1] is not a number");
  const nlohmann::json inf = {{"x", {0.0, std::numeric_limits<double>::infinity()}}, {"y", {0, 1}}};
  EXPECT_EQ(parse_error_of([&] { points_from_json(inf, "body"); }).field(), "x[1]");
}

}  // namespace
}  // namespace connect2d::io
