// A Box2D world of walls and e-pucks: differential drive with motor noise,
// eight IR rays with the Webots lookup table and noise, a collision counter.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/arena.hpp"
#include "sim/epuck.hpp"
#include "sim/rays.hpp"
#include "sim/rng.hpp"
#include "evite/fields/field.hpp"
#include "evite/robot/ir.hpp"
#include "evite/robot/sensor_model.hpp"

class b2World;
class b2Body;
struct b2Vec2;

namespace evite::sim {

/// How the body meets walls and other robots (docs/simulator.md, "Contact").
enum class Contact : uint8_t {
  Slide = 0,     ///< frictionless walls: the disk slides along them
  Grip = 1,      ///< wheels that cannot slip sideways: in contact, the body moves only along its heading
  Friction = 2,  ///< Coulomb friction of coefficient wall_friction between the disk and walls or robots
};
inline constexpr int kContactCount = 3;

/// "slide", "grip", "friction".
constexpr const char* option_name(Contact c) {
  return c == Contact::Grip ? "grip" : (c == Contact::Friction ? "friction" : "slide");
}
constexpr int option_count(Contact) { return kContactCount; }

/// The longest control step, s: at top speed (0.129 m/s) the disk moves 3.2 cm
/// in it, less than its radius, so one step cannot carry it through a wall.
inline constexpr double kMaxTimeStep = 0.25;

/// The default control step, s: twice Webots' basic time step (epuck::kControlStep), so that the robot crosses
/// an arena in the 175 steps at average speed that the paper's section 4 gives (docs/model.md).
inline constexpr double kDefaultTimeStep = 2 * epuck::kControlStep;

/// The options of a world that a run chooses, one line each: name, type,
/// default, range, unit, meaning (evite/fields/field.hpp); the IR table is
/// the sensor model's (evite/robot/sensor_model.hpp). A World and a phase-1
/// rollout (evolution::RolloutDef) both hold them; World checks them.
#define EVITE_WORLD_OPTIONS(F)                                                                                     \
  F(time_step, double, kDefaultTimeStep, (fields::Range{0, kMaxTimeStep, true, nullptr}), "s",                  \
    "duration of a control step: one IR reading, one wheel command, one world step")                               \
  F(motor_noise, double, 0.05, fields::at_least(0), "fraction of the command", "std of each wheel speed's noise")  \
  F(ir_noise_scale, double, 1.0, fields::at_least(0), "",                                                          \
    "multiplies the IR lookup table's noise fractions (0: noise-free)")                                            \
  EVITE_SENSOR_MODEL_IR_TABLE(F, )                                                                                \
  F(contact, Contact, Contact::Slide, fields::kOptions, "",                                                          \
    "how the disk meets a wall: it slides along it, its wheels grip (no sideways slip), or Coulomb friction")      \
  F(wall_friction, double, 1.0, fields::at_least(0), "",                                                           \
    "the friction coefficient of walls and bodies under contact = friction (Webots' coulombFriction default)")

/// What a run chooses of a world (EVITE_WORLD_OPTIONS).
struct WorldOptions {
  EVITE_WORLD_OPTIONS(EVITE_FIELD_MEMBER)
};
EVITE_FIELD_TABLE(WorldOptions, EVITE_WORLD_OPTIONS)

/// Creation parameters of a World; checked once when it is made.
struct WorldDef {
  uint64_t seed = 0;                 ///< seeds every robot's generator (robot k: stream k)
  int velocity_iterations = 4;       ///< Box2D contact solver iterations (see docs/simulator.md)
  int position_iterations = 2;       ///< Box2D position correction iterations
  WorldOptions world;                ///< control step, noise, IR table and contact model
};

/// Raw IR values of one robot, ps0..ps7.
using IRReading = std::array<float, epuck::kNumIR>;

/// A Box2D world holding an arena's walls and any number of e-pucks.
/// Each control step: sense() each robot, set_wheels() each robot, then step().
/// One thread at a time: even the const ray_distances() uses scratch space.
class World {
 public:
  /// Builds the walls; throws std::invalid_argument on a bad WorldDef.
  World(const Arena& arena, const WorldDef& def);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Adds a robot at a pose (metres, radians); returns its index.
  int add_robot(const Pose& pose);
  /// Adds a robot at the arena's start pose.
  int add_robot() { return add_robot(arena_.start); }
  int num_robots() const { return static_cast<int>(robots_.size()); }

