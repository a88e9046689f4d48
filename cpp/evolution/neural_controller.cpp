#include "evolution/neural_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace evite::evolution {

void NeuralController::set_genome(const float* genome, int size) {
  if (size != neural::kGenomeSize)
    throw std::invalid_argument("genome must have " + std::to_string(neural::kGenomeSize) + " weights, got " +
                                std::to_string(size));
  for (int k = 0; k < size; ++k)
    if (!std::isfinite(genome[k])) throw std::invalid_argument("genome weight " + std::to_string(k) + " is not finite");
  for (int k = 0; k < size; ++k) w_[k] = genome[k];
}

void NeuralController::act(const float* ir, float* wheels) {
  using namespace neural;
  // inputs scaled to [0, 1]
  float x[kInputs];
  for (int i = 0; i < kInputs; ++i) x[i] = ir[i] * kInputScale;

  // hidden layer: weights then bias, tanh
  float h[kHidden];
  for (int j = 0; j < kHidden; ++j) {
    const float* w = w_.data() + j * kHiddenStride;
    float a = w[kInputs];
    for (int i = 0; i < kInputs; ++i) a += w[i] * x[i];
    h[j] = std::tanh(a);
  }

  // output layer: tanh scaled to wheel speeds
  for (int o = 0; o < kOutputs; ++o) {
    const float* w = w_.data() + kOutputOffset + o * kOutputStride;
    float a = w[kHidden];
    for (int j = 0; j < kHidden; ++j) a += w[j] * h[j];
    wheels[o] = kOutputScale * std::tanh(a);
  }
}

}  // namespace evite::evolution
