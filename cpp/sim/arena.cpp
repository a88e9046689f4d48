#include "sim/arena.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "sim/epuck.hpp"

namespace evite::sim {

namespace {

// at most this many characters of a file's text are quoted in a message
constexpr size_t kQuoteChars = 32;

std::string format_error(const std::string& file, int line, const std::string& key, const std::string& what) {
  std::ostringstream os;
  os << file;
  if (line > 0) os << ":" << line;
  if (!key.empty()) os << ": key '" << printable(key, kQuoteChars) << "'";
  os << ": " << what;
  return os.str();
}

// offset of the first byte that is not UTF-8 text (a NUL counts as not text), or npos
size_t first_non_text_byte(const std::string& s) {
  size_t k = 0;
  while (k < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[k]);
    if (c == 0) return k;
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    if (n == 0 || k + n > s.size()) return k;
    for (size_t j = 1; j < n; ++j)
      if ((static_cast<unsigned char>(s[k + j]) >> 6) != 0x2) return k;
    k += n;
  }
  return std::string::npos;
}

std::vector<std::string> split(const std::string& s) {
  std::istringstream is(s);
  std::vector<std::string> tok;
  std::string t;
  while (is >> t) tok.push_back(t);
  return tok;
}

using Tokens = std::vector<std::string>;

// reads one file's statements into an Arena: one handler per key, then check_arena()
struct Parser {
  explicit Parser(const std::string& src) : source(src) {}
  const std::string& source;
  int line = 0;
  std::string key;
  Arena a;
  bool have_name = false, have_units = false, have_bounds = false, have_start = false;
  int bounds_line = 0, start_line = 0;
  std::vector<int> wall_lines;  // line of each wall, for the checks

  [[noreturn]] void fail(const std::string& what) const { throw ArenaError(source, line, key, what); }

  double number(const std::string& token) const {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (token.empty() || end != token.c_str() + token.size() || errno == ERANGE || !std::isfinite(v))
      fail("'" + printable(token, kQuoteChars) + "' is not a finite number");
    return v;
  }

  std::vector<double> numbers(const Tokens& tok, size_t count, const char* form) const {
    std::vector<double> out;
    for (size_t k = 1; k < tok.size(); ++k) out.push_back(number(tok[k]));
    if (out.size() != count)
      fail("expected " + std::to_string(count) + " numbers (" + form + "), got " + std::to_string(out.size()));
    return out;
  }

  void add_wall(const Segment& s) {
    if (a.walls.size() >= kMaxWalls) fail("more than " + std::to_string(kMaxWalls) + " walls (the limit)");
    a.walls.push_back(s);
    wall_lines.push_back(line);
  }

  // the first statement
  void on_version(const Tokens& tok) {
    if (tok[0] != "evite-arena") fail("the file must start with 'evite-arena <version>'");
    if (tok.size() != 2) fail("expected 'evite-arena <version>'");
    if (number(tok[1]) != kArenaFormatVersion)
      fail("unknown format version " + printable(tok[1], kQuoteChars) + " (this loader reads version " + std::to_string(kArenaFormatVersion) + ")");
  }

  void on_name(const Tokens& tok) {
    if (tok.size() != 2) fail("expected 'name <one word>'");
    a.name = tok[1];
    have_name = true;
  }

  void on_units(const Tokens& tok) {
    if (tok.size() != 2 || tok[1] != "m") fail("only 'units m' (metres) is supported");
    have_units = true;
  }

  void on_bounds(const Tokens& tok) {
    const auto v = numbers(tok, 4, "xmin ymin xmax ymax");
    for (double x : v)
      if (std::fabs(x) > kMaxCoordinate) {
        char what[128];
        std::snprintf(what, sizeof what, "%g is beyond the limit: every bound within +-%g m", x, kMaxCoordinate);
        fail(what);
      }
    if (!(v[2] > v[0] && v[3] > v[1])) fail("bounds must have xmax > xmin and ymax > ymin");
    if (v[2] - v[0] > kMaxArenaSide || v[3] - v[1] > kMaxArenaSide) {
      char what[160];
      std::snprintf(what, sizeof what, "the bounds are %g m x %g m; an arena is at most %g m on a side", v[2] - v[0],
                    v[3] - v[1], kMaxArenaSide);
      fail(what);
    }
    a.xmin = v[0], a.ymin = v[1], a.xmax = v[2], a.ymax = v[3];
    have_bounds = true;
    bounds_line = line;
  }

  void on_start(const Tokens& tok) {
    const auto v = numbers(tok, 3, "x y heading_degrees");
    a.start = Pose{v[0], v[1], v[2] * M_PI / 180.0};
    have_start = true;
    start_line = line;
  }

