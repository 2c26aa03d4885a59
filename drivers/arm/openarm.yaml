# Motors of OpenArm v1.0 (enactic/openarm_description, openarm_can): Damiao DM-series motors in
# MIT mode, one per joint, driven directly (gear_ratio 1: the models' ranges are their output
# shafts, the planetary stage is inside the motor). DM8009 on joints 1-2 (+-54 N m, +-45 rad/s),
# DM4340 on 3-4 (+-28 N m, +-10 rad/s), DM4310 on 5-7 (+-10 N m, +-30 rad/s), every one +-12.5 rad
# (drivers/motor/motor_model.hpp). The URDF's limits (40 / 27 / 7 N m, 16.8 / 5.4 / 20.9 rad/s,
# at most 4.9 rad of range) fit inside them; cosmikd refuses a robot whose limits do not.
# Command ids 0x01-0x07 (ESC_ID), reply ids 0x11-0x17 (MST_ID), as openarm_can's examples set
# them; directions +1 and offsets 0: the motors are zeroed with the arm at its URDF zero.
#
# Bus: CAN FD at 1/5 Mbit/s. 7 commands + 7 replies of 8 bytes take 14 x 56.8 us = 795 us worst
# case, 79.5 % of the 1 ms period (bus_load.hpp); classic CAN could not carry them (189 %).
# The uri is the driver's side (node 0); cosmik-simarm takes node 1 with --bus.
arm:
  period_us: 1000
  reply_deadline_us: 800
  bus_load: reject
  bus_load_limit: 1.0
  buses:
    - {name: arm0, uri: "loopback:cosmik-arm:0/2", bitrate: 1000000, data_bitrate: 5000000}
  motors:
    - {joint: openarm_joint1, bus: arm0, command_id: 0x01, reply_id: 0x11, model: DM8009}
    - {joint: openarm_joint2, bus: arm0, command_id: 0x02, reply_id: 0x12, model: DM8009}
    - {joint: openarm_joint3, bus: arm0, command_id: 0x03, reply_id: 0x13, model: DM4340}
    - {joint: openarm_joint4, bus: arm0, command_id: 0x04, reply_id: 0x14, model: DM4340}
    - {joint: openarm_joint5, bus: arm0, command_id: 0x05, reply_id: 0x15, model: DM4310}
    - {joint: openarm_joint6, bus: arm0, command_id: 0x06, reply_id: 0x16, model: DM4310}
    - {joint: openarm_joint7, bus: arm0, command_id: 0x07, reply_id: 0x17, model: DM4310}

# The simulated OpenArm's plant beyond its URDF (cosmik-simarm; drivers/sim/plant_yaml.hpp).
# The URDF has no <dynamics>; these are stated, not identified:
#  - armature: rotor inertia x gear ratio^2. The DM4340's own registers read 1.97e-5 kg m^2 and
#    a ratio of 40 (0.032 kg m^2); the DM8009 (ratio 9) and DM4310 (ratio 10) are taken at
#    1e-4 and 1e-5 kg m^2 of rotor inertia (0.008, 0.001 kg m^2).
#  - viscous damping: the DM4340's damping register 1.96e-4 N m s/rad x 40^2 = 0.31 at its
#    output; 0.2 on the DM8009s and 0.05 on the DM4310s.
#  - dry friction: about 1 % of each model's peak torque (0.4, 0.3, 0.08 N m).
plant:
  damping_Nms_rad: [0.2, 0.2, 0.3, 0.3, 0.05, 0.05, 0.05]
  frictionloss_Nm: [0.4, 0.4, 0.3, 0.3, 0.08, 0.08, 0.08]
  armature_kgm2: [0.008, 0.008, 0.032, 0.032, 0.001, 0.001, 0.001]
