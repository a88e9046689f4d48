// The EvITE phase-2 controller (Zhang & Sebag 2014, section 3.2-3.3):
// nearest-centre discretisation, the S(i, j) sliding windows with O(1)
// entropy and staying-probability updates, the babbling / curious /
// exploratory modes, motor sampling inside the chosen action cluster
// (table_file.hpp holds the table file: its writer reads a controller through
// the inspection accessors, its reader installs a file through install_table).
//
// Everything lives inside the object; nothing allocates, throws or uses RTTI.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include <Eigen/Core>

#include "evite/controller/clustering.hpp"
#include "evite/controller/entropy.hpp"
#include "evite/controller/rng.hpp"
#include "evite/controller/status.hpp"
#include "evite/fields/field.hpp"
#include "evite/robot/ir.hpp"
#include "evite/robot/sensor_model.hpp"

namespace evite::ctl {

/// The three ways of choosing an action cluster (paper section 3.3).
enum class Mode : std::uint8_t {
  Babbling = 0,     ///< every |Z(i, j)| below the threshold: uniform action
  Curious = 1,      ///< maximise (1 - alpha) Q(i, j) + alpha (1 - Pr(stay | i, j))
  Exploratory = 2,  ///< least chosen action of the last mu visits of state i
};
inline constexpr int kModeCount = 3;

using robot::IrTable;
using robot::SensorSpace;

/// When a state is in babbling mode (the paper's section 3.3: "a state
/// where few actions have been tried"), Z(i, j) being the window of pair
/// (i, j) and T the babbling threshold.
enum class BabbleTest : std::uint8_t {
  AllBelow = 0,     ///< while |Z(i, j)| < T for every action j
  SomeUntried = 1,  ///< while some action j has |Z(i, j)| = 0 (T unused)
  SumBelow = 2,     ///< while the sum over j of |Z(i, j)| < T
};
inline constexpr int kBabbleTestCount = 3;

/// How the motor vector follows the chosen action cluster.
enum class MotorVector : std::uint8_t {
  Redraw = 0,  ///< a new decision and a new draw in the cluster every step
  Hold = 1,    ///< while the state stays that of the previous step, keep its action and motor vector
};
inline constexpr int kMotorVectorCount = 2;

/// "all_below", "some_untried", "sum_below".
constexpr const char* option_name(BabbleTest t) {
  return t == BabbleTest::SomeUntried ? "some_untried" : (t == BabbleTest::SumBelow ? "sum_below" : "all_below");
}
constexpr int option_count(BabbleTest) { return kBabbleTestCount; }
/// "redraw", "hold".
constexpr const char* option_name(MotorVector m) { return m == MotorVector::Hold ? "hold" : "redraw"; }
constexpr int option_count(MotorVector) { return kMotorVectorCount; }

/// The controller's run-time parameters, one line each: name, type, default,
/// range, unit, meaning, and the table file's header byte that holds it
/// (evite/fields/field.hpp); the sensor space, raw by default (code 0, as a
/// table file without options holds it), and the IR table are the sensor
/// model's (evite/robot/sensor_model.hpp). configure() and the table file's reader check
/// them (check_params; the rules beyond a field's own range are written
/// there), the table file stores each at its byte, and the Python binding
/// takes and gives them by these names. docs/model.md, "Adding a parameter".
#define EVITE_CONTROLLER_PARAMS(F)                                                                                   \
  F(lam, std::uint32_t, 500, fields::within(1, 65535), "entries",                                                   \
    "S(i, j) window length lambda: next states kept per (state, action) pair; at most the build's Lambda", 36)       \
  F(mu, std::uint32_t, 60, fields::within(1, 65535), "visits",                                                      \
    "mu-window length: visits of a state whose actions the exploratory mode counts; at most the build's Mu", 40)     \
  F(alpha, float, 0.5f, fields::within(0, 1), "", "weight of the leaving term in the curious score", 52)            \
  F(curious_probability, float, 0.95f, fields::within(0, 1), "", "probability of the curious mode once out of babbling", \
    56)                                                                                                              \
  F(babble_threshold, std::uint32_t, 0,                                                                             \
    fields::at_least(0, "<= lam (babble_test sum_below: <= lam x n_a), and >= 1 in a table file"),                  \
    "entries", "the babbling test's threshold T; 0 means lam", 44)                                                   \
  F(sample_tries, std::uint32_t, 16, fields::within(0, 65535), "draws",                                             \
    "motor draws inside the cluster's box before taking its centre", 48)                                             \
  F(eps_sensor, float, 450.0f, fields::above(0), "sensor-space units",                                              \
    "the sensor epsilon of the discretisation (recorded in the table file, not used by a step)", 60)                 \
  F(eps_motor, float, 150.0f, fields::above(0), "steps/s",                                                          \
    "the motor epsilon of the discretisation (recorded in the table file, not used by a step)", 64)                  \
  EVITE_SENSOR_MODEL_FIELDS(F, SensorSpace::Raw, 68, 69)                                                           \
  F(babble_test, BabbleTest, BabbleTest::AllBelow, fields::kOptions, "",                                             \
    "when a state babbles: every |Z(i, j)| below the threshold, some action never tried, or the sum of |Z(i, j)| "  \
    "below the threshold", 70)                                                                                       \
  F(motor_vector, MotorVector, MotorVector::Redraw, fields::kOptions, "",                                            \
    "a new decision and motor vector every step, or both held while the state stays", 71)

/// Run-time parameters of a controller (EVITE_CONTROLLER_PARAMS); checked by configure().
struct ControllerParams {
  EVITE_CONTROLLER_PARAMS(EVITE_FIELD_MEMBER)
};
EVITE_FIELD_TABLE(ControllerParams, EVITE_CONTROLLER_PARAMS)

/// The bytes a controller keeps its parameters in: as many as the table file's header gives them (bytes 36 to 79,
/// table_format.hpp), so that a parameter the header has room for changes neither the file's layout nor the
/// controller's size.
inline constexpr std::size_t kParamsRoom = 44;
static_assert(sizeof(ControllerParams) <= kParamsRoom, "the parameters outgrow the table file's header");

namespace detail {
template <std::size_t N>
struct Spare {
  unsigned char bytes[N] = {};
};
template <>
struct Spare<0> {};
}  // namespace detail

/// ControllerParams in a block of kParamsRoom bytes, the rest zero.
struct StoredParams : ControllerParams, detail::Spare<kParamsRoom - sizeof(ControllerParams)> {
  StoredParams& operator=(const ControllerParams& p) {
    static_cast<ControllerParams&>(*this) = p;
    return *this;
  }
};
static_assert(sizeof(StoredParams) == kParamsRoom, "the parameters' block is the header's room");

/// What step() decided, for logging and tests.
struct Decision {
  int state = -1;            ///< sensor cluster i of the current reading
  int action = -1;           ///< chosen action cluster j
  Mode mode = Mode::Babbling;
  int draws = 0;             ///< motor draws made; draws == sample_tries and used_centre when all missed
  bool used_centre = false;  ///< the motor vector is the cluster centre (held steps: that of the held decision)
  float score = 0.0f;        ///< curious score of the chosen action (0 in the other modes and held steps)
  bool held = false;         ///< motor_vector hold: the previous step's decision and motor vector were kept
};

/// Where a controller keeps its S(i, j) windows: Pairs rows of Lambda
/// slots of type T, row p at row(p). This one keeps them inside the
/// controller object; a firmware may give a type of its own whose rows live
/// in other memory regions (the same three members, no state needed).
template <class T, int Pairs, int Lambda>
struct InlineWindows {
  T* row(int p) { return data_ + static_cast<std::size_t>(p) * Lambda; }
  const T* row(int p) const { return data_ + static_cast<std::size_t>(p) * Lambda; }
  void clear() { std::memset(data_, 0, sizeof data_); }
  T data_[static_cast<std::size_t>(Pairs) * Lambda];
};

/// The EvITE controller with compiled capacities.
///
/// MaxS, MaxA: most sensor / action clusters; Lambda: longest S(i, j)
/// window; Mu: longest per-state action window; SDim, MDim: sensor and
/// motor dimensions (8 IR sensors, 2 wheels on the e-puck); Windows: where
/// the S(i, j) windows live (InlineWindows: inside the object).
template <int MaxS, int MaxA, int Lambda, int Mu, int SDim = 8, int MDim = 2,
          template <class, int, int> class Windows = InlineWindows>
class Controller {
  static_assert(MaxS >= 1 && MaxS <= 65535, "sensor clusters are stored as 16-bit indices in the table file");
  static_assert(MaxA >= 1 && MaxA <= 65535, "action clusters are stored as 16-bit indices in the table file");
  static_assert(Lambda >= 1 && Lambda <= 65535, "window positions and counts are 16-bit");
  static_assert(Mu >= 1 && Mu <= 65535, "mu-window positions and counts are 16-bit");
  static_assert(SDim >= 1 && MDim >= 1, "vectors need at least one dimension");

