// Coverage: p1, p2 and the visit maps against a brute-force count on hand-made trajectories.
#include <cmath>
#include <utility>
#include <vector>

#include "check.hpp"
#include "sim/coverage.hpp"
#include "sim/rng.hpp"

using namespace evite::sim;

static Arena square(double side, int grid) {
  Arena a;
  a.xmin = 0, a.ymin = 0, a.xmax = side, a.ymax = side;
  a.grid = grid;
  a.walls = {{0, 0, side, 0}};
  return a;
}

// brute force: a square is visited when its centre is inside the disk now and was not one step before
struct Brute {
  int n;
  double cell, r;
  std::vector<int> visits;
  std::vector<char> inside;
  Brute(int n_, double side, double r_) : n(n_), cell(side / n_), r(r_), visits(n_ * n_, 0), inside(n_ * n_, 0) {}
  void at(double x, double y) {
    for (int row = 0; row < n; ++row)
      for (int col = 0; col < n; ++col) {
        const double cx = (col + 0.5) * cell, cy = (row + 0.5) * cell;
        const bool in = (cx - x) * (cx - x) + (cy - y) * (cy - y) <= r * r;
        if (in && !inside[row * n + col]) ++visits[row * n + col];
        inside[row * n + col] = in;
      }
  }
  int count_at_least(int k) const {
    int c = 0;
    for (int v : visits) c += v >= k;
    return c;
  }
};

TEST_CASE("random walks: p1, p2 and the epoch map equal a brute-force count") {
  WorldRng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const double side = 0.6;
    const Arena a = square(side, 100);
    Coverage cov(a);
    Brute brute(100, side, 0.037);
    double x = 0.1 + 0.4 * rng.uniform(), y = 0.1 + 0.4 * rng.uniform(), th = 6.28 * rng.uniform();
    cov.begin_epoch(x, y);
    brute.at(x, y);
    for (int t = 0; t < 600; ++t) {
      th += 0.6 * (rng.uniform() - 0.5);
      const double step = 0.004 * rng.uniform() * (trial % 3 == 0 ? 5 : 1);
      x = std::fmin(side + 0.02, std::fmax(-0.02, x + step * std::cos(th)));  // may leave the grid
      y = std::fmin(side + 0.02, std::fmax(-0.02, y + step * std::sin(th)));
      cov.update(x, y);
      brute.at(x, y);
    }
    CHECK(cov.p1() == brute.count_at_least(1));
    CHECK(cov.p2() == brute.count_at_least(2));
    bool same = true;
    for (int k = 0; k < 100 * 100; ++k) same = same && cov.epoch_visits()[k] == brute.visits[k];
    CHECK(same);
  }
}

TEST_CASE("the disk's spans four rows at a time (AVX2) count what one row at a time counts, exactly") {
  // long walks over grids and radii of several sizes, some leaving the grid: every count and map the same
  WorldRng rng(9);
  for (int trial = 0; trial < 24; ++trial) {
    const int grid = trial % 4 == 0 ? 37 : (trial % 4 == 1 ? 100 : (trial % 4 == 2 ? 250 : 3));
    const double side = 0.3 + 0.5 * rng.uniform(), radius = trial % 3 == 0 ? 0.2 * rng.uniform() + 1e-4 : 0.037;
    const Arena a = square(side, grid);
    Coverage four(a, radius), one(a, radius);
    one.use_scalar_spans(true);
    for (int e = 0; e < 3; ++e) {
      double x = side * rng.uniform(), y = side * rng.uniform(), th = 6.28 * rng.uniform();
      four.begin_epoch(x, y);
      one.begin_epoch(x, y);
      for (int t = 0; t < 2000; ++t) {
        th += 0.6 * (rng.uniform() - 0.5);
        x = std::fmin(side + 0.05, std::fmax(-0.05, x + 0.006 * rng.uniform() * std::cos(th)));
        y = std::fmin(side + 0.05, std::fmax(-0.05, y + 0.006 * rng.uniform() * std::sin(th)));
        four.update(x, y);
        one.update(x, y);
      }
      CHECK(four.p1() == one.p1() && four.p2() == one.p2() && four.p1_run() == one.p1_run());
      CHECK(four.p2_run() == one.p2_run() && four.p2_run_epochs() == one.p2_run_epochs());
      CHECK(four.epoch_visits() == one.epoch_visits());
      CHECK(four.cumulative_visits() == one.cumulative_visits());
    }
  }
}

