"""The simulator: Box2D e-pucks in walled arenas, their IR sensors, coverage and the batch runner.

The stable names of the compiled core's simulator (``evite._core`` is the
extension behind them and may change). docs/simulator.md describes the model.
"""

from evite._core import (
    ARENA_FORMAT_VERSION,
    BODY_RADIUS,
    CONTROL_STEP,
    MAX_SPEED,
    NUM_IR,
    Arena,
    ArenaError,
    BraitenbergController,
    Coverage,
    NeuralController,
    Pose,
    RandomController,
    RobotController,
    World,
    ir_lookup,
    load_arena,
    parse_arena,
    scatter_poses,
    sensor_transform,
    simulate,
)

__all__ = [
    "ARENA_FORMAT_VERSION", "BODY_RADIUS", "CONTROL_STEP", "MAX_SPEED", "NUM_IR", "Arena", "ArenaError",
    "BraitenbergController", "Coverage", "NeuralController", "Pose", "RandomController", "RobotController", "World", "ir_lookup",
    "load_arena", "parse_arena", "scatter_poses", "sensor_transform", "simulate",
]
