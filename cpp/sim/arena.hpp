// Arenas: walls as segments, a start pose and a coverage grid, read from the
// declarative `.arena` text format (docs/arena-format.md).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace evite::sim {

/// The arena format version this loader reads.
inline constexpr int kArenaFormatVersion = 1;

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

/// Parses arena text; `source` names it in errors. Throws ArenaError.
Arena parse_arena(const std::string& text, const std::string& source);

/// Reads and parses an arena file. Throws ArenaError (also when it cannot be read).
Arena load_arena(const std::string& path);

/// Distance from point (px, py) to a segment, metres.
double distance_to_segment(const Segment& s, double px, double py);

/// Smallest distance from (px, py) to any wall of the arena, metres.
double distance_to_walls(const Arena& arena, double px, double py);

}  // namespace evite::sim
