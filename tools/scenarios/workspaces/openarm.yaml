# The Table I scenarios in OpenArm's workspace (cosmik-bench --robot openarm; tools/bench/workspace_map.hpp).
# They are drawn for an arm whose wrist reaches 0.70 m from its shoulder (the Panda's 0.316 + 0.384 m),
# 0.21 m above a TCP pointing down; OpenArm's reaches 0.44 m (0.22 + 0.216 m), 0.18 m above it. Shrunk
# about the base by 0.5, start and goal ask the same share of the reach of both arms (the wrist
# at 0.83 and 0.82 of it), and every obstacle keeps its place and size relative to the path.
scale: 0.5
# Turned 60 degrees about the base, to the middle of joint 1's range (-80 to 200 degrees), and
# 10 cm lower (the TCP 2.5 cm above the base's foot): OpenArm's wrist has no roll about the hand's
# axis, so a hand that points down keeps its heading across the task only with room on joints
# 5-7, and that room grows as the elbow bends further (joint 7 at 1.07-1.11 of 1.57 rad at start
# and goal, at 1.43-1.48 without the offset).
rotation_wxyz: [0.8660254037844387, 0, 0, 0.5]
offset_m: [0.0, 0.0, -0.1]
# OpenArm reaches forward with its elbow up, which turns its hand half a turn about the TCP's z
# from the Panda's: the same grasp for a parallel gripper.
tcp_rotation_wxyz: [0, 0, 0, 1]
# Half the size, every position error is half as many metres: the goal's position weights
# times 1 / 0.5^2 keep their balance against the rotation weights (in radians, not scaled).
planner: {weights: {goal_position: 800, terminal_goal_position: 4000}}
