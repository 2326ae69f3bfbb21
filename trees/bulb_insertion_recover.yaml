# yaml-language-server: $schema=../schema/bt_insert.schema.json
# The centred cue tree with recovery: when the screw-in does not look like a thread, back out
# and try again, at most three attempts in all, then let go and retract either way.
#
# One attempt is trees/bulb_insertion_centred.yaml's screw-in, with the socket's tilt found by
# touch too: probe the funnel at two heights 2.4 mm apart, tilt the tool onto the axis the two
# centres give and stand on it (a bulb held upright in a socket tilted 2° threads in 1.3° off its
# axis: within the thread's play, but not coaxial), touch down along it, back-spin to the cue,
# screw in free in tilt under EngageTurns' own check (advance per turn against the lead, drift
# off the measured axis, the tool tipping over, the drive torque: its peak for a jam, its mean over
# the last turn for a part rubbing one side of the thread). Without a tilt estimate (the deeper
# round landed on the thread with less than 0.8 mm of room, or its contacts were off a circle) the
# attempt fails rather than screw in upright in a socket that may lean — after a second try of
# all the probe rounds with each probe moving the other way from the tool, the other side of the
# bulb's thread leading: which side leads decides whether the deeper round works (the bulb's turn
# in the gripper is unknown, and an attempt that starts again turns the probes with the tool, so
# it cannot change that). When any of it fails, the attempt's handler unscrews what was engaged
# (three back-spin turns under a light press, no cue wanted) and lifts the bulb clear to the
# approach pose; the retry then starts the next attempt from there, re-centring first. Built from
# the existing composites only: retry around a cleanup, inside the outer cleanup that always
# releases.
#
#   bt-insert run trees/bulb_insertion_recover.yaml --set world.socket.offset_mm=[0.8,0.4] --set world.socket.tilt_deg=1.5

name: bulb_insertion_recover

params:
  press_n: 10        # contact threshold and back-spin press (N)
  range_n: 5         # cue threshold (N)
  spin_deg_s: 60     # back-spin and screw-in speed (°/s)
  attempts: 3        # screw-in attempts in all
  turning_torque_nm: 0.145  # mean screw-in torque that means rubbing (measured: E27, 5 N press, gen3)

world:
  robot: gen3              # robots/gen3; or drill (the rig)
  tool: gripper            # gripper | mounted_body
  pads: locking_adapter    # or flat
  thread: {preset: e27}    # e27 | m50x3 | m55x4 | smooth, with overrides: starts, pitch_mm, ...
  socket: {pos_m: [0.55, 0.0, 0.10], offset_mm: [0, 0], tilt_deg: 0}
  sensor: {rate_hz: 1000, noise_n: 0.05}
  control: {tilt_stiffness_nm_rad: 0}   # the screw-in's tilt compliance: damped only
  seed: 0

tree:
  sequence:
    name: Insert bulb
    children:
      - MoveTo: {target: bulb.pregrasp}
      - MoveTo: {target: bulb.grasp, speed_mm_s: 30}
      - GraspWithAdapter: {force_n: 40}
      - MoveTo: {target: bulb.lift}
      - MoveTo: {target: socket.approach}
      - cleanup:
          name: Screw in then let go
          on_success: true          # a "finally": release and retract in every case
          body:
            retry:
              attempts: $attempts
              child:
                cleanup:
                  name: One attempt
                  body:
                    sequence:
                      name: Screw in
                      children:
                        - CenterOnSocket:
                            probes: 6
                            rounds: 2
                            tilt_probe_mm: 2.4
                            require_tilt: true
                            retry_facing_deg: 180
                            timeout_s: 150
                        - DescendUntilForce: {force_n: $press_n, speed_mm_s: 5, max_travel_mm: 40}
                        - BackspinUntilCue:
                            press_n: $press_n
                            speed_deg_s: $spin_deg_s
                            cutoff_hz: 10
                            range_n: $range_n
                            window_ms: 100
                            max_turns: 2
                        - EngageTurns: {turns: 2, speed_deg_s: $spin_deg_s, max_drift_mm: 0.8, max_tilt_deg: 2.5, max_turning_torque_nm: $turning_torque_nm}
                  handler:
                    sequence:
                      name: Back out
                      children:
                        # Unscrew what was engaged (at most the two turns and the cue's drop) under a
                        # light press, which unloads a jam first: its ceiling is above the jam's
                        # force (≈ 100 N measured) or the back-out could never start.
                        - BackspinUntilCue: {press_n: 2, speed_deg_s: $spin_deg_s, max_turns: 3, stop_on_cue: false, force_ceiling_n: 150}
                        - MoveTo: {target: socket.approach, speed_mm_s: 10}
          handler:
            Release: {retract_mm: 60}
