#include "sim/arena.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "sim/epuck.hpp"

namespace evite::sim {

namespace {

std::string format_error(const std::string& file, int line, const std::string& key, const std::string& what) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ":" << line;
  if (!key.empty()) os << ": key '" << key << "'";
  os << ": " << what;
  return os.str();
}

struct Parser {
  const std::string& source;
  int line = 0;
  std::string key;

  [[noreturn]] void fail(const std::string& what) const { throw ArenaError(source, line, key, what); }

  double number(const std::string& token) const {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (token.empty() || end != token.c_str() + token.size() || errno == ERANGE || !std::isfinite(v))
      fail("'" + token + "' is not a finite number");
    return v;
  }

  std::vector<double> numbers(const std::vector<std::string>& tok, size_t first) const {
    std::vector<double> out;
    for (size_t k = first; k < tok.size(); ++k) out.push_back(number(tok[k]));
    return out;
  }

  void expect_count(const std::vector<double>& v, size_t n, const char* form) const {
    if (v.size() != n) fail("expected " + std::to_string(n) + " numbers (" + form + "), got " + std::to_string(v.size()));
  }
};

std::vector<std::string> split(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> tok;
  std::string t;
  while (is >> t) tok.push_back(t);
  return tok;
}

}  // namespace

ArenaError::ArenaError(const std::string& file, int line, const std::string& key, const std::string& what)
    : std::runtime_error(format_error(file, line, key, what)), file_(file), line_(line), key_(key) {}

double distance_to_segment(const Segment& s, double px, double py) {
  const double dx = s.x2 - s.x1, dy = s.y2 - s.y1;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - s.x1) * dx + (py - s.y1) * dy) / len2 : 0.0;
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  const double qx = s.x1 + t * dx - px, qy = s.y1 + t * dy - py;
  return std::sqrt(qx * qx + qy * qy);
}

double distance_to_walls(const Arena& arena, double px, double py) {
  double best = INFINITY;
  for (const Segment& s : arena.walls) best = std::fmin(best, distance_to_segment(s, px, py));
  return best;
}

Arena parse_arena(const std::string& text, const std::string& source) {
  Arena a;
  a.source = source;
  Parser p{source, 0, {}};
  std::istringstream in(text);
  std::string raw;
  bool have_version = false, have_name = false, have_bounds = false, have_start = false, have_units = false;
  int start_line = 0;
  std::vector<int> wall_lines;  // line of each wall, for the bounds check

  while (std::getline(in, raw)) {
    ++p.line;
    const auto hash = raw.find('#');
    const std::vector<std::string> tok = split(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (tok.empty()) continue;
    p.key = tok[0];

    // the first statement is the format line
    if (!have_version) {
      if (tok[0] != "evite-arena") p.fail("the file must start with 'evite-arena <version>'");
      if (tok.size() != 2) p.fail("expected 'evite-arena <version>'");
      const double v = p.number(tok[1]);
      if (v != kArenaFormatVersion)
        p.fail("unknown format version " + tok[1] + " (this loader reads version " + std::to_string(kArenaFormatVersion) + ")");
      have_version = true;
      continue;
    }

    const std::string& key = tok[0];
    if (key == "name") {
      if (tok.size() != 2) p.fail("expected 'name <one word>'");
      a.name = tok[1];
      have_name = true;
    } else if (key == "units") {
      if (tok.size() != 2 || tok[1] != "m") p.fail("only 'units m' (metres) is supported");
      have_units = true;
    } else if (key == "bounds") {
      auto v = p.numbers(tok, 1);
      p.expect_count(v, 4, "xmin ymin xmax ymax");
      if (!(v[2] > v[0] && v[3] > v[1])) p.fail("bounds must have xmax > xmin and ymax > ymin");
      a.xmin = v[0], a.ymin = v[1], a.xmax = v[2], a.ymax = v[3];
      have_bounds = true;
    } else if (key == "start") {
      auto v = p.numbers(tok, 1);
      p.expect_count(v, 3, "x y heading_degrees");
      a.start = Pose{v[0], v[1], v[2] * M_PI / 180.0};
      have_start = true;
      start_line = p.line;
    } else if (key == "grid") {
      auto v = p.numbers(tok, 1);
      p.expect_count(v, 1, "squares per side");
      if (v[0] != std::floor(v[0]) || v[0] < 1 || v[0] > 4096) p.fail("grid must be a whole number in [1, 4096]");
      a.grid = static_cast<int>(v[0]);
    } else if (key == "wall") {
      auto v = p.numbers(tok, 1);
      p.expect_count(v, 4, "x1 y1 x2 y2");
      a.walls.push_back({v[0], v[1], v[2], v[3]});
      wall_lines.push_back(p.line);
    } else if (key == "box") {
      auto v = p.numbers(tok, 1);
      p.expect_count(v, 4, "x1 y1 x2 y2 of opposite corners");
      const double x1 = v[0], y1 = v[1], x2 = v[2], y2 = v[3];
      for (const Segment& s : {Segment{x1, y1, x2, y1}, Segment{x2, y1, x2, y2}, Segment{x2, y2, x1, y2}, Segment{x1, y2, x1, y1}}) {
        a.walls.push_back(s);
        wall_lines.push_back(p.line);
      }
    } else if (key == "polygon" || key == "polyline") {
      auto v = p.numbers(tok, 1);
      if (v.size() < 4 || v.size() % 2 != 0) p.fail("expected at least two x y points");
      const size_t n = v.size() / 2;
      for (size_t k = 0; k + 1 < n; ++k) {
        a.walls.push_back({v[2 * k], v[2 * k + 1], v[2 * k + 2], v[2 * k + 3]});
        wall_lines.push_back(p.line);
      }
      if (key == "polygon") {
        a.walls.push_back({v[2 * n - 2], v[2 * n - 1], v[0], v[1]});
        wall_lines.push_back(p.line);
      }
    } else {
      p.fail("unknown key");
    }
  }

  // whole-file checks
  p.line = 0;
  p.key.clear();
  if (!have_version) p.fail("empty file: expected 'evite-arena <version>'");
  p.key = "name";
  if (!have_name) p.fail("missing key");
  p.key = "units";
  if (!have_units) p.fail("missing key");
  p.key = "bounds";
  if (!have_bounds) p.fail("missing key");
  p.key = "start";
  if (!have_start) p.fail("missing key");
  p.key = "wall";
  if (a.walls.empty()) p.fail("missing key: an arena needs at least one wall");

  constexpr double kTol = 1e-9;
  for (size_t k = 0; k < a.walls.size(); ++k) {
    const Segment& s = a.walls[k];
    for (double x : {s.x1, s.x2})
      for (double y : {s.y1, s.y2})
        if (x < a.xmin - kTol || x > a.xmax + kTol || y < a.ymin - kTol || y > a.ymax + kTol) {
          p.line = wall_lines[k];
          p.fail("wall point outside the bounds");
        }
  }
  p.line = start_line;
  p.key = "start";
  if (a.start.x < a.xmin || a.start.x > a.xmax || a.start.y < a.ymin || a.start.y > a.ymax)
    p.fail("start outside the bounds");
  if (distance_to_walls(a, a.start.x, a.start.y) < epuck::kBodyRadius)
    p.fail("start inside a wall: the robot's disk (radius 0.037 m) overlaps a wall");
  return a;
}

Arena load_arena(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ArenaError(path, 0, "", "cannot read the file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_arena(ss.str(), path);
}

}  // namespace evite::sim