 public:
  using StateIndex = std::conditional_t<(MaxS <= 256), std::uint8_t, std::uint16_t>;
  using ActionIndex = std::conditional_t<(MaxA <= 256), std::uint8_t, std::uint16_t>;
  using WindowCount = std::conditional_t<(Lambda <= 255), std::uint8_t, std::uint16_t>;
  using MuCount = std::conditional_t<(Mu <= 255), std::uint8_t, std::uint16_t>;
  // per-state babbling counter: pairs counted, or the sum of window sizes (at most MaxA * Lambda)
  using BabbleCount =
      std::conditional_t<(static_cast<long long>(MaxA) * Lambda <= 65535), std::uint16_t, std::uint32_t>;

  static constexpr int kMaxSensorClusters = MaxS;
  static constexpr int kMaxActionClusters = MaxA;
  static constexpr int kLambda = Lambda;
  static constexpr int kMu = Mu;
  static constexpr int kSensorDim = SDim;
  static constexpr int kMotorDim = MDim;

  /// An unconfigured controller whose generator starts from seed.
  explicit Controller(std::uint64_t seed = 0) : rng_(seed) { clear_all(0, 0); }

  /// Set the discretisation and parameters and empty every table.
  /// Centres and boxes are row-major: sensor_centres[i * SDim + d],
  /// motor_centres / box_lo / box_hi[j * MDim + d]. Boxes bound the
  /// members of each action cluster (lo <= hi).
  /// The Outcome names a parameter the field table or check_params refused.
  Outcome configure(const ControllerParams& params, int n_s, int n_a, const float* sensor_centres,
                    const float* motor_centres, const float* box_lo, const float* box_hi) {
    if (n_s <= 0 || n_a <= 0) return Status::BadParameter;
    if (n_s > MaxS || n_a > MaxA) return Status::CapacityExceeded;
    ControllerParams p = params;
    const Outcome checked = check_params(&p, static_cast<std::uint32_t>(n_a));
    if (!checked.ok()) return checked;
    if (!sensor_centres || !motor_centres || !box_lo || !box_hi) return Status::BadParameter;
    if (!all_finite(sensor_centres, n_s * SDim) || !all_finite(motor_centres, n_a * MDim) ||
        !all_finite(box_lo, n_a * MDim) || !all_finite(box_hi, n_a * MDim))
      return Status::NonFinite;
    for (int k = 0; k < n_a * MDim; ++k)
      if (!(box_lo[k] <= box_hi[k])) return Status::BadParameter;
    install(p, n_s, n_a, sensor_centres, motor_centres, box_lo, box_hi);
    return Status::Ok;
  }

