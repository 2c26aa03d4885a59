# The motors of drivers/arm/panda_sim_arm.yaml split over two CAN FD buses: joints 1-4 (DM8009
# behind 2:1) on arm0, joints 5-7 (DM4340) on arm1, as an arm wired with one bus per segment.
#
# Why two buses in the integration test: with a single bus cosmik-simarm answers a command only
# at its next 1 ms plant step (SimMotorBus::serveUntil asks the bus for up to 32 frames until the
# step deadline, and CanBus::receive returns only when `max` frames arrived or the deadline
# passed), so a reply comes 0-1 ms after its command, depending on the phase between the two
# processes' 1 ms grids. With more than one bus it polls in 100 us slices and answers within one
# slice, as a motor would. The uris are placeholders: the test picks free loopback buses.
arm:
  period_us: 1000
  reply_deadline_us: 800
  missed_replies_fault: 3
  bus_load: reject
  bus_load_limit: 1.0
  buses:
    - {name: arm0, uri: "loopback:cosmik-it-arm0:0/2", bitrate: 1000000, data_bitrate: 5000000}
    - {name: arm1, uri: "loopback:cosmik-it-arm1:0/2", bitrate: 1000000, data_bitrate: 5000000}
  motors:
    - {joint: panda_joint1, bus: arm0, command_id: 0x01, reply_id: 0x11, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint2, bus: arm0, command_id: 0x02, reply_id: 0x12, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint3, bus: arm0, command_id: 0x03, reply_id: 0x13, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint4, bus: arm0, command_id: 0x04, reply_id: 0x14, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint5, bus: arm1, command_id: 0x05, reply_id: 0x15, model: DM4340}
    - {joint: panda_joint6, bus: arm1, command_id: 0x06, reply_id: 0x16, model: DM4340}
    - {joint: panda_joint7, bus: arm1, command_id: 0x07, reply_id: 0x17, model: DM4340}
