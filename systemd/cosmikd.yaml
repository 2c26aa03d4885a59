# cosmikd configuration (installed as /etc/cosmik/cosmikd.yaml). Every key is listed with its
# default unless marked "required"; unknown keys are refused, so a typo cannot silently leave a
# safety setting at its default. Check a file with `cosmikd --check-config --config FILE`.
# Units are in the key names; all positions are in the robot base frame ("world").

robot: panda                  # a shipped robot (planner/robots/NAME/NAME.yaml) or a path to a robot YAML

# Motors and buses (required). Format of drivers/arm/panda_sim_arm.yaml: 7 DM-series MIT motors
# on one CAN FD link at 1/5 Mbit/s (set up by systemd/80-can0.network).
arm:
  period_us: 1000             # torque loop period
  reply_deadline_us: 800
  bus_load: reject            # reject | warn: a configuration whose frames do not fit the period
  bus_load_limit: 1.0
  brakes: false               # holding brakes keep the arm up with the motors off; without them
                              # DISABLE over LCM stops and holds instead (a disabled arm would fall)
  buses:
    - {name: can0, uri: "socketcan:can0", bitrate: 1000000, data_bitrate: 5000000}
  motors:
    - {joint: panda_joint1, bus: can0, command_id: 0x01, reply_id: 0x11, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint2, bus: can0, command_id: 0x02, reply_id: 0x12, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint3, bus: can0, command_id: 0x03, reply_id: 0x13, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint4, bus: can0, command_id: 0x04, reply_id: 0x14, model: DM8009, gear_ratio: 2.0}
    - {joint: panda_joint5, bus: can0, command_id: 0x05, reply_id: 0x15, model: DM4340}
    - {joint: panda_joint6, bus: can0, command_id: 0x06, reply_id: 0x16, model: DM4340}
    - {joint: panda_joint7, bus: can0, command_id: 0x07, reply_id: 0x17, model: DM4340}

torque_loop:
  priority: 80                # SCHED_FIFO priority of the torque thread (1..99)
  cpus: []                    # CPUs to pin it to, e.g. [3] on an isolated core
  pd_location: host           # host: the loop sends torque only, clamped to the URDF effort limits |
                              # motor: MIT-mode PD on the motors (their torque is then limited only by
                              # the motor's own T_MAX: set it in the firmware; the loop faults above 1.2 tau_max)
  reference: continuous       # continuous: the plan at each instant | hold_first_stage: the end of its
                              # first stage, held until the next plan (the paper's eq. 21 as written)
  reply_budget_us: 500        # replies are collected until this long after the cycle start
  q_clamp_margin_rad: 0.0     # position references stay this far inside the URDF limits
  q_fault_margin_rad: 0.05    # fault when a joint is this far beyond its limit
  v_fault_fraction: 0.2       # fault when |v| > (1 + this) v_max
  tau_fault_fraction: 0.2     # fault when |tau measured| > (1 + this) tau_max
  stop_accel_fraction: 0.8    # stops decelerate at this fraction of each joint's a_max
  max_plan_age_ms: 250        # a plan older than this counts as stale (0: only its horizon): newer
                              # plans were refused, so stop rather than finish it blind
  heartbeat_timeout_ms: 100   # planner silent this long: stop the arm and hold
  max_plan_deviation_rad: 0.1 # plans starting further than this from the measured q are refused
  max_retime_ms: 0            # a plan from rest where the arm holds, at most this old, is followed
                              # from its start (no step in the reference); its stages then run up
                              # to this much later than planned. 0: never. At 50 ms the simulated
                              # person came 1-2 cm nearer (once into contact) in 2 of 6 flood-row
                              # runs: keep it off with people near the arm
  missed_reply_limit: 5       # consecutive missed replies of one motor that make a fault
  fault_damping_ms: 300       # damping stop before the motors are disabled on a fault
  # gains: {kp_Nm_rad: [7 values], kd_Nms_rad: [7 values]}   # default: tuned for the Panda
  # (with pd_location motor each gain must fit its motor's MIT field: kp <= kp_max x gear_ratio^2,
  # kd <= kd_max x gear_ratio^2, Damiao and CubeMars 500 and 5; the defaults' kd do not)