  /// Replace the discretisation, parameters and windows by those of table t
  /// (table_file.hpp's load_table passes a file that validate_table accepted
  /// for this type): counts and entropies are recomputed from the windows
  /// and mode counts restart at zero. t gives params(), n_s(), n_a(), the
  /// row-major centres and boxes sensor_centres()[k], motor_centres()[k],
  /// box_lo()[k], box_hi()[k], and the windows oldest first: window_size(i,
  /// j), window_state(i, j, age), mu_window_size(i), mu_window_action(i,
  /// age). Only the sizes are asserted: t must have been checked.
  template <class Table>
  void install_table(const Table& t) {
    const ControllerParams& p = t.params();
    const int n_s = t.n_s(), n_a = t.n_a();
    EVITE_CTL_ASSERT(n_s >= 1 && n_s <= MaxS && n_a >= 1 && n_a <= MaxA);
    EVITE_CTL_ASSERT(p.lam <= static_cast<std::uint32_t>(Lambda) && p.mu <= static_cast<std::uint32_t>(Mu));
    install(p, n_s, n_a, t.sensor_centres(), t.motor_centres(), t.box_lo(), t.box_hi());
    for (int i = 0; i < n_s; ++i)
      for (int j = 0; j < n_a; ++j) {
        const int n = t.window_size(i, j);
        for (int age = 0; age < n; ++age) record_transition(i, j, t.window_state(i, j, age));
      }
    for (int i = 0; i < n_s; ++i) {
      const int n = t.mu_window_size(i);
      for (int age = 0; age < n; ++age) push_mu(i, t.mu_window_action(i, age));
    }
  }

  /// Check p against the ranges of its field table and the rules below, for
  /// n_a action clusters and this build's capacities; babble_threshold 0
  /// becomes lam. The Outcome names the first field refused.
  static Outcome check_params(ControllerParams* p, std::uint32_t n_a) {
    if (const char* bad = out_of_range(*p)) return {Status::BadParameter, bad};
    if (p->lam > static_cast<std::uint32_t>(Lambda)) return {Status::CapacityExceeded, "lam"};
    if (p->mu > static_cast<std::uint32_t>(Mu)) return {Status::CapacityExceeded, "mu"};
    if (p->babble_threshold == 0) p->babble_threshold = p->lam;
    const std::uint64_t most =
        p->babble_test == BabbleTest::SumBelow ? std::uint64_t{p->lam} * n_a : std::uint64_t{p->lam};
    if (p->babble_threshold > most) return {Status::BadParameter, "babble_threshold"};
    return Status::Ok;
  }

  /// Restart the generator from a seed.
  void reseed(std::uint64_t seed) { rng_.reseed(seed); }

  /// Forget the previous (state, action), so that the next step records no
  /// transition; call at the start of every epoch.
  void begin_epoch() { has_prev_ = false; }