TEST_CASE("a robot at rest visits the squares under its disk once") {
  const Arena a = square(0.6, 100);
  Coverage cov(a);
  cov.begin_epoch(0.3, 0.3);
  for (int t = 0; t < 50; ++t) cov.update(0.3, 0.3);
  Brute b(100, 0.6, 0.037);
  b.at(0.3, 0.3);
  CHECK(cov.p1() == b.count_at_least(1));
  CHECK(cov.p1() > 100);  // about pi r^2 / cell^2 = 119
  CHECK(cov.p2() == 0);
}

TEST_CASE("going back and forth counts second visits; the cumulative map spans epochs") {
  const Arena a = square(0.6, 100);
  Coverage cov(a);
  cov.begin_epoch(0.1, 0.3);
  cov.update(0.3, 0.3);  // far jump: new squares
  cov.update(0.1, 0.3);  // back: the first disk's squares entered again
  Brute b(100, 0.6, 0.037);
  b.at(0.1, 0.3);
  b.at(0.3, 0.3);
  b.at(0.1, 0.3);
  CHECK(cov.p2() == b.count_at_least(2));
  CHECK(cov.p2() > 100);
  const int first_p1 = cov.p1();
  cov.begin_epoch(0.1, 0.3);
  CHECK(cov.p1() < first_p1);
  uint64_t total = 0;
  for (uint32_t v : cov.cumulative_visits()) total += v;
  int brute_total = 0;
  for (int v : b.visits) brute_total += v;
  CHECK(total == uint64_t(brute_total + cov.p1()));
}

TEST_CASE("the centre counts the squares it enters, once per entry") {
  // 10 x 10 squares of 0.1 m; the centre walks across squares by hand
  const Arena a = square(1.0, 10);
  Coverage cov(a, 0.037);
  cov.begin_epoch(0.05, 0.05);  // square (0, 0)
  cov.update(0.07, 0.05);       // still (0, 0): no new visit
  cov.update(0.15, 0.05);       // (0, 1)
  cov.update(0.25, 0.05);       // (0, 2)
  cov.update(0.15, 0.05);       // (0, 1) again
  cov.update(0.15, 0.15);       // (1, 1)
  cov.update(0.15, 0.05);       // (0, 1) a third time
  cov.update(1.20, 0.05);       // off the grid: nothing
  cov.update(0.05, 0.05);       // (0, 0) again
  CHECK(cov.p1_centre() == 4);  // (0,0), (0,1), (0,2), (1,1)
  CHECK(cov.p2_centre() == 2);  // (0,0), (0,1)
  cov.begin_epoch(0.55, 0.55);
  CHECK(cov.p1_centre() == 1 && cov.p2_centre() == 0);
}

TEST_CASE("run counts span epochs and follow the cumulative map") {
  const Arena a = square(0.6, 100);
  Coverage cov(a);
  Brute b(100, 0.6, 0.037);
  cov.begin_epoch(0.1, 0.3);
  b.at(0.1, 0.3);
  cov.update(0.3, 0.3);
  b.at(0.3, 0.3);
  const int epoch1 = cov.p1();
  CHECK(cov.p1_run() == epoch1 && cov.p2_run() == 0);
  // epoch 2 starts where epoch 1 began: its squares are second visits of the run, not of the epoch
  cov.begin_epoch(0.1, 0.3);
  b.inside.assign(b.inside.size(), 0);
  b.at(0.1, 0.3);
  CHECK(cov.p2() == 0);
  CHECK(cov.p1_run() == b.count_at_least(1) && cov.p1_run() == epoch1);
  CHECK(cov.p2_run() == b.count_at_least(2) && cov.p2_run() == cov.p1());
  int from_map1 = 0, from_map2 = 0;
  for (uint32_t v : cov.cumulative_visits()) {
    from_map1 += v >= 1;
    from_map2 += v >= 2;
  }
  CHECK(cov.p1_run() == from_map1 && cov.p2_run() == from_map2);
  cov.clear_cumulative();
  CHECK(cov.p1_run() == 0 && cov.p2_run() == 0);
}