planner:
  priority: 0                 # 0: SCHED_OTHER; else a FIFO priority below the torque thread's
  cpus: []
  mppi:                       # any key of planner/mppi/mppi_config.hpp, e.g.
    samples: 1000             # K rollouts, at most (see min_samples)
    horizon: 50               # T stages
    dt_s: 0.02                # stage length = planning period
    threads: 2
    scoring: cat              # cat (COSMIK-MPPI) | vanilla
    # The rollouts keep to the torque loop's collaborative speed limit near people
    # (safety.speed_separation: collaborative_distance_m, collaborative_speed_m_s,
    # zone_deceleration_m_s2, cap_retreat), as a constraint like the joint limits: the planner
    # plans the speeds the loop lets the arm move at, instead of passing a person at a speed the
    # loop takes away (the slowed arm then lingers in their way). Checked out to this far beyond
    # the zone; farther, the loop's braking curve alone slows the arm.
    speed_cap_reach_m: 0.15
  # A planning step that takes longer than this share of the planning period lowers K for the
  # next steps (down to min_samples; plan_t.n_rollouts shows it), and K grows back when steps
  # are quick again: the planner keeps its rate on a slower or busier machine. min_samples equal
  # to mppi.samples fixes K.
  step_budget_fraction: 0.75
  min_samples: 64             # default: 64, or mppi.samples when that is smaller
  replan:
    mode: reference           # reference: plan on from the tracked plan | measured
    max_position_error_rad: 0.05
    max_velocity_error_rad_s: 0.5
  # Each plan is checked with exact geometry against the obstacles as seen (human capsules
  # inflated by age): one that reaches contact within window_s, or from contact goes
  # deeper (by min_deepening_m over the window, at all within executed_s), goes out as the
  # fastest stop on the arm's path instead. Moving human capsules (human.prediction) are
  # measured where they will be: when stopping would let the person come deeper than the plan
  # does, the plan goes out. window_s 0 turns the check off.
  contact_guard:
    window_s: 0.2
    min_deepening_m: 0.005
    executed_s: 0.04

lcm:
  url: "udpm://239.255.76.67:7667?ttl=0"   # ttl=0: no datagram leaves this machine
  robot_state_rate_hz: 200
  # A handful of each planning step's rollouts (rollouts_t on channels.rollouts: the TCP paths of
  # the highest-weight and the lowest-survival ones) for cosmik-viz, at most this often. A debug
  # aid: 0 (off) publishes nothing and plans exactly as without it; at most 10.
  rollouts_rate_hz: 0
  # Who may send to cosmikd. Datagrams from this host's own processes are always taken; any
  # other is refused (counted in status_t.rejected_foreign, reason in last_rejection) unless it
  # arrives on a listed interface or from a listed peer. README.md, "Security model".
  accept_from:
    interfaces: []            # e.g. [enp4s0]: a network the robot PC shares with the estimator alone
    peers: []                 # e.g. [192.0.2.2, 10.0.7.0/24]: IPv4 addresses or networks
  channels:
    human_capsules: COSMIK_HUMAN_CAPSULES
    human_keypoints: COSMIK_HUMAN_KEYPOINTS
    scene: COSMIK_SCENE
    goal: COSMIK_GOAL
    command: COSMIK_COMMAND
    robot_state: COSMIK_ROBOT_STATE
    plan: COSMIK_PLAN
    status: COSMIK_STATUS
    rollouts: COSMIK_ROLLOUTS   # rollouts_t, only when rollouts_rate_hz > 0

