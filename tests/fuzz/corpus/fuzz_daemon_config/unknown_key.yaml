# cosmikd against the simulated arm (cosmik-simarm) on the loopback fallback bus: what tools/demo
# and the integration tests run. Keys not given keep their defaults (systemd/cosmikd.yaml lists
# them all). The simulated arm reads the same `arm` section:
#   cosmik-simarm --config daemon/cosmikd_sim.yaml --bus loopback:cosmik-arm:1/2
robot: panda

arm:
  period_us: 1000
  reply_deadline_us: 800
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

torque_loop:
  priority: 80                # used when permitted (root, CAP_SYS_NICE); a warning otherwise
  # The simulated arm is an ordinary process on a shared machine: it is held off the CPU for
  # several milliseconds now and then, which a real motor never is. 20 ms of silence still
  # faults well inside the motors' 50 ms communication timeout.
  missed_reply_limit: 20

planner:
  mppi:
    # Half the default rollouts: the simulated arm, the person and the tests share the planner's
    # two cores here, where a robot PC gives it its own.
    samples: 512
    # Near a person the arm moves at half its rated joint speeds: more time to react to a limb
    # that moves in faster than the capsules say.
    velocity_limit_fraction: 0.5

human:
  stale_policy: stop
  speed_bound_m_s: 1.0        # cosmik-human's scripted person moves a hand at up to 0.6 m/s

operator:
  key_file: operator.key
  accept_enable_resume: true
require_rt: false             # laptops and CI: run with a warning

require_rtt: true
