// Coverage (the paper's §4; docs/model.md): the arena's bounding square cut into grid × grid squares;
// a square is visited each time its centre enters the robot's disk.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/arena.hpp"

namespace evite::sim {

/// Per-epoch visit counts (p1, p2) by the disk and by the centre, run-long
/// counts (by the disk's entries, by the epochs a square was visited in, by the
/// centre's entries), and a cumulative visit map for one robot.
class Coverage {
 public:
  /// radius: the disk whose covering counts, metres (the robot's body by default).
  explicit Coverage(const Arena& arena, double radius = 0.037);

  /// Starts an epoch with the robot at (x, y): clears the epoch's counts; the
  /// squares under the disk count as entered. The cumulative map is kept.
  void begin_epoch(double x, double y);
  /// The robot is now at (x, y): squares whose centres entered the disk are visited once more.
  void update(double x, double y);

  /// squares visited at least once in this epoch
  int p1() const { return p1_; }
  /// squares visited at least twice in this epoch
  int p2() const { return p2_; }
  /// squares the robot's centre entered at least once in this epoch (each entry is one visit)
  int p1_centre() const { return p1c_; }
  /// squares the robot's centre entered at least twice in this epoch
  int p2_centre() const { return p2c_; }
  /// squares visited (by the disk) at least once since construction or clear_cumulative
  int p1_run() const { return p1r_; }
  /// squares visited (by the disk) at least twice since construction or clear_cumulative
  int p2_run() const { return p2r_; }
  /// squares visited (by the disk) in at least two epochs since construction or clear_cumulative
  int p2_run_epochs() const { return p2e_; }
  /// squares the centre entered at least once since construction or clear_cumulative
  int p1_run_centre() const { return p1rc_; }
  /// squares the centre entered at least twice since construction or clear_cumulative
  int p2_run_centre() const { return p2rc_; }
  int grid() const { return n_; }
  double cell() const { return cell_; }
  /// visits in this epoch, row-major: row = y index from the bottom, column = x index
  const std::vector<uint16_t>& epoch_visits() const { return epoch_; }
  /// visits over all epochs since construction (or clear_cumulative)
  const std::vector<uint32_t>& cumulative_visits() const { return cumulative_; }
  void clear_cumulative();
  /// Computes the disk's spans one row at a time even where AVX2 would do four at once (the tests compare both).
  void use_scalar_spans(bool scalar) { scalar_spans_ = scalar; }

 private:
  void visit(int row, int col);
  // the square under (x, y), row-major, or -1 outside the grid
  int square_of(double x, double y) const;
  // columns whose centres lie in the disk on a given row; empty when lo > hi
  void row_span(int row, double x, double y, int* lo, int* hi) const;
  // row_span of rows r0..r1 into span_lo_[row], span_hi_[row]: four rows at a time where the processor has AVX2,
  // which computes the same IEEE operations and so the same spans
  void row_spans(int r0, int r1, double x, double y);

  int n_;
  double x0_, y0_, cell_, radius_;
  int p1_ = 0, p2_ = 0;
  int p1c_ = 0, p2c_ = 0;
  int p1r_ = 0, p2r_ = 0;
  int p2e_ = 0;
  int p1rc_ = 0, p2rc_ = 0;
  int centre_square_ = -1;             // the square under the centre at the last update
  std::vector<uint16_t> centre_epoch_;  // centre entries per square in this epoch
  std::vector<uint32_t> centre_run_;    // centre entries per square since the run began
  std::vector<uint32_t> epochs_;        // epochs in which the disk visited each square
  std::vector<uint16_t> epoch_;
  std::vector<uint32_t> cumulative_;
  std::vector<int> lo_, hi_;  // the previous span per row
  std::vector<int> span_lo_, span_hi_;  // scratch of update(): the new span per row
  bool scalar_spans_ = false;
  int row_lo_ = 1 << 30, row_hi_ = -1;  // rows with a non-empty previous span
};

}  // namespace evite::sim