human:
  # The estimators whose frames are taken (human_*_t.source), in order of preference: the
  # planner follows the first whose data is fresh. Each is checked on its own (capture times
  # must increase; sequence gaps counted). An estimator on another machine gives its clock's
  # offset to this one as measured (`chronyc tracking`, ptp4l), e.g. {name: cam0, clock_offset_ms: 0.4}.
  sources: [cosmik-human]
  max_age_ms: 250             # capture-to-now age beyond which human data is stale
  stale_policy: stop          # stop: rest and hold until fresh data | inflate: plan against the
                              # last capsules grown by age x speed_bound_m_s (up to max_inflation_m)
  speed_bound_m_s: 2.0        # how fast a body part may approach (ISO 13855: 2 m/s for hands)
  inflate_by_age: true        # grow fresh capsules by age x speed_bound_m_s too (latency compensation)
  max_inflation_m: 0.3
  required: true              # before the first human message the human counts as stale
  max_future_ms: 5            # capture times further ahead of this machine's clock (after clock_offset_ms) are refused
  max_radius_m: 0.5           # larger capsule radii are refused as absurd
  box: {min_m: [-2.5, -2.5, -1.5], max_m: [2.5, 2.5, 2.5]}   # every endpoint must be inside (z = 0: robot base)
  # body_model: {...}         # keypoints -> capsules, see daemon/human_input/body_model_yaml.hpp
  # Moving capsules are planned where they will be: each rollout stage sees a capsule at its
  # velocity (a least-squares fit over window_frames frames, clamped to speed_bound_m_s) moved
  # on from the capture to that stage's time, up to lookahead_s past now; then it stays.
  prediction:
    lookahead_s: 0.3          # how far past now the motion is extrapolated (0: off, at most 1)
    window_frames: 8          # frames of the fit (3..30); more: less jitter, more lag
    min_speed_m_s: 0.3        # capsules whose endpoints are slower stay still (1 cm jitter at 25 Hz fits as ~0.04 m/s per axis)
    radius_growth_m_s: 0.5    # a moving capsule grows by this along the extrapolation: the fit lags a turn or a stop
    rest_radius_growth_m_s: 0 # a resting capsule grows by this along it: the fit sees a limb that starts to move only frames later
  # The 1-sigma position uncertainty an estimator reports with its capsules
  # (human_capsules_t.position_std_m, per axis of both endpoints). The torque loop's safety layer
  # always sees the capsules grown by sigmas std-devs; the planner by mode:
  uncertainty:
    mode: inflate             # inflate: the planner's capsules grown by sigmas std-devs too | sample:
                              # they grow by residual_sigmas only and each block of 16 rollouts sees the
                              # person drawn from the uncertainty (block b: draw b mod draws)
    sigmas: 3.0               # the inflation
    draws: 7                  # sample: copies of the scene, drawn anew every planning step (1..64); odd, as
                              # every 4th block samples wide and each draw should meet both kinds
    clip_sigmas: 2.0          # sample: a drawn endpoint moves at most this many std-devs
    residual_sigmas: 1.0      # sample: with clip_sigmas + residual_sigmas <= sigmas every draw lies inside the inflated capsule

goals:
  box: {min_m: [-0.9, -0.9, 0.0], max_m: [0.9, 0.9, 1.2]}    # TCP targets must be inside
  settle_speed_rad_s: 0.05    # a goal within tolerance is reached once the arm is this slow ...
  settle_time_ms: 200         # ... for this long
  max_position_tolerance_m: 0.1

scene:                        # obstacles known at start; a scene_t message replaces them (the scenario files' format too)
  capsules: []                # {p0_m: [x, y, z], p1_m: [x, y, z], radius_m: r}
  spheres: []                 # {center_m: [x, y, z], radius_m: r}
  boxes: []                   # {center_m: [x, y, z], half_extents_m: [hx, hy, hz], quat_wxyz: [1, 0, 0, 0]}
                              # (the surface the robot stands on is not an obstacle: link1's capsule reaches below z = 0)

