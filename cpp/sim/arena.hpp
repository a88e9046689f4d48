// Arenas: walls as segments, a start pose and a coverage grid, read from the
// declarative `.arena` text format (docs/arena-format.md).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace evite::sim {

/// The arena format version this loader reads.
inline constexpr int kArenaFormatVersion = 1;

/// Limits of an arena file (docs/arena-format.md).
/// largest side of the bounds, metres: the checker rasterises the bounds at 2 mm
inline constexpr double kMaxArenaSide = 10.0;
/// largest magnitude of any coordinate, metres: Box2D works in float32 at 100 units per metre
inline constexpr double kMaxCoordinate = 100.0;
/// most walls in one arena (after boxes and polygons are expanded)
inline constexpr size_t kMaxWalls = 1000000;
/// most pairs of walls whose boxes, grown by kWallBoxMargin, overlap: a new world's first
/// step lists every such pair in Box2D's broadphase pair buffer (8 bytes each, grown by half)
inline constexpr long long kMaxWallPairs = 20000000;
/// Box2D 2.4's fat-box margin b2_aabbExtension (0.1 units) plus an edge's radius
/// b2_polygonRadius (0.01 units), at 100 units per metre (world.hpp), metres
inline constexpr double kWallBoxMargin = 0.0011;

/// A wall segment, metres, arena frame (+x right, +y up).
struct Segment {
  double x1, y1, x2, y2;
};

/// A planar pose: position in metres, heading in radians from +x, counter-clockwise.
struct Pose {
  double x = 0.0, y = 0.0, theta = 0.0;
};

/// A loaded arena.
struct Arena {
  std::string name;           ///< the arena's name, from its `name` key
  std::string source;         ///< the file it came from (or "<string>")
  double xmin = 0, ymin = 0;  ///< bounds, metres
  double xmax = 0, ymax = 0;
  Pose start;                 ///< the start pose of every epoch
  int grid = 100;             ///< coverage squares per side of the bounding square
  std::vector<Segment> walls; ///< every wall, boxes and polygons expanded

  /// side of the bounding square over which the coverage grid lies, metres
  double square_side() const { return (xmax - xmin) > (ymax - ymin) ? (xmax - xmin) : (ymax - ymin); }
};

/// A bad arena file: names the file, the line and the key at fault.
class ArenaError : public std::runtime_error {
 public:
  ArenaError(const std::string& file, int line, const std::string& key, const std::string& what);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// `s` as a message may quote it: at most `max_chars` bytes (then "..."), every byte
/// outside printable ASCII written as \xNN.
std::string printable(const std::string& s, size_t max_chars = static_cast<size_t>(-1));

/// Parses arena text; `source` names it in errors. Throws ArenaError.
Arena parse_arena(const std::string& text, const std::string& source);

/// Reads and parses an arena file. Throws ArenaError (also when it cannot be read).
Arena load_arena(const std::string& path);

/// Pairs of walls whose boxes, each grown by `margin` (m) on every side, overlap
/// (touching counts, as in Box2D's b2TestOverlap); O(n log n).
long long overlapping_wall_pairs(const std::vector<Segment>& walls, double margin);

/// Distance (m) from each cell centre (xs[i], ys[j]) to the nearest wall, capped at `cap`:
/// out[j * nx + i], every distance >= cap written as cap. Exact below the cap.
void distance_field(const Arena& arena, const double* xs, size_t nx, const double* ys, size_t ny, double cap, double* out);

/// Distance from point (px, py) to a segment, metres.
double distance_to_segment(const Segment& s, double px, double py);

/// Smallest distance from (px, py) to any wall of the arena, metres.
double distance_to_walls(const Arena& arena, double px, double py);

}  // namespace evite::sim
