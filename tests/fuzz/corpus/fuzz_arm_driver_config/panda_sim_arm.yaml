# Motors of the simulated Panda (cosmik-simarm) and of a DM-series arm built to its torque needs.
#
# Joints 1-4 need 87 N m, joints 5-7 12 N m (Panda effort limits). A DM8009 gives +-54 N m at its
# output, so joints 1-4 sit behind a 2:1 external stage: +-108 N m, +-22.5 rad/s (Panda 2.175),
# +-6.25 rad of encoder range (Panda joints span at most +-2.9 rad), and one torque code step of
# 216/4095 = 0.053 N m. Custom ranges would not help: TMAX is the motor's own limit. Joints 5-7
# use DM4340 directly: +-28 N m, +-10 rad/s (Panda 2.61), 0.014 N m per torque code.
#
# Bus: 7 commands + 7 replies per 1 ms do not fit one classic 1 Mbit/s bus (14 x 135 us worst
# case = 189 %). DM motors speak CAN FD; at 1/5 Mbit/s one 8-byte frame takes 56.8 us worst case,
# so 14 frames are 79.5 % of the period (see bus_load.hpp).
# The uri is the driver's side (node 0); cosmik-simarm takes node 1 with --bus.
arm:
  period_us: 1000
  reply_deadline_us: 800
  bus_load: reject
  bus_load_limit: 1.0
  buses:
    - {name: arm0, uri: "loopback:cosmik-arm:0/2", bitrate: 1000000, data_bitrate: 5000000}
  motors:
    - {joint: panda_joint1, bus: arm0, command_id: 0x01, reply_id: 0x11, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint2, bus: arm0, command_id: 0x02, reply_id: 0x12, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint3, bus: arm0, command_id: 0x03, reply_id: 0x13, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint4, bus: arm0, command_id: 0x04, reply_id: 0x14, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint5, bus: arm0, command_id: 0x05, reply_id: 0x15, model: DM4340}
    - {joint: panda_joint6, bus: arm0, command_id: 0x06, reply_id: 0x16, model: DM4340}
    - {joint: panda_joint7, bus: arm0, command_id: 0x07, reply_id: 0x17, model: DM4340}