# Goals, scenes and commands are taken only when signed with the operator key (HMAC-SHA256,
# lcmtypes/operator_mac.hpp), with a counter above the client's last (no replays) and published
# within max_age_ms. cosmik-cli signs with the key it can read: put operators in group cosmik.
operator:
  key_file: /etc/cosmik/operator.key  # 64 hex digits; mode 0640 root:cosmik (the package makes it); relative: beside this file
  max_age_ms: 1000            # older publication times are refused (a replay after a restart)
  max_future_ms: 100          # publication times further ahead of this machine's clock are refused
  accept_enable_resume: false # ENABLE and RESUME (they make the arm move); STOP, HOLD, DISABLE always are
require_rt: true              # missing SCHED_FIFO / mlockall permission is fatal
enable_on_start: true         # enable the motors at start (false: wait for ENABLE)
enable_timeout_ms: 1000
status_period_ms: 20          # status_t at the planner rate

safety:
  # Speed and separation monitoring (ISO/TS 15066, now ISO 10218-2:2025), every torque-loop cycle:
  # the robot's capsules at the measured pose against the newest human capsules. The loop follows
  # the plan at the largest pace (1 .. 0, a category-2 stop on the path) that keeps the separation
  # above S_p = v_h (T_r + T_s) + v_r T_r + B + C + Z plus a slow-down band, and every robot
  # point within collaborative_distance_m of a person at most collaborative_speed_m_s; it speeds up
  # again by itself. status_t / robot_state_t: separation_m, protective_separation_m, speed_scale.
  # The planner plans with the same collaborative limit (planner.mppi.speed_cap_reach_m).
  speed_separation:
    enabled: true
    human_speed_m_s: 2.0          # v_h, ISO 13855's for a hand or arm within 0.5 m (1.6 walking); also x the capsules' age
    reaction_time_s: 0.002        # T_r: feedback to reacting torque, two cycles at 1 kHz (the estimator's latency is the age)
    stopping_time_s: 0.1          # T_s at collaborative_speed_m_s (scaled by speed / it); measured by speed_separation_test
    stopping_distance_m: 0.0125   # B at collaborative_speed_m_s (scaled by (speed / it)^2); at least speed x T_s / 2
    intrusion_distance_m: 0.0     # C: the capsules enclose the whole limb
    position_uncertainty_m: 0.02  # Z = Z_d + Z_r: the estimator's error beyond its radii, plus the robot's (~1 mm)
    slowdown_time_s: 0.2          # the approach slows over the distance it would cover in this time before S_p
    collaborative_distance_m: 0.2
    collaborative_speed_m_s: 0.25 # ISO 10218-1 reduced speed, towards or along a person within collaborative_distance_m
    cap_retreat: false            # true: also motion straight away from the person (false lets the arm yield at speed)
    zone_deceleration_m_s2: 1.25  # points heading into the zone brake along this curve to reach the cap at its edge
    resume_time_s: 0.5            # the pace returns to 1 no faster than over this time
  # Contact detection: a generalized momentum observer on the measured q, v and joint torque with
  # the robot model's dynamics estimates the external joint torque r; |r| above a joint's
  # threshold for min_cycles_above cycles in a row is a contact (status_t: contact, the joint).
  contact:
    enabled: true             # false: the estimate is still computed and logged, nothing reacts
    observer_gain_per_s: 50   # r follows the external torque with time constant 1/gain (20 ms); higher
                              # detects sooner but passes velocity noise as gain x M(q) x dv (at most the loop rate)
    # Per joint [N m]: 1.5x the largest free-motion |r| measured on the simulated Panda (rotor
    # inertia, damping and friction the model lacks) at half the speed limits and up to full
    # acceleration limits. The model error of a real arm differs: measure |r| in its typical
    # motions (status_t / the black box log it) and set these above it.
    threshold_Nm: [1.8, 1.4, 1.5, 1.6, 1.4, 1.7, 1.7]
    min_cycles_above: 3       # a one-cycle spike (a velocity glitch) is no contact
    settle_ms: 100            # the observer starts this long after the loop takes the arm (brakes letting go)
    reaction: stop_and_hold   # stop_and_hold: hold the measured position, refuse plans until an operator
                              # clears it | yield: gravity compensation and damping only, the arm gives way
                              # to the push (plans refused likewise)
  # Plausibility of the motors' feedback, checked every torque-loop cycle; each ends in a fault
  # stop naming the joint (status_t: encoder_jump, encoder_frozen, start_pose_mismatch).
  plausibility:
    # Encoder jump: between two fresh replies dt apart (missed replies widen dt), with measured
    # velocities v0, v1: |q1 - q0| <= (max(|v0|, |v1|) + a_max dt)(dt + slack) + tolerance.
    jump_tolerance_rad: 0.02    # quantisation and a reply a few cycles out of step (~1 degree); a lost turn is 100x more
    jump_timing_slack_us: 1000  # the motors' sampling instants move with the torque thread's wake-up latency
    # Frozen encoder: a position within frozen_band_rad for frozen_window_ms while the reference
    # sent to the joint spanned frozen_min_reference_motion_rad (torque alone proves nothing: a
    # holding arm applies torque at a constant position).
    frozen_window_ms: 100       # > 3x the 10-30 ms of contact detection: a blocked joint faults as the contact it is
    frozen_band_rad: 0.002      # a few position codes: a stuck encoder stays inside, a moving joint leaves it
    frozen_min_reference_motion_rad: 0.05  # above what stiction holds a joint back by (stiction / kp)
    # Start pose: the first complete feedback within this of the last known pose, joint by joint
    # (a lost encoder turn, a re-zeroed motor, an arm moved while the daemon was down). After the
    # fault, ENABLE goes on from where the arm is.
    start_pose_tolerance_rad: 0.05
    # Where the last known pose is kept (written every 0.5 s while the arm moves, and after the
    # motors are disabled on shutdown; a file of another robot is refused at start). Needs
    # arm.brakes: true (a disabled arm without brakes falls away from it). Empty: not kept, no
    # start-pose check. E.g. /var/lib/cosmik/last_pose.yaml (the service's StateDirectory);
    # relative: beside this file.
    last_pose_file: ""
  # The black box: every torque-loop cycle (state, reference, torque, mode, separation, speed
  # scale) of the history_ms before a fault or a contact and the tail_ms after it, written as an
  # LCM log file (lcm-logger's format, channel COSMIK_BLACK_BOX, one black_box_cycle_t per cycle):
  # `lcm-logplayer FILE` replays it, tools/cosmik-spy decodes it. Each file is logged with its
  # path, and the newest is in status_t.black_box_path.
  black_box:
    enabled: true
    directory: /var/lib/cosmik/black_box  # the service's StateDirectory=cosmik; relative: beside this file
    history_ms: 2000          # before the trigger cycle
    tail_ms: 500              # after it, so the reaction is in the file; a trigger in the tail joins that file
    max_files: 20             # the oldest black-box files beyond this are deleted (about 1.5 MB each at 7 joints)

# Faults the daemon injects into itself, for the fault-injection tests
# (tests/integration/cosmikd_fault_matrix_test.cpp). Refused unless every arm bus is loopback:
# (the simulated arm): never against real motors.
# fault_injection:
#   planner: none             # none | stall (sleep stall_ms once) | crash (the thread ends) | nan_plan (every plan from then on)
#   at_plan: 50               # the planning step (counted from start) the fault begins at
#   stall_ms: 200

# The simulated arm's plant beyond the URDF, read by cosmik-simarm and cosmik-bench from the same
# file (drivers/sim/plant_yaml.hpp); cosmikd only checks it. One value per joint, or [] for none.
# plant:
#   damping_Nms_rad: [...]    # viscous joint damping
#   frictionloss_Nm: [...]    # dry friction
#   armature_kgm2: [...]      # reflected rotor inertia
#   q0_rad: [...]             # the pose cosmik-simarm starts in (default: the robot's ready_pose_rad)