  /// One control step: classify the sensor reading (SDim floats) to state
  /// i, record the transition (previous state, previous action) -> i,
  /// choose a mode and an action cluster j, and write a motor vector drawn
  /// inside cluster j to motor_out (MDim floats).
  Status step(const float* sensors, float* motor_out, Decision* info = nullptr) {
    if (n_s_ == 0) return Status::NotConfigured;
    if (!sensors || !motor_out) return Status::BadParameter;
    if (!all_finite(sensors, SDim)) return Status::NonFinite;
    if (has_prev_ && far_tables_) prefetch_transition(prev_i_, prev_j_);
    const int i = lookup(sensors);
    // far tables: the transition from another state changes nothing the decision for state i reads (that state's
    // babbling counter and scores, its mu-window, the generator), so it is recorded after the decision, its count
    // fetched from memory meanwhile; a transition from state i itself is recorded first
    const bool record_after = far_tables_ && has_prev_ && prev_i_ != i;
    const int from_i = prev_i_, from_j = prev_j_;
    if (record_after)
      prefetch_count(from_i, from_j, i);
    else if (has_prev_)
      record_transition(from_i, from_j, i);

    Decision d;
    d.state = i;
    if (params_.motor_vector == MotorVector::Hold && has_prev_ && i == prev_i_) {
      // the state stays: the previous decision holds, nothing is drawn
      d.mode = prev_mode_;
      d.action = prev_j_;
      d.used_centre = prev_used_centre_;
      d.held = true;
      push_mu(i, d.action);
      for (int k = 0; k < MDim; ++k) motor_out[k] = prev_motor_[k];
    } else {
      // mode: babbling while the babbling test holds for state i
      if (babbling(i)) {
        d.mode = Mode::Babbling;
        d.action = static_cast<int>(rng_.below(static_cast<std::uint32_t>(n_a_)));
      } else if (rng_.uniform01() < params_.curious_probability) {
        d.mode = Mode::Curious;
        d.action = choose_curious(i, &d.score);
      } else {
        d.mode = Mode::Exploratory;
        d.action = choose_exploratory(i);
      }
      push_mu(i, d.action);
      sample_motor(d.action, motor_out, &d.draws, &d.used_centre);
      if (params_.motor_vector == MotorVector::Hold) {
        prev_mode_ = d.mode;
        prev_used_centre_ = d.used_centre;
        for (int k = 0; k < MDim; ++k) prev_motor_[k] = motor_out[k];
      }
    }

    ++mode_count_[static_cast<int>(d.mode)];
    ++steps_;
    prev_i_ = i;
    prev_j_ = d.action;
    has_prev_ = true;
    if (record_after) record_transition(from_i, from_j, i);
    if (far_tables_) prefetch_window(i, d.action);
    if (info) *info = d;
    return Status::Ok;
  }

  /// Learn from one recorded step (sensor reading, motor command) of a
  /// trajectory, as the archive K does: classify both, record the
  /// transition from the previous observed step, remember the action in
  /// the state's mu-window. No random number is drawn.
  Status observe(const float* sensors, const float* motor) {
    if (n_s_ == 0) return Status::NotConfigured;
    if (!sensors || !motor) return Status::BadParameter;
    if (!all_finite(sensors, SDim) || !all_finite(motor, MDim)) return Status::NonFinite;
    observe_unchecked(sensors, motor);
    return Status::Ok;
  }

  /// Learn from a whole trajectory of n steps (row-major sensors[t * SDim
  /// + d], motors[t * MDim + d]). The trajectory is its own epoch: no
  /// transition links it to what came before or after. Nothing is learnt
  /// if any value is non-finite.
  Status learn_trajectory(const float* sensors, const float* motors, std::size_t n) {
    if (n_s_ == 0) return Status::NotConfigured;
    if (n == 0) return Status::Ok;
    if (!sensors || !motors) return Status::BadParameter;
    if (!all_finite_long(sensors, n * SDim) || !all_finite_long(motors, n * MDim)) return Status::NonFinite;
    begin_epoch();
    for (std::size_t t = 0; t < n; ++t) observe_unchecked(sensors + t * SDim, motors + t * MDim);
    begin_epoch();
    return Status::Ok;
  }

  /// Record one transition (i, j) -> k directly, as the paper's list update.
  Status add_transition(int i, int j, int k) {
    if (n_s_ == 0) return Status::NotConfigured;
    if (i < 0 || i >= n_s_ || k < 0 || k >= n_s_ || j < 0 || j >= n_a_) return Status::BadParameter;
    record_transition(i, j, k);
    return Status::Ok;
  }

  // ---- inspection -------------------------------------------------------

