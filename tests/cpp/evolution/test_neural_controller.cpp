// The phase-1 network: genome layout, scaling, and a brute-force oracle.
#include <cmath>
#include <vector>

#include "check.hpp"
#include "evolution/neural_controller.hpp"

using namespace evite::evolution;
using namespace evite::evolution::neural;

TEST_CASE("genome_has_112_weights") { CHECK(kGenomeSize == 10 * 9 + 2 * 11); }

TEST_CASE("zero_genome_stands_still") {
  NeuralController c;
  const float ir[8] = {4095, 67, 67, 67, 67, 67, 67, 4095};
  float w[2] = {1, 1};
  c.act(ir, w);
  CHECK(w[0] == 0.0f && w[1] == 0.0f);
}

TEST_CASE("output_biases_alone_set_each_wheel") {
  std::vector<float> g(kGenomeSize, 0.0f);
  g[kOutputOffset + kHidden] = 0.5f;                  // left bias
  g[kOutputOffset + kOutputStride + kHidden] = -1.0f;  // right bias
  NeuralController c(g.data(), kGenomeSize);
  const float ir[8] = {67, 67, 67, 67, 67, 67, 67, 67};
  float w[2];
  c.act(ir, w);
  CHECK_NEAR(w[0], 1000.0 * std::tanh(0.5), 1e-3);
  CHECK_NEAR(w[1], -1000.0 * std::tanh(1.0), 1e-3);
}

TEST_CASE("matches_a_brute_force_forward_pass") {
  std::vector<float> g(kGenomeSize);
  for (int k = 0; k < kGenomeSize; ++k) g[k] = float(std::sin(0.7 * k + 0.3));
  NeuralController c(g.data(), kGenomeSize);
  const float ir[8] = {4095, 2133, 1465, 601, 383, 234, 158, 67};
  float w[2];
  c.act(ir, w);
  // oracle: weights read straight from the documented layout, in double
  double h[10];
  for (int j = 0; j < 10; ++j) {
    double a = g[j * 9 + 8];
    for (int i = 0; i < 8; ++i) a += double(g[j * 9 + i]) * ir[i] / 4095.0;
    h[j] = std::tanh(a);
  }
  for (int o = 0; o < 2; ++o) {
    double a = g[90 + o * 11 + 10];
    for (int j = 0; j < 10; ++j) a += double(g[90 + o * 11 + j]) * h[j];
    CHECK_NEAR(w[o], 1000.0 * std::tanh(a), 1e-2);
  }
}

TEST_CASE("wrong_size_or_nan_genome_is_refused") {
  std::vector<float> g(kGenomeSize, 0.0f);
  CHECK_THROWS_WITH(NeuralController(g.data(), 111), "112 weights, got 111");
  g[5] = std::nanf("");
  CHECK_THROWS_WITH(NeuralController(g.data(), kGenomeSize), "weight 5 is not finite");
}

TEST_MAIN()