TEST_CASE("epochs and the centre over a run: squares visited in two epochs, entered twice by the centre") {
  WorldRng rng(11);
  const double side = 0.6;
  const int n = 100;
  const Arena a = square(side, n);
  Coverage cov(a);
  const double cell = side / n;
  std::vector<int> epochs_of(n * n, 0), centre_entries(n * n, 0);
  for (int e = 0; e < 4; ++e) {
    Brute epoch(n, side, 0.037);
    double x = 0.3, y = 0.3, th = 6.28 * rng.uniform();
    int last_square = -1;
    auto centre_at = [&](double px, double py) {
      const int col = int(std::floor(px / cell)), row = int(std::floor(py / cell));
      const int sq = (col >= 0 && col < n && row >= 0 && row < n) ? row * n + col : -1;
      if (sq != last_square && sq >= 0) ++centre_entries[sq];
      last_square = sq;
    };
    cov.begin_epoch(x, y);
    epoch.at(x, y);
    centre_at(x, y);
    for (int t = 0; t < 300; ++t) {
      th += 0.8 * (rng.uniform() - 0.5);
      x = std::fmin(side - 0.01, std::fmax(0.01, x + 0.005 * std::cos(th)));
      y = std::fmin(side - 0.01, std::fmax(0.01, y + 0.005 * std::sin(th)));
      cov.update(x, y);
      epoch.at(x, y);
      centre_at(x, y);
    }
    for (int k = 0; k < n * n; ++k) epochs_of[k] += epoch.visits[k] > 0;
    int two_epochs = 0, centre1 = 0, centre2 = 0;
    for (int k = 0; k < n * n; ++k) {
      two_epochs += epochs_of[k] >= 2;
      centre1 += centre_entries[k] >= 1;
      centre2 += centre_entries[k] >= 2;
    }
    CHECK(cov.p2_run_epochs() == two_epochs);
    CHECK(cov.p1_run_centre() == centre1);
    CHECK(cov.p2_run_centre() == centre2);
    CHECK(cov.p2_run_epochs() <= cov.p2_run());  // two epochs mean two entries at least
    if (e == 0) CHECK(cov.p2_run_epochs() == 0);
  }
  CHECK(cov.p2_run_epochs() > 0);
  cov.clear_cumulative();
  CHECK(cov.p2_run_epochs() == 0 && cov.p1_run_centre() == 0 && cov.p2_run_centre() == 0);
}

// the brute force of an arena anywhere: squares of side cell from (x0, y0), the disk's visits and the centre's
// entries (a square entered when the centre moves into it from another square or from outside the grid)
struct Anywhere {
  int n;
  double x0, y0, cell, r;
  std::vector<int> visits, entries;
  std::vector<char> inside;
  int centre = -1;
  Anywhere(const Arena& a, double r_)
      : n(a.grid), x0(a.xmin), y0(a.ymin), cell(a.square_side() / a.grid), r(r_), visits(n * n, 0), entries(n * n, 0),
        inside(n * n, 0) {}
  void at(double x, double y) {
    for (int row = 0; row < n; ++row)
      for (int col = 0; col < n; ++col) {
        const double cx = x0 + (col + 0.5) * cell, cy = y0 + (row + 0.5) * cell;
        const bool in = (cx - x) * (cx - x) + (cy - y) * (cy - y) <= r * r;
        if (in && !inside[row * n + col]) ++visits[row * n + col];
        inside[row * n + col] = in;
      }
    const double c = std::floor((x - x0) / cell), w = std::floor((y - y0) / cell);
    const int sq = (c >= 0 && c < n && w >= 0 && w < n) ? int(w) * n + int(c) : -1;
    if (sq >= 0 && sq != centre) ++entries[sq];
    centre = sq;
  }
  static int at_least(const std::vector<int>& v, int k) {
    int c = 0;
    for (int x : v) c += x >= k;
    return c;
  }
};

