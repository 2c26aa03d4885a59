# cosmikd against the simulated OpenArm (cosmik-simarm) on the loopback fallback bus: what
# `tools/demo --robot openarm` runs. As daemon/cosmikd_sim.yaml, with OpenArm's motors
# (drivers/arm/openarm.yaml) and its simulated plant; keys not given keep their defaults
# (systemd/cosmikd.yaml lists them all). The simulated arm reads the same file:
#   cosmik-simarm --config daemon/cosmikd_openarm_sim.yaml --robot planner/robots/openarm/openarm.yaml \
#     --bus loopback:cosmik-arm:1/2
robot: openarm

arm:
  period_us: 1000
  reply_deadline_us: 800
  brakes: true                # cosmik-simarm --brakes, as tools/demo runs it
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

# The simulated arm's plant beyond the URDF, as drivers/arm/openarm.yaml states it, and the pose
# it starts in: elbow bent, the hand in front of the base between the bins.
plant:
  damping_Nms_rad: [0.2, 0.2, 0.3, 0.3, 0.05, 0.05, 0.05]
  frictionloss_Nm: [0.4, 0.4, 0.3, 0.3, 0.08, 0.08, 0.08]
  armature_kgm2: [0.008, 0.008, 0.032, 0.032, 0.001, 0.001, 0.001]
  q0_rad: [0.0, 0.0, 0.0, 1.2, 0.0, 0.0, 0.6]

torque_loop:
  priority: 80                # used when permitted (root, CAP_SYS_NICE); a warning otherwise
  # cosmik-simarm runs on this CPU too, at SCHED_FIFO 90: it answers each command at once, and
  # when the host takes this CPU away (a VM's steal time) both are held off together. A real
  # motor's controller is never held off alone; a simulated arm on another CPU would be.
  cpus: [0]
  # The simulated motors close the PD themselves at every plant step, as in the HIL VM: when the
  # host holds the simulated arm off the CPU its late answers are old feedback, which made a
  # host-side PD oscillate into velocity faults (the 2 ms reply-delay row's reaction).
  pd_location: motor
  # The gains travel in the MIT frame, whose kp and kd fields end at 500 and 5 on every DM model
  # (gear_ratio 1: the same at the joint). kp is set for a damping ratio of 0.7-0.8 at each
  # joint's largest inertia at the bins (diagonal of M plus armature: 0.19, 0.19, 0.12, 0.12,
  # 0.009, 0.003, 0.009 kg m^2, openarm_plant_test prints M); the reference's RNEA feed-forward
  # does the tracking, the PD only corrects.
  gains:
    kp_Nm_rad: [60, 60, 60, 80, 20, 20, 15]
    kd_Nms_rad: [5, 5, 4, 4.5, 0.6, 0.4, 0.55]

planner:
  mppi:
    samples: 1000
    # Near a person the arm moves at half its rated joint speeds: more time to react to a limb
    # that moves in faster than the capsules say.
    velocity_limit_fraction: 0.5

human:
  sources: [cosmik-human]     # the scripted estimator
  stale_policy: stop
  speed_bound_m_s: 1.0        # cosmik-human's scripted person moves a hand at up to 0.6 m/s
  # A resting limb is planned where it can get to within the lookahead (0.3 m/s x at most 0.3 s
  # past now), not only where it lies. OpenArm's hand is 11 cm tall and its elbow rides high, so
  # it cannot duck under a limb that comes down across its path as the Panda does: it passes
  # over it, and a limb that then lifts catches it from below before the fit sees it move. The
  # benchmark's s10_forearm_drops_on_path: 10 of 10 trials collided (down to -8 cm) without this,
  # 0 of 10 with it; s9_forearm_comes_down 1 of 10 and 0 of 10 (cosmik-bench --robot openarm
  # --trials 10). The Panda keeps 0: grown so, the forearm that rests 11 cm from its goal in
  # s7_arm_rests_on_path keeps it off the goal.
  prediction: {rest_radius_growth_m_s: 0.3}

operator:
  key_file: operator.key      # beside the config: tools/demo and the tests write one per run
  accept_enable_resume: true  # the demo and the tests drive the daemon with cosmik-cli
require_rt: false             # laptops and CI: run with a warning

safety:
  speed_separation:
    # v_h: cosmik-human's scripted person moves a hand at up to 0.6 m/s (the shipped default,
    # 2.0, is ISO 13855's for a real hand). The planner keeps a larger bound (human.speed_bound_m_s
    # 1.0) for its margin: the two layers must not disagree about the nominal case, or the torque
    # loop freezes the arm next to a person the planner was steering clear of (the arm then
    # stands in the way; fault-matrix rows caught the person walking into it).
    human_speed_m_s: 0.6
    position_uncertainty_m: 0.01  # Z: the scripted estimator's noise on its capsules is below 1 cm
    # ISO's 0.25 m/s counts motion along a person as well as towards them, and getting out of
    # the way of a limb that comes at the arm is mostly motion along it: with 0.25 the benchmark's
    # forearm that comes down onto the arm at 0.9 m/s (s9_forearm_comes_down) lands on it in 10
    # of 10 trials, against 0 of 10 with 0.5 (cosmik-bench --trials 10 --seed 1 --latency-ms 10).
    # T_s and B at 0.5 m/s: speed_separation_test measures 79 ms and 11 mm from 0.25 m/s (30 ms
    # of it the pace's rate ramp), so about 0.13 s and 30 mm from 0.5 m/s.
    collaborative_speed_m_s: 0.5
    stopping_time_s: 0.15
    stopping_distance_m: 0.04
  contact:
    # Through the MIT frames the measured velocity is quantised (DM8009: about 0.01 rad/s at the
    # joint), which the observer passes on as gain x M(q) x dv, and the motors close the PD on
    # their own samples: in the fault matrix's rows the estimate stays beyond 1.2 N m on joints
    # 1-3 for three cycles in a row in free motion (black boxes of those rows), above the
    # in-process plant's thresholds (1.4-1.8). 2.5x that; the wall row still feels its contact
    # in a few milliseconds.
    threshold_Nm: [3.0, 3.0, 2.5, 2.5, 1.5, 1.5, 1.5]
    # A jolt in the reference (the contact guard's brake plan starts 0.2 rad/s below the reference
    # it replaces, at full deceleration) rings in the estimate for up to 5 ms with a changing
    # sign (a fault-matrix row's black box); a contact holds it on one side. 8 ms, not 3.
    min_cycles_above: 8
  plausibility:
    # Beside the config: tools/demo and the tests start each fresh simulated arm without one.
    last_pose_file: last_pose.yaml
  black_box:
    directory: black_box      # beside the config: tools/demo and the tests keep one per run