  /// Q(i, j): entropy of S(i, j) in nats (0 when empty).
  float q(int i, int j) const {
    const int p = pair(i, j);
    return entropy_from_sum(kClogc, size_[p], clogc_sum_[p]);
  }
  /// Pr(stay in i | i, j): share of S(i, j) equal to i (0 when empty).
  float stay_probability(int i, int j) const {
    const int p = pair(i, j);
    if (size_[p] == 0) return 0.0f;
    return static_cast<float>(stay_count_[p]) / static_cast<float>(size_[p]);
  }
  /// |Z(i, j)| = |S(i, j)|, at most lambda.
  int window_size(int i, int j) const { return size_[pair(i, j)]; }
  /// How many times state k is in S(i, j).
  int next_state_count(int i, int j, int k) const { return next_count_[pair(i, j) * MaxS + k]; }
  /// The age-th oldest entry of S(i, j), 0 <= age < window_size(i, j).
  int window_state(int i, int j, int age) const {
    const int p = pair(i, j);
    EVITE_CTL_ASSERT(age >= 0 && age < size_[p]);
    return window_.row(p)[wrap(head_[p] + age, params_.lam)];
  }
  /// Fixed-point sum of c ln c over S(i, j) (units 2^-32), for exact checks.
  std::int64_t clogc_sum(int i, int j) const { return clogc_sum_[pair(i, j)]; }
  /// The score (1 - alpha) Q(i, j) + alpha (1 - Pr(stay | i, j)), computed from the window's counts.
  float score(int i, int j) const { return score_of(q(i, j), stay_probability(i, j)); }
  /// The score the curious mode reads: score(i, j) as it was stored when S(i, j) or the parameters last changed,
  /// the same float bit for bit.
  float cached_score(int i, int j) const { return score_[pair(i, j)]; }
  /// Entries in state i's mu-window.
  int mu_window_size(int i) const { return mu_size_[i]; }
  /// How often action j is in state i's mu-window.
  int mu_action_count(int i, int j) const { return mu_count_[i * MaxA + j]; }
  /// The age-th oldest action of state i's mu-window.
  int mu_window_action(int i, int age) const {
    EVITE_CTL_ASSERT(age >= 0 && age < mu_size_[i]);
    return mu_window_[static_cast<std::size_t>(i) * Mu + wrap(mu_head_[i] + age, params_.mu)];
  }
  /// True while state i is in babbling mode (params().babble_test holds for it).
  bool babbling(int i) const { return babble_count_[i] < babble_target_; }
  /// Steps taken in a mode since configure / load.
  std::uint32_t mode_count(Mode m) const { return mode_count_[static_cast<int>(m)]; }
  /// Steps taken since configure / load.
  std::uint64_t steps() const { return steps_; }
  int n_sensor_clusters() const { return n_s_; }
  int n_action_clusters() const { return n_a_; }
  const ControllerParams& params() const { return params_; }
  const float* sensor_centre(int i) const { return sensor_centres_.data() + i * SDim; }
  const float* motor_centre(int j) const { return motor_centres_.data() + j * MDim; }
  const float* box_lo(int j) const { return box_lo_.data() + j * MDim; }
  const float* box_hi(int j) const { return box_hi_.data() + j * MDim; }
  /// Nearest sensor cluster of a raw reading, transformed into the sensor space first (configured controller).
  int classify_sensor(const float* s) const { return lookup(s); }
  /// A raw reading (SDim floats) in the controller's sensor space, as the lookup sees it.
  void transform_sensor(const float* raw, float* out) const {
    const robot::IrCurve& c = robot::ir_curve(params_.ir_table);
    for (int d = 0; d < SDim; ++d) out[d] = robot::sensor_transform(params_.sensor_space, c, raw[d]);
  }
  /// Nearest action cluster of a motor vector (configured controller).
  int classify_motor(const float* a) const { return nearest_centre<MDim>(motor_centres_.data(), n_a_, a); }
  /// Whether a motor vector v drawn in action cluster j's box is kept: its nearest motor centre is j's
  /// (classify_motor(v) == j), asked of j's rivals only (find_rivals). v in the box (a few ulps out at most).
  bool keeps_draw(int j, const float* v) const {
    const std::uint32_t* rivals = rivals_ + static_cast<std::size_t>(j) * kRivalWords;
    std::uint32_t any = 0;
    for (int w = 0; w < kRivalWords; ++w) any |= rivals[w];
    if (any == 0) return true;
    // nearest_centre's test with j as the hint: no centre strictly nearer, none as near with a lower index
    const float dj = squared_distance<MDim>(motor_centres_.data() + j * MDim, v);
    for (int w = 0; w < kRivalWords; ++w)
      for (std::uint32_t bits = rivals[w]; bits != 0; bits &= bits - 1) {
        const int c = w * 32 + lowest_bit(bits);
        const float* x = motor_centres_.data() + c * MDim;
        float acc = 0.0f;
        int d = 0;
        for (; d < MDim; ++d) {
          const float diff = x[d] - v[d];
          acc = acc + diff * diff;
          if (acc > dj) break;
        }
        if (d == MDim && (acc < dj || (acc == dj && c < j))) return false;
      }
    return true;
  }
  /// Whether action cluster c is one of j's rivals: a centre that may be as near as j's to a point of j's box.
  bool is_rival(int j, int c) const {
    return (rivals_[static_cast<std::size_t>(j) * kRivalWords + c / 32] >> (c % 32)) & 1u;
  }
  /// The generator (for snapshots in tests).
  const PortableRng& rng() const { return rng_; }

 private:
  static constexpr ClogcTable<Lambda> kClogc{};
  static constexpr int kRivalWords = (MaxA + 31) / 32;
  static_assert(MDim <= 16, "a box's corners are counted in an int");
  // the bytes of next-state counts and windows beyond which a step asks the memory for them ahead of use
  static constexpr std::uint64_t kFarTableBytes = std::uint64_t{1} << 20;

  // the curious score of a pair whose window has entropy q and staying probability stay
  float score_of(float q, float stay) const { return one_minus_alpha_ * q + params_.alpha * (1.0f - stay); }

  static int wrap(int x, std::uint32_t n) { return x >= static_cast<int>(n) ? x - static_cast<int>(n) : x; }
  static int pair(int i, int j) { return i * MaxA + j; }

  static bool all_finite_long(const float* v, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k)
      if (!all_finite(v + k, 1)) return false;
    return true;
  }

