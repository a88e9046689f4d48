// Arena files: the shipped ones load; each kind of bad file is refused with its file, line and key.
#include <string>

#include "check.hpp"
#include "sim/arena.hpp"

using namespace evite::sim;

static const std::string kGood =
    "evite-arena 1\nname t\nunits m\nbounds 0 0 1 1\nstart 0.5 0.5 90\nbox 0 0 1 1\n";

TEST_CASE("shipped arenas load with their names") {
  for (const char* n : {"easy", "graph", "maze", "field"}) {
    const Arena a = load_arena(std::string(EVITE_ARENAS_DIR) + "/" + n + ".arena");
    CHECK(a.name == n);
    CHECK(a.walls.size() >= 4);
    CHECK(a.grid == 100);
  }
}

TEST_CASE("a good file parses, box sugar gives four walls, heading in degrees") {
  const Arena a = parse_arena(kGood, "t.arena");
  CHECK(a.walls.size() == 4);
  CHECK_NEAR(a.start.theta, 1.5707963, 1e-6);
  CHECK_NEAR(a.square_side(), 1.0, 1e-12);
}

TEST_CASE("polygon closes itself, polyline does not") {
  const Arena a = parse_arena(kGood + "polygon 0.1 0.1 0.2 0.1 0.2 0.2\npolyline 0.7 0.7 0.8 0.7 0.8 0.8\n", "t.arena");
  CHECK(a.walls.size() == 4 + 3 + 2);
}

TEST_CASE("missing key is refused naming it") {
  CHECK_THROWS_WITH(parse_arena("evite-arena 1\nname t\nunits m\nbounds 0 0 1 1\nbox 0 0 1 1\n", "f.arena"),
                    "f.arena: key 'start': missing key");
  CHECK_THROWS_WITH(parse_arena("evite-arena 1\nname t\nbounds 0 0 1 1\nstart .5 .5 0\nbox 0 0 1 1\n", "f.arena"),
                    "key 'units'");
}

TEST_CASE("wall outside the bounds is refused with its line") {
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.5 0.5 1.5 0.5\n", "f.arena"), "f.arena:7: key 'wall': wall point outside the bounds");
}

TEST_CASE("start inside a wall is refused") {
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.5 0.4 0.5 0.6\n", "f.arena"), "f.arena:5: key 'start': start inside a wall");
}

TEST_CASE("unknown version is refused") {
  CHECK_THROWS_WITH(parse_arena("evite-arena 2\n", "f.arena"), "f.arena:1: key 'evite-arena': unknown format version 2");
  CHECK_THROWS_WITH(parse_arena("name x\n", "f.arena"), "must start with 'evite-arena <version>'");
}

TEST_CASE("non-numeric value is refused naming the token") {
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.1 0.1 abc 0.2\n", "f.arena"), "f.arena:7: key 'wall': 'abc' is not a finite number");
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.1 0.1 nan 0.2\n", "f.arena"), "is not a finite number");
  CHECK_THROWS_WITH(parse_arena(kGood + "wall 0.1 0.1 0.2\n", "f.arena"), "expected 4 numbers");
}

TEST_CASE("unknown key and unreadable file are refused") {
  CHECK_THROWS_WITH(parse_arena(kGood + "door 1 2\n", "f.arena"), "f.arena:7: key 'door': unknown key");
  CHECK_THROWS_WITH(load_arena("/nonexistent/x.arena"), "/nonexistent/x.arena: cannot read the file");
}

TEST_MAIN()
