// Epsilon-clustering and nearest-centre lookup.
#include "check.hpp"
#include "evite/controller/clustering.hpp"

using namespace evite::ctl;

static void test_epsilon_clustering_opens_clusters_beyond_epsilon() {
  EpsilonClustering<3, 2> e(10.0f);
  int idx = -1;
  const float a[2] = {0, 0}, b[2] = {6, 8}, c[2] = {6.1f, 8}, d[2] = {-20, 0}, f[2] = {100, 100};
  CHECK(e.add(a, &idx) == Status::Ok && idx == 0);
  CHECK(e.add(b, &idx) == Status::Ok && idx == 0);  // distance exactly epsilon: same cluster
  CHECK(e.add(c, &idx) == Status::Ok && idx == 1);  // 10.06 from centre 0, which never moved
  CHECK(e.add(d, &idx) == Status::Ok && idx == 2);
  CHECK_EQ(e.size(), 3);
  CHECK(e.add(f, &idx) == Status::CapacityExceeded);
  CHECK_EQ(e.size(), 3);
  CHECK_EQ(e.nearest(f), 1);
  const float near_a[2] = {1, 1};
  CHECK(e.add(near_a, &idx) == Status::Ok && idx == 0);  // full, but no new cluster needed
  const float nan2[2] = {0, __builtin_nanf("")};
  CHECK(e.add(nan2, &idx) == Status::NonFinite);
  CHECK(e.reset(-1.0f) == Status::BadParameter);
  CHECK(e.reset(5.0f) == Status::Ok && e.size() == 0 && e.nearest(a) == -1);
}

static void test_nearest_centre_ties_go_to_lowest_index() {
  const float centres[3 * 2] = {1, 0, -1, 0, 0, 5};
  const float v[2] = {0, 0};
  CHECK_EQ(nearest_centre<2>(centres, 3, v), 0);
  const float w[2] = {-0.5f, 0};
  CHECK_EQ(nearest_centre<2>(centres, 3, w), 1);
}

int main() {
  test_epsilon_clustering_opens_clusters_beyond_epsilon();
  test_nearest_centre_ties_go_to_lowest_index();
  return evite_test::report("test_clustering");
}