  void on_grid(const Tokens& tok) {
    const auto v = numbers(tok, 1, "squares per side");
    if (v[0] != std::floor(v[0]) || v[0] < 1 || v[0] > 4096) fail("grid must be a whole number in [1, 4096]");
    a.grid = static_cast<int>(v[0]);
  }

  void on_wall(const Tokens& tok) {
    const auto v = numbers(tok, 4, "x1 y1 x2 y2");
    add_wall({v[0], v[1], v[2], v[3]});
  }

  void on_box(const Tokens& tok) {
    const auto v = numbers(tok, 4, "x1 y1 x2 y2 of opposite corners");
    const double x1 = v[0], y1 = v[1], x2 = v[2], y2 = v[3];
    for (const Segment& s : {Segment{x1, y1, x2, y1}, Segment{x2, y1, x2, y2}, Segment{x2, y2, x1, y2}, Segment{x1, y2, x1, y1}})
      add_wall(s);
  }

  void chain(const Tokens& tok, bool closed) {
    if (tok.size() < 5 || (tok.size() - 1) % 2 != 0) fail("expected at least two x y points");
    std::vector<double> v;
    for (size_t k = 1; k < tok.size(); ++k) v.push_back(number(tok[k]));
    const size_t n = v.size() / 2;
    for (size_t k = 0; k + 1 < n; ++k) add_wall({v[2 * k], v[2 * k + 1], v[2 * k + 2], v[2 * k + 3]});
    if (closed) add_wall({v[2 * n - 2], v[2 * n - 1], v[0], v[1]});
  }
  void on_polygon(const Tokens& tok) { chain(tok, true); }
  void on_polyline(const Tokens& tok) { chain(tok, false); }

  void statement(const Tokens& tok, bool first) {
    key = tok[0];
    if (first) return on_version(tok);
    using Handler = void (Parser::*)(const Tokens&);
    static const std::pair<const char*, Handler> kHandlers[] = {
        {"name", &Parser::on_name},   {"units", &Parser::on_units}, {"bounds", &Parser::on_bounds},
        {"start", &Parser::on_start}, {"grid", &Parser::on_grid},   {"wall", &Parser::on_wall},
        {"box", &Parser::on_box},     {"polygon", &Parser::on_polygon}, {"polyline", &Parser::on_polyline},
    };
    for (const auto& [name, handler] : kHandlers)
      if (key == name) return (this->*handler)(tok);
    fail("unknown key");
  }

  // the whole-file checks, once every statement is read
  void check_arena(bool have_version) {
    line = 0;
    key.clear();
    if (!have_version) fail("empty file: expected 'evite-arena <version>'");
    for (const auto& [name, have] : {std::pair{"name", have_name}, {"units", have_units}, {"bounds", have_bounds},
                                     {"start", have_start}}) {
      key = name;
      if (!have) fail("missing key");
    }
    key = "wall";
    if (a.walls.empty()) fail("missing key: an arena needs at least one wall");

    constexpr double kTol = 1e-9;
    for (size_t k = 0; k < a.walls.size(); ++k) {
      const Segment& s = a.walls[k];
      for (double x : {s.x1, s.x2})
        for (double y : {s.y1, s.y2})
          if (x < a.xmin - kTol || x > a.xmax + kTol || y < a.ymin - kTol || y > a.ymax + kTol) {
            line = wall_lines[k];
            fail("wall point outside the bounds");
          }
    }
    const long long pairs = overlapping_wall_pairs(a.walls, kWallBoxMargin);
    if (pairs > kMaxWallPairs) {
      line = 0;
      fail(std::to_string(a.walls.size()) + " walls whose boxes overlap in " + std::to_string(pairs) +
           " pairs; the simulator takes at most " + std::to_string(kMaxWallPairs) +
           " (fewer walls, or fewer walls crossing one another)");
    }
    line = start_line;
    key = "start";
    if (a.start.x < a.xmin || a.start.x > a.xmax || a.start.y < a.ymin || a.start.y > a.ymax)
      fail("start outside the bounds");
    if (distance_to_walls(a, a.start.x, a.start.y) < epuck::kBodyRadius)
      fail("start inside a wall: the robot's disk (radius 0.037 m) overlaps a wall");
  }
};

// a Fenwick tree of counts over positions 0..n-1
struct Counts {
  std::vector<long long> tree;
  explicit Counts(size_t n) : tree(n + 1, 0) {}
  void add(size_t pos, long long d) {
    for (size_t k = pos + 1; k < tree.size(); k += k & (~k + 1)) tree[k] += d;
  }
  long long below(size_t pos) const {  // sum over positions < pos
    long long s = 0;
    for (size_t k = pos; k > 0; k -= k & (~k + 1)) s += tree[k];
    return s;
  }
};

}  // namespace