  /// Puts a robot back at a pose, at rest, wheels stopped; its collision count is kept.
  void reset_robot(int robot, const Pose& pose);

  /// Wheel speeds for the next step, steps/s, clamped to [-1000, 1000].
  void set_wheels(int robot, double left, double right);

  /// Reads a robot's eight IR sensors at its current pose (with noise); when
  /// `distances` is given, it receives the eight noise-free ray distances the
  /// readings came from (metres, kIRRange where nothing is in range).
  void sense(int robot, float* out, double* distances = nullptr);
  IRReading sense(int robot) {
    IRReading r;
    sense(robot, r.data());
    return r;
  }
  /// Noise-free distance along each IR ray to the nearest wall or robot, metres (kIRRange if none).
  std::array<double, epuck::kNumIR> ray_distances(int robot) const;

  /// Advances the world by one control step.
  void step();

  Pose pose(int robot) const;
  /// true when the robot touched a wall or another robot during the last step
  bool in_contact(int robot) const {
    check_robot(robot);
    return robots_[robot].in_contact;
  }
  /// steps spent in contact since the robot was added
  int64_t collisions(int robot) const {
    check_robot(robot);
    return robots_[robot].collisions;
  }
  /// number of steps taken by the world
  int64_t steps() const { return steps_; }

  const Arena& arena() const { return arena_; }
  const WorldDef& def() const { return def_; }

  /// With many robots, each robot's rays look for the other robots in a grid around it (the default); false: they
  /// test every robot, as with few. Both give the same readings (the tests compare them).
  void use_robot_grid(bool on) { robot_grid_ = on; }

 private:
  struct Robot {
    b2Body* body = nullptr;
    double left = 0, right = 0;  // commanded wheel speeds, steps/s
    bool in_contact = false;
    int64_t collisions = 0;
    WorldRng rng;
  };
  void check_robot(int robot) const;
  // Contact::Grip: move robot back from p0 along its heading, as far as its step went and walls allow
  void grip(int robot, double x0, double y0);
  // metres from the disk of robot at (x, y) to the nearest wall or other robot (negative: overlapping)
  double clearance(int robot, double x, double y) const;

  Arena arena_;
  WorldDef def_;
  WallRays wall_rays_;  // the walls for the IR rays, which Box2D's broadphase does not see
  std::unique_ptr<b2World> world_;
  std::vector<Robot> robots_;
  std::vector<b2Vec2> step_start_;  // scratch of step(): the bodies' positions before it
  int64_t steps_ = 0;
  // the robots by square of a grid as wide as a ray's reach plus a disk, for the rays of many robots: rebuilt
  // when a robot has moved since (robot_grid_ok_ false); a robot's rays test the disks of the 3 x 3 squares around it
  void index_robots() const;
  int robots_near(int robot, int* out) const;  // the other robots in those squares, by index
  bool robot_grid_ = true;
  mutable bool robot_grid_ok_ = false;
  mutable std::vector<int> grid_first_, grid_next_, grid_robots_, grid_square_, others_scratch_;
  int grid_nx_ = 1, grid_ny_ = 1;
};

/// Box2D works in centimetres here: at metre scale its 5 mm contact slop and
/// 1 cm polygon skin would be a quarter of the robot's radius.
inline constexpr double kBox2DUnitsPerMetre = 100.0;

}  // namespace evite::sim
