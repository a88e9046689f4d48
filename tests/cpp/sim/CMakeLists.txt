# the simulator: arenas, IR, kinematics, walls, contact, coverage, determinism, the Box2D clock, the batch runner, rays
evite_room_tests(sim evite_sim arena ir_sensor ir_tables kinematics walls contact coverage determinism box2d_clock runner rays)