TEST_CASE("an arena away from the origin, walks that leave the grid and jumps: the counts of a brute force") {
  WorldRng rng(17);
  const std::pair<double, double> corners[] = {{-1.3, 2.4}, {3.1, -0.7}, {-2.2, -5.0}, {0.9, 0.0}};
  for (int trial = 0; trial < 16; ++trial) {
    const auto [x0, y0] = corners[trial % 4];
    Arena a;
    a.xmin = x0, a.ymin = y0, a.xmax = x0 + 0.5, a.ymax = y0 + 0.4;  // a rectangle: the grid spans its longer side
    a.grid = trial % 2 ? 40 : 9;
    const double cell = a.square_side() / a.grid;
    const double radius = trial % 3 == 0 ? 0.6 * cell : 0.037;  // a disk that often covers one square of a row
    Coverage cov(a, radius);
    cov.use_scalar_spans(trial % 4 < 2);
    Anywhere brute(a, radius);
    double x = x0 + 0.25, y = y0 + 0.2, th = 0;
    cov.begin_epoch(x, y);
    brute.at(x, y);
    for (int t = 0; t < 500; ++t) {
      if (t % 7 == 3) {  // a jump anywhere, the grid's edges and beyond included
        x = x0 - 0.1 + 0.7 * rng.uniform();
        y = y0 - 0.1 + 0.7 * rng.uniform();
      } else {
        th += 0.8 * (rng.uniform() - 0.5);
        x += 0.01 * std::cos(th);
        y += 0.01 * std::sin(th);
      }
      cov.update(x, y);
      brute.at(x, y);
    }
    CHECK(cov.p1() == Anywhere::at_least(brute.visits, 1));
    CHECK(cov.p2() == Anywhere::at_least(brute.visits, 2));
    CHECK(cov.p1_centre() == Anywhere::at_least(brute.entries, 1));
    CHECK(cov.p2_centre() == Anywhere::at_least(brute.entries, 2));
    bool same = true;
    for (int k = 0; k < a.grid * a.grid; ++k) same = same && cov.epoch_visits()[size_t(k)] == brute.visits[size_t(k)];
    CHECK(same);
  }
}

TEST_CASE("a square whose centre is exactly a radius away is under the disk, by rows one at a time and four") {
  // squares of 0.25 m, a disk of 0.25 m at a square's centre: the squares above, below, left and right touch it
  Arena a;
  a.xmin = a.ymin = 0, a.xmax = a.ymax = 1;
  a.grid = 4;
  for (bool scalar : {true, false}) {
    Coverage cov(a, 0.25);
    cov.use_scalar_spans(scalar);
    cov.begin_epoch(0.375, 0.375);
    CHECK(cov.p1() == 5);
    const std::vector<uint16_t>& v = cov.epoch_visits();
    CHECK(v[1 * 4 + 1] == 1 && v[0 * 4 + 1] == 1 && v[2 * 4 + 1] == 1 && v[1 * 4 + 0] == 1 && v[1 * 4 + 2] == 1);
    CHECK(cov.p1_centre() == 1);
  }
}

TEST_CASE("the centre's first square counts from the epoch's start, wherever it is, and outside the grid none") {
  Arena a;
  a.xmin = a.ymin = 0, a.xmax = a.ymax = 1;
  a.grid = 10;
  Coverage cov(a);
  cov.begin_epoch(0.15, 0.05);  // square 1 (row 0, column 1)
  CHECK(cov.p1_centre() == 1 && cov.p1_run_centre() == 1);
  cov.update(-0.5, -0.5);  // outside: no square
  cov.update(-0.5, 0.05);
  CHECK(cov.p1_centre() == 1 && cov.p2_centre() == 0);
  cov.update(0.15, 0.05);  // back into square 1: its second entry
  CHECK(cov.p2_centre() == 1);
  cov.begin_epoch(0.05, 0.05);  // square 0
  CHECK(cov.p1_centre() == 1);
}

TEST_CASE("a radius that is not a positive finite number is refused") {
  const Arena a = square(0.6, 100);
  for (double bad : {0.0, -0.037, double(INFINITY), -double(INFINITY), double(NAN)})
    CHECK_THROWS_WITH(Coverage(a, bad), "Coverage radius must be > 0 m");
  Coverage ok(a, 1e-9);
  ok.begin_epoch(0.3, 0.3);
  CHECK(ok.p1() == 0);  // a point disk covers no square's centre
}

TEST_CASE("squares wider than a metre: a disk on a square's centre covers it, in every row") {
  // a 3 m arena of 2 x 2 squares of 1.5 m
  Arena a;
  a.xmin = a.ymin = 0, a.xmax = a.ymax = 3;
  a.grid = 2;
  for (bool scalar : {true, false})
    for (const auto& [x, y] : {std::pair<double, double>{0.75, 0.75}, {0.75, 2.25}, {2.25, 2.25}}) {
      Coverage cov(a);
      cov.use_scalar_spans(scalar);
      cov.begin_epoch(x, y);
      CHECK(cov.p1() == 1 && cov.p1_centre() == 1);
    }
}

TEST_MAIN()