ArenaError::ArenaError(const std::string& file, int line, const std::string& key, const std::string& what)
    : std::runtime_error(format_error(printable(file), line, key, what)), file_(file), line_(line), key_(key) {}

std::string printable(const std::string& s, size_t max_chars) {
  std::string out;
  for (size_t k = 0; k < s.size() && k < max_chars; ++k) {
    const unsigned char c = static_cast<unsigned char>(s[k]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  if (s.size() > max_chars) out += "...";
  return out;
}

long long overlapping_wall_pairs(const std::vector<Segment>& walls, double margin) {
  // sweep along x: when a box opens, count the open boxes whose y interval meets its own
  const size_t n = walls.size();
  std::vector<double> lo_y(n), hi_y(n);
  struct Event {
    double x;
    int open;  // 0 opens before 1 closes at the same x: touching boxes overlap
    size_t wall;
  };
  std::vector<Event> events;
  events.reserve(2 * n);
  for (size_t k = 0; k < n; ++k) {
    const Segment& s = walls[k];
    lo_y[k] = std::fmin(s.y1, s.y2) - margin;
    hi_y[k] = std::fmax(s.y1, s.y2) + margin;
    events.push_back({std::fmin(s.x1, s.x2) - margin, 0, k});
    events.push_back({std::fmax(s.x1, s.x2) + margin, 1, k});
  }
  std::sort(events.begin(), events.end(),
            [](const Event& p, const Event& q) { return p.x != q.x ? p.x < q.x : p.open < q.open; });
  std::vector<double> ys(lo_y);
  ys.insert(ys.end(), hi_y.begin(), hi_y.end());
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  const auto rank = [&](double y) { return size_t(std::lower_bound(ys.begin(), ys.end(), y) - ys.begin()); };
  Counts by_lo(ys.size()), by_hi(ys.size());
  long long open = 0, pairs = 0;
  for (const Event& e : events) {
    const size_t lo = rank(lo_y[e.wall]), hi = rank(hi_y[e.wall]);
    if (e.open == 0) {
      // open boxes that end below this one starts, or start above this one ends, miss it
      const long long miss = by_hi.below(lo) + (open - by_lo.below(hi + 1));
      pairs += open - miss;
      by_lo.add(lo, 1), by_hi.add(hi, 1), ++open;
    } else {
      by_lo.add(lo, -1), by_hi.add(hi, -1), --open;
    }
  }
  return pairs;
}

void distance_field(const Arena& arena, const double* xs, size_t nx, const double* ys, size_t ny, double cap, double* out) {
  std::fill(out, out + nx * ny, cap);
  if (nx == 0 || ny == 0) return;
  // each wall updates only the cells within `cap` of its box (xs and ys ascend)
  for (const Segment& s : arena.walls) {
    const double bx0 = std::fmin(s.x1, s.x2) - cap, bx1 = std::fmax(s.x1, s.x2) + cap;
    const double by0 = std::fmin(s.y1, s.y2) - cap, by1 = std::fmax(s.y1, s.y2) + cap;
    const size_t i0 = size_t(std::lower_bound(xs, xs + nx, bx0) - xs), i1 = size_t(std::upper_bound(xs, xs + nx, bx1) - xs);
    const size_t j0 = size_t(std::lower_bound(ys, ys + ny, by0) - ys), j1 = size_t(std::upper_bound(ys, ys + ny, by1) - ys);
    for (size_t j = j0; j < j1; ++j)
      for (size_t i = i0; i < i1; ++i) {
        double& d = out[j * nx + i];
        d = std::fmin(d, distance_to_segment(s, xs[i], ys[j]));
      }
  }
}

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
  Parser p{source};
  p.a.source = source;
  const size_t bad = first_non_text_byte(text);
  if (bad != std::string::npos) {
    char what[96];
    std::snprintf(what, sizeof what, "not an arena file: byte 0x%02x at offset %zu is not UTF-8 text",
                  static_cast<unsigned char>(text[bad]), bad);
    p.fail(what);
  }
  std::istringstream in(text);
  std::string raw;
  bool have_version = false;
  while (std::getline(in, raw)) {
    ++p.line;
    const auto hash = raw.find('#');
    const Tokens tok = split(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (tok.empty()) continue;
    p.statement(tok, !have_version);
    have_version = true;
  }
  p.check_arena(have_version);
  return p.a;
}

Arena load_arena(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ArenaError(path, 0, "", std::string("cannot read the file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ArenaError(path, 0, "", "is a directory, not an arena file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ArenaError(path, 0, "", "cannot read the file");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw ArenaError(path, 0, "", "cannot read the file");
  return parse_arena(ss.str(), path);
}

}  // namespace evite::sim
