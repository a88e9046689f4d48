// The phase-1 controller (docs/evolution.md): a 9-10-2 tanh network from IR readings to
// wheel speeds, whose flat weight vector is the genome that evolution mutates.
#pragma once

#include <array>

#include "sim/epuck.hpp"
#include "sim/robot_controller.hpp"

namespace evite::evolution {

/// The network's shape and the layout of its genome, a flat float32 vector of
/// kGenomeSize weights:
///
///   genome[h * kHiddenStride + i]   input i (0..7) to hidden unit h (0..9)
///   genome[h * kHiddenStride + 8]   bias of hidden unit h
///   genome[kOutputOffset + o * kOutputStride + h]   hidden h to output o (0: left, 1: right)
///   genome[kOutputOffset + o * kOutputStride + 10]  bias of output o
///
/// Input i is ps_i's raw value / 4095; output o is tanh(...) × 1000 steps/s.
namespace neural {
inline constexpr int kInputs = sim::epuck::kNumIR;                       ///< IR inputs
inline constexpr int kHidden = 10;                                       ///< tanh hidden units
inline constexpr int kOutputs = 2;                                       ///< wheels (left, right)
inline constexpr int kHiddenStride = kInputs + 1;                        ///< weights of one hidden unit, bias last
inline constexpr int kOutputStride = kHidden + 1;                        ///< weights of one output, bias last
inline constexpr int kOutputOffset = kHidden * kHiddenStride;            ///< first output weight
inline constexpr int kGenomeSize = kOutputOffset + kOutputs * kOutputStride;  ///< 112 weights
inline constexpr float kInputScale = 1.0f / float(sim::epuck::kIRMaxValue);  ///< raw IR to [0, 1]
inline constexpr float kOutputScale = float(sim::epuck::kMaxSpeed);      ///< tanh to steps/s
}  // namespace neural

/// A fixed-weight neural controller: no state between steps.
class NeuralController final : public sim::RobotController {
 public:
  using Genome = std::array<float, neural::kGenomeSize>;

  /// All weights zero (the robot stands still).
  NeuralController() { w_.fill(0.0f); }
  /// Copies `size` weights; throws std::invalid_argument unless size == kGenomeSize
  /// or a weight is not finite.
  NeuralController(const float* genome, int size) { set_genome(genome, size); }

  /// Replaces the weights (same checks as the constructor).
  void set_genome(const float* genome, int size);
  const Genome& genome() const { return w_; }

  /// ir: 8 raw values; wheels: (left, right) in [-1000, 1000] steps/s.
  void act(const float* ir, float* wheels) override;

 private:
  Genome w_;
};

}  // namespace evite::evolution
