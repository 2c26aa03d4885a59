# OpenArm (planner/robots/openarm, drivers/arm/openarm.yaml) on vcan0 inside the emulated VM of
# tests/hil/vcan-vm --robot openarm: as tests/hil/cosmikd_vcan.yaml, which explains every
# setting, with OpenArm's motors (ids 0x01-0x07 / 0x11-0x17, DM8009 / DM4340 / DM4310, gear 1),
# gains and simulated plant.
#   cosmik-simarm --config tests/hil/cosmikd_vcan_openarm.yaml --robot .../openarm.yaml --bus socketcan:vcan0 --brakes
robot: openarm

arm:
  # 100 Hz instead of 1 kHz: at 1 kHz the emulated VM cannot carry the daemon, the simulated
  # arm and candump at once (frames queue up and overflow socket buffers), and the simulated
  # motors' replies take milliseconds to come back.
  period_us: 10000
  reply_deadline_us: 8000
  buses:
    - {name: vcan0, uri: "socketcan:vcan0", bitrate: 1000000, data_bitrate: 5000000}
  motors:
    - {joint: openarm_joint1, bus: vcan0, command_id: 0x01, reply_id: 0x11, model: DM8009}
    - {joint: openarm_joint2, bus: vcan0, command_id: 0x02, reply_id: 0x12, model: DM8009}
    - {joint: openarm_joint3, bus: vcan0, command_id: 0x03, reply_id: 0x13, model: DM4340}
    - {joint: openarm_joint4, bus: vcan0, command_id: 0x04, reply_id: 0x14, model: DM4340}
    - {joint: openarm_joint5, bus: vcan0, command_id: 0x05, reply_id: 0x15, model: DM4310}
    - {joint: openarm_joint6, bus: vcan0, command_id: 0x06, reply_id: 0x16, model: DM4310}
    - {joint: openarm_joint7, bus: vcan0, command_id: 0x07, reply_id: 0x17, model: DM4310}

# As daemon/cosmikd_openarm_sim.yaml.
plant:
  damping_Nms_rad: [0.2, 0.2, 0.3, 0.3, 0.05, 0.05, 0.05]
  frictionloss_Nm: [0.4, 0.4, 0.3, 0.3, 0.08, 0.08, 0.08]
  armature_kgm2: [0.008, 0.008, 0.032, 0.032, 0.001, 0.001, 0.001]
  q0_rad: [0.0, 0.0, 0.0, 1.2, 0.0, 0.0, 0.6]

torque_loop:
  # SCHED_OTHER: an emulated vCPU is many times slower, so a SCHED_FIFO loop at 1 kHz starves the
  # guest kernel's softirq threads that carry vcan's frames (send buffers fill, frames drop).
  priority: 0
  # PD on the (simulated) motors, which run it at every plant step: the emulated loop is held off
  # the CPU for tens of milliseconds now and then, too long for a host-side PD at 1 kHz.
  pd_location: motor
  reply_budget_us: 8000
  missed_reply_limit: 100     # 1 s of silence: the simulated arm is held off the CPU for up to ~0.9 s
  heartbeat_timeout_ms: 1000  # the planner, too, is held off the CPU for long stretches
  # A planning step takes 0.1-0.8 s here (p50 to the slowest p99 seen): most plans would arrive
  # older than the default 250 ms and the arm would only move in short bursts between holds.
  # Stale only when its horizon (0.8 s) has run out.
  max_plan_age_ms: 0
  # A plan from rest is followed from its start up to this old (default: never): a planning step
  # here moves a plan from rest well beyond max_plan_deviation before it arrives, and it would be
  # refused as far from the state. Nobody is in the VM whom the delay could bring nearer.
  max_retime_ms: 800
  # A plant held off the CPU falls behind the reference and the motors' PD pushes up to their
  # own limit; fault only at twice the URDF effort limits (default 1.2 times).
  tau_fault_fraction: 1.0
  # As daemon/cosmikd_openarm_sim.yaml: inside the Damiao MIT fields (kd 0..5 at gear 1).
  gains:
    kp_Nm_rad: [60, 60, 60, 80, 20, 20, 15]
    kd_Nms_rad: [5, 5, 4, 4.5, 0.6, 0.4, 0.55]

planner:
  mppi:
    # A planning step of the default size takes seconds under emulation; this one takes about a
    # tenth of a second, still more than its 40 ms period: plans arrive late and are followed
    # from the reference they were planned from (replan.mode reference).
    samples: 32
    horizon: 20
    dt_s: 0.04
    threads: 1
    # A third of the rated joint speeds: late plans and a plant held off the CPU leave smaller
    # tracking errors.
    velocity_limit_fraction: 0.3
    acceleration_limit_fraction: 0.3
    # OpenArm's goals are half as far from its base as the Panda's: the position weights times
    # 1 / 0.5^2 keep their balance against the rotation weights (in radians), as the benchmark's
    # workspace map has them (tools/scenarios/workspaces/openarm.yaml).
    weights: {goal_position: 800, terminal_goal_position: 4000}

lcm:
  robot_state_rate_hz: 100    # the lowest allowed: every subscriber decodes each message

human:
  required: false             # nobody in the VM: no capsules, and none are waited for

operator:
  key_file: operator.key      # written by guest-init at boot
  accept_enable_resume: true  # the VM's script drives the daemon with cosmik-cli
require_rt: false

safety:
  contact:
    # As daemon/cosmikd_sim.yaml: the estimate through the MIT frames' quantised velocity, and a
    # plant that the emulated machine holds off the CPU (the observer restarts after a gap).
    threshold_Nm: [3.0, 3.0, 2.5, 2.5, 1.5, 1.5, 1.5]
    min_cycles_above: 3         # 30 ms at this loop's 100 Hz
  plausibility:
    # The emulated machine holds the simulated arm off the CPU for up to 0.9 s; the replies after
    # such a stall step further than the 20 mrad default allows (the wrist faulted in this test).
    # Real jumps are the fault matrix's row (0.05 rad).
    jump_tolerance_rad: 0.1
    # Under emulation the simulated plant falls behind real time (1500 grid restarts in a 200 s
    # run): for a tenth of a second a light wrist joint can lag a moving reference without moving
    # its 2 mrad, and faulted here as frozen. A second is longer than any such stretch.
    frozen_window_ms: 1000