  // the state configure and install_table start from: empty tables, the checked
  // parameters, the centres and boxes (row-major, centres[k] the k-th float:
  // float pointers, or the sections of a table file)
  template <class Floats>
  void install(const ControllerParams& p, int n_s, int n_a, const Floats& sensor_centres, const Floats& motor_centres,
               const Floats& box_lo, const Floats& box_hi) {
    clear_all(n_s, n_a);
    set_params(p, n_a);
    fill_empty_scores(n_s);
    n_s_ = n_s;
    // the next-state counts and windows a step's transition lands in: beyond about a host core's second-level
    // cache, a step asks the memory for them ahead of use
    const std::uint64_t row_bytes =
        static_cast<std::uint64_t>(n_s) * sizeof(WindowCount) + std::uint64_t{p.lam} * sizeof(StateIndex);
    far_tables_ = static_cast<std::uint64_t>(n_s) * static_cast<std::uint64_t>(n_a) * row_bytes > kFarTableBytes;
    for (int k = 0; k < n_s * SDim; ++k) sensor_centres_.data()[k] = sensor_centres[k];
    sensor_index_.build(sensor_centres_.data(), n_s);
    for (int k = 0; k < n_a * MDim; ++k) {
      motor_centres_.data()[k] = motor_centres[k];
      box_lo_.data()[k] = box_lo[k];
      box_hi_.data()[k] = box_hi[k];
    }
    find_rivals();
  }

  // The tables are emptied for the n_s x n_a clusters being installed only: every read of a table is of a
  // state i < n_s, an action j < n_a and a next state k < n_s, and of a window's entries below its size, so the
  // rest of the capacities is never read. A host build sized for 1,280 x 32 clusters then writes (and the
  // system maps) the few MB that a 24 x 12 discretisation uses, not its whole 150 MB. The windows' entries are
  // not cleared: each is written before it is read.
  void clear_all(int n_s, int n_a) {
    const std::size_t pairs = static_cast<std::size_t>(n_s) * MaxA;
    std::memset(head_, 0, pairs * sizeof head_[0]);
    std::memset(size_, 0, pairs * sizeof size_[0]);
    std::memset(clogc_sum_, 0, pairs * sizeof clogc_sum_[0]);
    std::memset(stay_count_, 0, pairs * sizeof stay_count_[0]);
    std::memset(mu_count_, 0, pairs * sizeof mu_count_[0]);
    for (int i = 0; i < n_s; ++i)
      for (int j = 0; j < n_a; ++j)
        std::memset(next_count_ + static_cast<std::size_t>(pair(i, j)) * MaxS, 0, n_s * sizeof next_count_[0]);
    std::memset(mu_head_, 0, n_s * sizeof mu_head_[0]);
    std::memset(mu_size_, 0, n_s * sizeof mu_size_[0]);
    std::memset(babble_count_, 0, n_s * sizeof babble_count_[0]);
    std::memset(rivals_, 0, sizeof rivals_);
    sensor_centres_.setZero();
    sensor_index_.build(sensor_centres_.data(), 0);
    motor_centres_.setZero();
    box_lo_.setZero();
    box_hi_.setZero();
    for (auto& c : mode_count_) c = 0;
    steps_ = 0;
    has_prev_ = false;
    prev_i_ = prev_j_ = 0;
    prev_mode_ = Mode::Babbling;
    prev_used_centre_ = false;
    far_tables_ = false;
    for (auto& v : prev_motor_) v = 0.0f;
    one_minus_alpha_ = 1.0f - params_.alpha;
    fill_empty_scores(n_s);
  }

  // every window of the n_s states' pairs is empty: each one's cached score is that of an empty window (Q and
  // Pr(stay) 0) under the current parameters, by score's own expression
  void fill_empty_scores(int n_s) {
    const float empty = score_of(0.0f, 0.0f);
    for (std::size_t p = 0; p < static_cast<std::size_t>(n_s) * MaxA; ++p) score_[p] = empty;
  }

  // checked parameters and what follows from them: the pair size at which a
  // window counts for the babbling test (0: every growth counts) and the
  // count that ends babbling
  void set_params(const ControllerParams& p, int n_a) {
    params_ = p;
    one_minus_alpha_ = 1.0f - p.alpha;
    n_a_ = n_a;
    switch (p.babble_test) {
      case BabbleTest::SomeUntried:
        count_at_ = 1;
        babble_target_ = static_cast<std::uint32_t>(n_a);
        break;
      case BabbleTest::SumBelow:
        count_at_ = 0;
        babble_target_ = p.babble_threshold;
        break;
      case BabbleTest::AllBelow:
        count_at_ = p.babble_threshold;
        babble_target_ = 1;
        break;
    }
  }

  // the nearest sensor centre of a raw reading, in the sensor space
  int lookup(const float* raw) const {
    if (params_.sensor_space == SensorSpace::Raw) return sensor_index_.nearest(raw);
    float v[SDim];
    transform_sensor(raw, v);
    return sensor_index_.nearest(v);
  }

  void observe_unchecked(const float* sensors, const float* motor) {
    const int i = lookup(sensors);
    const int j = nearest_centre<MDim>(motor_centres_.data(), n_a_, motor, has_prev_ ? prev_j_ : -1);
    if (has_prev_) record_transition(prev_i_, prev_j_, i);
    push_mu(i, j);
    prev_i_ = i;
    prev_j_ = j;
    has_prev_ = true;
  }

