// The two ε-clusterings agree label for label on the same stream: phase 1's
// evolution::GrowingEpsilonClusters (evolution/epsilon_clusters, heap, a k-d
// tree, any number of clusters) and the controller's ctl::FixedEpsilonClusters
// (evite/controller/clustering.hpp, fixed capacity, no heap, for the robot). Two exist because the controller may not allocate; this
// test keeps them one algorithm.
#include <cstdint>
#include <vector>

#include "check.hpp"
#include "evite/controller/clustering.hpp"
#include "evolution/epsilon_clusters.hpp"
#include "sim/rng.hpp"

namespace {

constexpr int kDim = 8;
constexpr int kCapacity = 4096;

// IR-like vectors: 60 prototype readings (each sensor near one of a few raw levels), each step one of them with
// noise of a few percent, so that clusters are many, close and within the fixed clustering's capacity
std::vector<float> stream(std::uint64_t seed, int n) {
  evite::sim::WorldRng rng(seed);
  const float levels[] = {67.0f, 150.0f, 400.0f, 1500.0f, 4095.0f};
  std::vector<float> protos(60 * kDim);
  for (auto& x : protos) x = levels[rng.next() % 5];
  std::vector<float> v(static_cast<std::size_t>(n) * kDim);
  for (int t = 0; t < n; ++t) {
    const float* p = protos.data() + (rng.next() % 60) * kDim;
    for (int d = 0; d < kDim; ++d) v[static_cast<std::size_t>(t) * kDim + d] = p[d] * float(1.0 + 0.08 * rng.normal());
  }
  return v;
}

}  // namespace

TEST_CASE("phase_1_and_the_controller_give_the_same_labels") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (double eps : {450.0, 900.0, 1500.0}) {
      const int n = 8000;
      const std::vector<float> xs = stream(seed, n);
      evite::evolution::GrowingEpsilonClusters grown(kDim, eps);
      static evite::ctl::FixedEpsilonClusters<kCapacity, kDim> fixed;
      CHECK(fixed.reset(float(eps)) == evite::ctl::Status::Ok);
      int founded = 0;
      for (int t = 0; t < n; ++t) {
        const float* x = xs.data() + static_cast<std::size_t>(t) * kDim;
        int label = -1;
        const evite::ctl::Status s = fixed.add(x, &label);
        CHECK(s == evite::ctl::Status::Ok);
        const int want = grown.assign(x);
        CHECK(label == want);
        founded = grown.size();
      }
      // many clusters, so the comparison is not trivial, and within the fixed one's capacity
      CHECK(founded > 50 && founded < kCapacity);
    }
  }
}

TEST_MAIN()
