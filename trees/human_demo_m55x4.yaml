# yaml-language-server: $schema=../schema/bt_insert.schema.json
# Human demonstration on the M55×4 external base (the paper's Sec. 2, Fig. 4).
#
# A person holds a hand drill with the threaded body on it and back-spins it onto the base,
# which sits on an F/T sensor; the force under the base spikes once per revolution, at an
# angle that scatters from turn to turn (the paper blames its 3D-printed threads). Here
# the drill is the thread rig and the person is its operator model:
#
#   axial mass 1.5 kg    hand + drill + body, the mass that falls when the thread starts pass
#   preload 10 ± 2 N     the operator's push wanders slowly (no frequency above 0.5 Hz)
#   back-spin 0.3-0.6 rev/s   commanded 162°/s = 0.45 rev/s, varied by ±1/3, unevenly
#   wobble 0.1 N·m       on the holder's tilt springs (≈ 0.03° of tilt in free air)
#   σ = 0.05 mm          radial error per thread node, like a printed part; one clean spike
#                        per turn still (σ moves the cue's angle by ≈ 2°)
#
# The spike's θ scatters by ≈ 4-6° (circular std) from turn to turn. That comes from the hand,
# not the threads: the same two ridge ends meet every turn, and with a steady push and speed
# the cue angle repeats to < 0.3° whatever σ; but the body slides off the ridge end for ≈ 0.1 s
# before it falls, and where it lands depends on the push and the speed of the moment.
#
# The operator fades in over the first second of the press (no step in the push), then
# back-spins ≈ 6 revolutions without stopping at the cue (stop_on_cue: false) so every
# revolution's spike is recorded. The body starts at θ = 45° (initial_angle_deg), ≈ 230°
# before the first cue, so no spike comes while the press is still settling.
#
# Detector arming (settle_tol_n). The detector arms once |Fz − press_n| has stayed under
# settle_tol_n for settle_time_s: its job is to wait out the contact's loading transient.
# The robot's default, 1 N, assumes the press is held at its set-point; an operator's push is
# not — it is press_n ± preload_var, on purpose. So the tolerance here is the operator's
# band plus the robot's 1 N: 2 + 1 = 3 N around the nominal 10 N (the leaf's settle_tol_n
# port, for this tree only; the detector itself is unchanged). The spike threshold is not
# affected: a 2 N swing at ≤ 0.5 Hz changes the filtered force by at most 2π·0.5·2 ≈ 6.3 N/s,
# ≤ 0.63 N within the 100 ms window, against a 5 N threshold.
#
#   bt-insert run trees/human_demo_m55x4.yaml
#   bt-insert run trees/human_demo_m55x4.yaml --set world.thread.imperfection_sigma_mm=0   # perfect threads
#   bt-insert analyze runs/<run>/                                      # spikes, θ, drop

name: human_demo_m55x4

params:
  press_n: 10            # the operator's nominal preload (N)
  preload_var_n: 2       # ... and how far it wanders (N)
  spin_deg_s: 162        # nominal back-spin: 0.45 rev/s
  spin_var_frac: 0.3333  # ± 1/3: 0.3-0.6 rev/s
  turns: 6.25            # ≈ 6 revolutions, each fully seen by the armed detector
  settle_tol_n: 3        # preload_var_n + 1 N (see above)

world:
  robot: drill
  thread: {preset: m55x4, imperfection_sigma_mm: 0.05}
  rig:
    axial_mass_kg: 1.5
    tilt_stiffness_nm_rad: 200   # a wrist gives: the hand is more compliant than the rig's stiff holder
    initial_angle_deg: 45
    operator:
      preload_var_n: $preload_var_n
      spin_var_frac: $spin_var_frac
      wobble_nm: 0.1
      max_freq_hz: 0.5
      fade_in_s: 1.0
  sensor: {rate_hz: 1000, noise_n: 0.05}
  seed: 0

tree:
  sequence:
    name: Human demo M55x4
    children:
      # The participant brings the body down onto the base until they feel the press.
      - DescendUntilForce: {force_n: $press_n, speed_mm_s: 5, max_travel_mm: 40}
      # Back-spin under the (wandering) press, every spike recorded.
      - BackspinUntilCue:
          press_n: $press_n
          speed_deg_s: $spin_deg_s
          cutoff_hz: 10
          range_n: 5
          window_ms: 100
          settle_tol_n: $settle_tol_n
          max_turns: $turns
          stop_on_cue: false