  // append k to S(i, j), dropping the oldest entry once lambda are kept;
  // the count of each next state, the count of i itself (kept beside the
  // window sizes, so that scoring state i's actions reads adjacent memory)
  // and the c ln c sum follow in O(1)
  void record_transition(int i, int j, int k) {
    const int p = pair(i, j);
    const std::uint32_t lam = params_.lam;
    StateIndex* win = window_.row(p);
    WindowCount* cnt = next_count_ + static_cast<std::size_t>(p) * MaxS;
    std::int64_t sum = clogc_sum_[p];
    if (size_[p] == lam) {
      const int old = win[head_[p]];
      const int c = cnt[old];
      sum += kClogc[c - 1] - kClogc[c];
      cnt[old] = static_cast<WindowCount>(c - 1);
      if (old == i) --stay_count_[p];
      win[head_[p]] = static_cast<StateIndex>(k);
      head_[p] = static_cast<std::uint16_t>(wrap(head_[p] + 1, lam));
    } else {
      win[wrap(head_[p] + size_[p], lam)] = static_cast<StateIndex>(k);
      ++size_[p];
      if (count_at_ == 0 || size_[p] == count_at_) ++babble_count_[i];
    }
    const int c = cnt[k];
    sum += kClogc[c + 1] - kClogc[c];
    cnt[k] = static_cast<WindowCount>(c + 1);
    if (k == i) ++stay_count_[p];
    clogc_sum_[p] = sum;
    score_[p] = score(i, j);
  }

  // Prefetches, where the compiler has them (hints only: they change no value). With hundreds of states the
  // next-state counts span tens of megabytes and the windows several, so each access of a transition is a cache
  // miss; a step asks for them ahead: the count that a full window's oldest entry drops while the sensor lookup
  // runs, the count of the new state while the decision is made, the window slot of the next step's transition at
  // the end of this one.
  void prefetch_transition(int i, int j) const {
#if defined(__GNUC__) || defined(__clang__)
    const int p = pair(i, j);
    if (size_[p] == params_.lam)
      __builtin_prefetch(next_count_ + static_cast<std::size_t>(p) * MaxS + window_.row(p)[head_[p]]);
#else
    (void)i;
    (void)j;
#endif
  }
  void prefetch_count(int i, int j, int k) const {
#if defined(__GNUC__) || defined(__clang__)
    __builtin_prefetch(next_count_ + static_cast<std::size_t>(pair(i, j)) * MaxS + k);
#else
    (void)i;
    (void)j;
    (void)k;
#endif
  }
  void prefetch_window(int i, int j) const {
#if defined(__GNUC__) || defined(__clang__)
    const int p = pair(i, j);
    __builtin_prefetch(window_.row(p) + head_[p]);
#else
    (void)i;
    (void)j;
#endif
  }

  // remember action j in state i's mu-window
  void push_mu(int i, int j) {
    const std::uint32_t mu = params_.mu;
    ActionIndex* win = mu_window_ + static_cast<std::size_t>(i) * Mu;
    MuCount* cnt = mu_count_ + static_cast<std::size_t>(i) * MaxA;
    if (mu_size_[i] == mu) {
      const int old = win[mu_head_[i]];
      --cnt[old];
      win[mu_head_[i]] = static_cast<ActionIndex>(j);
      mu_head_[i] = static_cast<std::uint16_t>(wrap(mu_head_[i] + 1, mu));
    } else {
      win[wrap(mu_head_[i] + mu_size_[i], mu)] = static_cast<ActionIndex>(j);
      ++mu_size_[i];
    }
    ++cnt[j];
  }

  // the action j whose key keys[j] ranks first (first(a, b): a ranks strictly before b), ties uniformly at random
  // (one draw, and only when there is a tie: the draw-th of the tied actions in index order); *best gets its key.
  // Two passes over the n_a keys (never NaN): the first key that no later one outranks, and where it is, then how
  // many equal it.
  template <class T, class First>
  int first_action(const T* keys, First first, T* best) {
    T b = keys[0];
    int at = 0;
    for (int j = 1; j < n_a_; ++j) {
      const bool ahead = first(keys[j], b);
      b = ahead ? keys[j] : b;
      at = ahead ? j : at;
    }
    int n_ties = 0;
    for (int j = 0; j < n_a_; ++j) n_ties += keys[j] == b ? 1 : 0;
    *best = b;
    if (n_ties == 1) return at;
    std::uint32_t k = rng_.below(static_cast<std::uint32_t>(n_ties));
    for (int j = at;; ++j)
      if (keys[j] == b && k-- == 0) return j;
  }

  // the j with the highest score, ties uniformly at random
  int choose_curious(int i, float* best_score) {
    return first_action(score_ + static_cast<std::size_t>(i) * MaxA, [](float a, float b) { return a > b; },
                        best_score);
  }

  // the j least often in state i's mu-window, ties uniformly at random
  int choose_exploratory(int i) {
    MuCount fewest = 0;
    return first_action(mu_count_ + static_cast<std::size_t>(i) * MaxA, [](MuCount a, MuCount b) { return a < b; },
                        &fewest);
  }

  // uniform in the box of cluster j, kept when its nearest centre is j;
  // the centre after sample_tries misses
  void sample_motor(int j, float* out, int* draws, bool* used_centre) {
    const float* lo = box_lo_.data() + j * MDim;
    const float* hi = box_hi_.data() + j * MDim;
    float v[MDim];
    for (std::uint32_t t = 0; t < params_.sample_tries; ++t) {
      for (int d = 0; d < MDim; ++d) v[d] = lo[d] + rng_.uniform01() * (hi[d] - lo[d]);
      if (keeps_draw(j, v)) {
        for (int d = 0; d < MDim; ++d) out[d] = v[d];
        *draws = static_cast<int>(t + 1);
        *used_centre = false;
        return;
      }
    }
    for (int d = 0; d < MDim; ++d) out[d] = motor_centres_(d, j);
    *draws = static_cast<int>(params_.sample_tries);
    *used_centre = true;
  }

