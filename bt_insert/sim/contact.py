"""Contact parameters and collision bits, in one place.

The values are not MuJoCo's defaults, and each departure has a measured reason
(`shared/notes/thread-physics.md`):

* **Thread contact** — ``solimp`` starts at ``dmin = 0``. With a stiff-from-the-start
  impedance (MuJoCo's 0.9–0.95) a *sliding* ridge-on-ridge contact chatters: it is lost every
  3–4 steps and raw Fz has ≈ 6.5 N standard deviation at any timestep; with ``dmin = 0`` the
  impedance ramps in over the first 0.2 mm of penetration and the noise drops to ≈ 0.08 N.
  ``solref = 0.004`` (time constant, damping ratio 1): MuJoCo's default 0.02 s is so soft that
  the pressed part skips a thread turn.
* **Grasp contact** (pads on the bulb) — held under torsion only with an elliptic friction
  cone plus noslip iterations and a friction impedance ratio above 1 (set globally, see
  :data:`GRASP_OPTIONS`); without noslip every grasp creeps at a rate proportional to the
  torque. ``condim = 4`` adds torsional friction, the paper's Feature C (high-friction tape) against rotation about the bulb axis. Stiffer
  than the thread (``solref 0.002``): a softer grasp let the bulb bounce on its pads after a
  landing.

Collision bits keep the expensive thread capsules out of every pair except the mating
ridges: geom A and B collide when ``(A.contype & B.conaffinity) or (B.contype & A.conaffinity)``.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ContactParams:
    """MuJoCo contact settings applied to a family of geoms."""

    solref: tuple[float, float]
    solimp: tuple[float, float, float]
    friction: tuple[float, float, float]  # sliding, torsional, rolling
    condim: int
    margin_m: float = 0.0

    def apply(self, geom) -> None:  # geom: mujoco.MjsGeom (kept untyped: no import here)
        geom.solref = list(self.solref)
        geom.solimp = [*self.solimp, 0.5, 2.0]
        geom.friction = list(self.friction)
        geom.condim = self.condim
        geom.margin = self.margin_m

    def with_friction(self, sliding: float) -> ContactParams:
        return ContactParams(self.solref, self.solimp, (sliding, *self.friction[1:]), self.condim, self.margin_m)


THREAD_CONTACT = ContactParams(
    solref=(0.004, 1.0),
    solimp=(0.0, 0.95, 0.0002),
    friction=(0.5, 0.005, 0.0001),
    condim=3,
)

# Feature C, the high-friction tape: μ 2.0 (rubbery tape on glass) and torsional friction
# 0.02 m (≈ (2/3)·μ·a for a 15 mm patch). Measured over 4 back-spin turns with the thread's
# clicks: μ 1.2 / 5 mm crept 0.33°/turn; μ 1.5 / 10 mm jumped ≈ 0.4° at each click (1.6–1.8° in
# all); these values hold it to ≈ 0.5°.
PAD_CONTACT = ContactParams(
    solref=(0.002, 1.0),
    solimp=(0.95, 0.99, 0.001),
    friction=(2.0, 0.02, 0.0001),
    condim=4,
)

# Bits: the fixed part's ridge only meets the moving part's ridge and vice versa.
BIT_DEFAULT = 1 << 0
BIT_THREAD_FIXED = 1 << 1
BIT_THREAD_MOVING = 1 << 2
BIT_PAD = 1 << 3
BIT_PART_BODY = 1 << 4  # bulb glass/cap body: meets pads and the table, never the ridges

# World-level options the contacts above rely on (the friction cone, noslip and impratio are
# global in MuJoCo). The cell applies GRASP_OPTIONS whenever its tool is the gripper.
GLOBAL_OPTIONS = {
    "timestep_s": 0.001,
    "integrator": "implicitfast",  # Euler went unstable with a velocity actuator on the spin
    "cone": "elliptic",
}

# The grasp under torsion (pads on the bulb while it is back-spun through four clicks). Measured
# as the bulb's twist about its own axis in the fingers (swing-twist decomposition, so the
# rocking of the bulb does not count), net / peak-to-peak over 4 back-spin turns:
#   impratio 1:  4.0.1 0.52° / 0.67°,  4.1.0 0.88° / 1.03°  (4.1.0's vectorised solver; the
#                slip comes in steps at each click's landing impulse, 0.1–0.5° each)
#   impratio 3:  4.0.1 0.05° / 0.34°,  4.1.0 0.11° / 0.41°
#   impratio 5:  4.0.1 0.02° / 0.29°,  4.1.0 0.02° / 0.29°
#   impratio 10:                       4.1.0 0.32° / 0.50°
# noslip 20 instead of 10 (0.97°) and a tighter noslip tolerance (1.26°) did not help; a
# frictional impedance ratio above 1 makes the friction rows stiffer than the normal ones, so
# the pads stop creeping through each landing impulse.
# The noslip pass is global: once the bulb is in the socket it also sweeps the ≈ 100 thread
# contacts, and it was most of the engaged phase's cost (≈ 60 µs per iteration on 2 cores). Its
# iterations, impratio 5, 4.1.0, same twist measure over 4 back-spin turns:
#   10: 0.02° / 0.29°   7: 0.03° / 0.29°   6: 0.10° / 0.28°   5: 0.07° / 0.26°   4: 0.16° / 0.38°
#    3: 2.15° / 2.34° (slips)   2: 0.35° / 0.55°   1: 0.59° / 0.75°   (not monotonic below 4)
# At 5 the clicks are those of 10 (4 of 4, filtered 30.5–32.8 N against 30.2–32.6 N, drops
# 2.5–3.2 mm) and the bulb insertion ends the same; tests/cell/test_noslip_budget_*.py compare.
# The fast cut of the thread (6 mm chords past a 3 mm lead-in turn, world/threads.py) was
# measured with 2 iterations (00e0bc7, not shipped): 107 µs of physics per simulated ms against
# 128 at 5 (MuJoCo timers, scratch), 5.35× real time in all. It kept the back-spin clicks and the
# grasp over four turns (0.51° / 0.70°), but under the centring's sideways probes the grasp gave
# (a circle 0.76 mm off on one `bench misaligned` case), and the misalignment campaign's cue tree
# reported SUCCESS on a bulb 0.62 mm off the socket's axis (trial 164; with 5 iterations the same
# draw fails its drift check): so 5 stays. Each iteration costs ≈ 10 µs per simulated ms there,
# the pass's projection ≈ 20 more; at 1 the probes tilt the bulb 1.1° in the fingers.
# Tried and left out, for speed: no noslip while the bulb is screwed in (the pass sweeps every
# thread contact, ≈ 100 once engaged). In a scratch profile it halved the nominal episode's physics
# (216 → 114 µs per simulated ms; a screw-in step ≈ 190 µs instead of 400–590) and the grasp still
# held (0.18° of twist over the turn, against −0.28°), but it is not the same physics: without the pass the
# thread contacts creep, the tool drifts less, and the bulb tree on a socket 1 mm / 1° off ended
# SUCCESS with the bulb 2.06 mm off axis where the drift check had caught it at 0.80 mm
# (tests/campaign/test_outcomes.py::test_a_misplaced_socket_makes_the_bulb_tree_fail_rather_than_lie).
#: The fast model's noslip budget (with ``world.threads.FAST_CUT``; measured above, not shipped).
FAST_NOSLIP_ITERATIONS = 2

GRASP_OPTIONS = {
    "noslip_iterations": 5,  # only while the fingers are closed (the backend switches it)
    "impratio": 5.0,
}