  static int lowest_bit(std::uint32_t x) {
#if defined(__GNUC__) || defined(__clang__)
    return __builtin_ctz(x);
#else
    int k = 0;
    for (; (x & 1u) == 0u; x >>= 1) ++k;
    return k;
#endif
  }

  // For each action cluster j, the clusters c whose centre may be as near as j's to a point of j's box (bit c of
  // rivals_[j * kRivalWords + c / 32]); a draw in the box is checked against those only. c is left out when, at
  // every corner v of the box widened by 2^-20 of its extent (a draw may round a few ulps outside the box),
  // (1 - 2^-20) |v - c|^2 - (1 + 2^-20) |v - j|^2 > 1e-30 in double, and both squared distances stay below 2^120.
  // That function is concave in v, so its least value over the box is at a corner; a float squared distance below
  // 2^120 does not overflow and is within 4 roundings (relative 2^-24 each, plus underflow far below 1e-30) of the
  // exact one, and the double's rounding is smaller still, so every float distance from c to a draw then exceeds
  // the one from j, and nearest_centre could never answer c. (Distances that overflow a float are all infinite and
  // tie: a box that far from a centre, or whose draws overflow, has every cluster for a rival.)
  void find_rivals() {
    std::memset(rivals_, 0, sizeof rivals_);
    constexpr double kRel = 1.0 / 1048576.0;
    for (int j = 0; j < n_a_; ++j) {
      double lo[MDim], hi[MDim];
      for (int d = 0; d < MDim; ++d) {
        const double l = box_lo_(d, j), h = box_hi_(d, j);
        const double pad = ((l < 0 ? -l : l) + (h < 0 ? -h : h) + (h - l)) * kRel + 1e-30;
        lo[d] = l - pad;
        hi[d] = h + pad;
      }
      for (int c = 0; c < n_a_; ++c) {
        if (c == j) continue;
        bool rival = false;
        for (int corner = 0; corner < (1 << MDim) && !rival; ++corner) {
          double dc = 0.0, dj = 0.0;
          for (int d = 0; d < MDim; ++d) {
            const double x = (corner >> d) & 1 ? hi[d] : lo[d];
            const double a = x - motor_centres_(d, c), b = x - motor_centres_(d, j);
            dc = dc + a * a;
            dj = dj + b * b;
          }
          constexpr double kFloatSafe = 1329227995784915872903807060280344576.0;  // 2^120
          rival = !((1.0 - kRel) * dc - (1.0 + kRel) * dj > 1e-30) || !(dc < kFloatSafe) || !(dj < kFloatSafe);
        }
        if (rival) rivals_[static_cast<std::size_t>(j) * kRivalWords + c / 32] |= std::uint32_t{1} << (c % 32);
      }
    }
  }

  // storage, widest members first
  std::int64_t clogc_sum_[MaxS * MaxA];
  std::uint64_t steps_ = 0;
  float score_[MaxS * MaxA];  // score(i, j) of each pair, kept by record_transition and the parameters' changes
  Eigen::Matrix<float, SDim, MaxS> sensor_centres_;
  CentreIndex<MaxS, SDim> sensor_index_;  // the same centres, laid out for the search
  Eigen::Matrix<float, MDim, MaxA> motor_centres_;
  Eigen::Matrix<float, MDim, MaxA> box_lo_;
  Eigen::Matrix<float, MDim, MaxA> box_hi_;
  StoredParams params_;
  std::uint32_t mode_count_[kModeCount] = {0, 0, 0};
  PortableRng rng_;
  float one_minus_alpha_ = 0.5f;
  float prev_motor_[MDim];        // motor_vector hold: the motor vector of the held decision
  std::uint32_t count_at_ = 0;
  std::uint32_t babble_target_ = 1;
  std::uint32_t rivals_[MaxA * kRivalWords];  // find_rivals: per action cluster, the clusters a draw is checked against
  int n_s_ = 0;
  int n_a_ = 0;
  int prev_i_ = 0;
  int prev_j_ = 0;
  bool has_prev_ = false;
  Mode prev_mode_ = Mode::Babbling;
  bool prev_used_centre_ = false;
  bool far_tables_ = false;  // the counts and windows of n_s x n_a pairs exceed kFarTableBytes
  std::uint16_t head_[MaxS * MaxA];
  std::uint16_t size_[MaxS * MaxA];
  std::uint16_t mu_head_[MaxS];
  std::uint16_t mu_size_[MaxS];
  BabbleCount babble_count_[MaxS];
  WindowCount next_count_[MaxS * MaxA * MaxS];
  WindowCount stay_count_[MaxS * MaxA];  // next_count_ of (i, j, i)
  MuCount mu_count_[MaxS * MaxA];
  Windows<StateIndex, MaxS * MaxA, Lambda> window_;
  ActionIndex mu_window_[MaxS * Mu];
};

}  // namespace evite::ctl
