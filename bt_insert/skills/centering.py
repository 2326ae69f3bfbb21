r"""Finding the socket's axis by touch: probe the lead-in chamfer from inside, fit a circle.

A socket is never quite where the cell's model says. Its mouth has a lead-in chamfer (a funnel);
held just above the thread, the part can move sideways until its ridge meets that funnel. Moving
out in ``probes`` directions and recording where each contact stops the tool (a guarded move on
the force's magnitude, checked at 1 kHz), the contact points lie on a circle about the socket's
axis at that height:

.. math::

    \min_{c, r} \sum_k \left(\lVert p_k - c \rVert - r\right)^2
    \quad\text{(Kåsa's algebraic fit: } 2 c \cdot p_k + (r^2 - \lVert c\rVert^2) = \lVert p_k\rVert^2\text{)}

The part's thread is a helix, so its ridge meets the funnel at a height (and a radius) that
depends on the direction it faces: before each probe the tool turns by the probe's angle, so
every probe presents the same side of the helix and only the socket's offset changes the
contacts. That holds exactly when the probes start on the axis; starting 1 mm off it, the fit is
off by ≈ 0.3 mm (the part meets the funnel a little round its helix), so a second round of
probes starts from the first round's centre (``rounds``). The last fit's centre, ``c``, is where
the tool goes; the axis there (through ``c``, along
the tool axis) is published as ``socket_axis`` for the screw-in to check itself against.
Robot-side signals only: the tool pose from the joint encoders and the F/T reading.

Example:
    >>> import numpy as np
    >>> ring = [np.array([0.1 + 0.004 * np.cos(a), -0.2 + 0.004 * np.sin(a), 0.3]) for a in np.linspace(0, 6, 8)]
    >>> centre, radius, worst = fit_circle(ring)
    >>> np.round(centre * 1e3, 3), round(radius * 1e3, 3), worst < 1e-9
    (array([ 100., -200.]), 4.0, True)
"""

from __future__ import annotations

import math

import numpy as np
from py_trees.common import Status

from ..robot.pose import Pose, rotation_about
from .base import Failure, Skill, SkillContext


def fit_circle(points: list[np.ndarray]) -> tuple[np.ndarray, float, float]:
    """``(centre xy, radius, worst |residual|)`` of the circle through the points' x, y (m)."""
    p = np.asarray(points, dtype=float)[:, :2]
    a = np.column_stack([2 * p[:, 0], 2 * p[:, 1], np.ones(len(p))])
    sol, *_ = np.linalg.lstsq(a, (p**2).sum(axis=1), rcond=None)
    centre = sol[:2]
    radius = math.sqrt(max(sol[2] + centre @ centre, 0.0))
    worst = float(np.abs(np.linalg.norm(p - centre, axis=1) - radius).max())
    return centre, radius, worst


class CenterOnSocket(Skill):
    """Lower the part to just above the thread, probe the chamfer, move onto the fitted centre.

    Result: ``offset_x_mm``, ``offset_y_mm`` — the measured socket axis against the cell model's
    (the named target ``nominal_target``; where the robot has none, the pose the probing started
    from) — and ``moved_mm``, how far the tool moved to reach it.

    Limits: each probe stops at ``max_probe_mm`` of travel without a contact (FAILURE: "no
    chamfer"), the fitted centre must lie within ``max_offset_mm`` of where the tool started and
    the contacts on a circle within ``max_residual_mm``, the force ceiling and the timeout.
    """

    requires = frozenset({"move_to", "move_velocity"})

    def __init__(self, lower_mm: float = 12.0, probes: int = 6, rounds: int = 2, probe_speed_mm_s: float = 8.0,
                 contact_n: float = 1.5, max_probe_mm: float = 8.0, max_offset_mm: float = 3.0,
                 max_residual_mm: float = 0.6, move_speed_mm_s: float = 20.0, settle_s: float = 0.1,
                 force_ceiling_n: float = 40.0, timeout_s: float = 60.0, nominal_target: str = "socket.approach"):
        super().__init__()
        self.nominal_target = nominal_target  # the named target on the model's socket axis
        self.lower_m = lower_mm * 1e-3
        self.probes = int(probes)
        self.rounds = int(rounds)
        self.probe_speed_m_s = probe_speed_mm_s * 1e-3
        self.contact_n = contact_n
        self.max_probe_m = max_probe_mm * 1e-3
        self.max_offset_m = max_offset_mm * 1e-3
        self.max_residual_m = max_residual_mm * 1e-3
        self.move_speed_m_s = move_speed_mm_s * 1e-3
        self.settle_s = settle_s
        self.force_ceiling_n = force_ceiling_n
        self.timeout_s = timeout_s

    # ---------------------------------------------------------------- phases
    def _start(self, ctx: SkillContext) -> None:
        ctx.monitor.configure(None, ceiling_n=self.force_ceiling_n)
        top = ctx.robot.state().tool
        # Symmetric about the start (±157.5° for 8 probes): a wrist with a finite range copes.
        self._angles = [(k - (self.probes - 1) / 2) * 2 * math.pi / self.probes for k in range(self.probes)]
        self._centre = top.translated([0.0, 0.0, self.lower_m], local=True)  # down the tool axis
        self._start_pose = self._centre
        self._contacts: list[np.ndarray] = []
        self._k, self._round = 0, 1
        self._go(ctx, self._centre, "lower")

    def _go(self, ctx: SkillContext, pose: Pose, phase: str) -> None:
        self._phase, self._target = phase, pose
        ctx.robot.move_to(pose, self.move_speed_m_s, math.radians(60.0))  # within the wrist's 70°/s

    def _probe_pose(self, k: int) -> Pose:
        c = self._centre
        return Pose(c.pos_m.copy(), c.rot @ rotation_about([0.0, 0.0, 1.0], self._angles[k]))

    def _arrived(self, ctx: SkillContext) -> bool:
        # Where a probe starts does not enter the fit (the contact points do), so the moves
        # between probes need only settle, not be exact.
        state = ctx.robot.state()
        pos, ang = state.tool.error_to(self._target)
        return pos < 0.2e-3 and ang < math.radians(0.5) and float(np.linalg.norm(state.tool_lin_vel_m_s)) < 2e-3

    def _update(self, ctx: SkillContext) -> Status:
        robot = ctx.robot
        tripped = self._check_force_ceiling(ctx, self.force_ceiling_n, 0.02)
        if tripped is not None:
            return tripped
        state = robot.state()
        phase = self._phase
        if phase == "probe":
            return self._probing(ctx, state)
        if phase != "settle" and not self._arrived(ctx):
            return Status.RUNNING
        if phase == "centre":
            return Status.SUCCESS
        if phase == "back":
            nxt = self._probe_pose(self._k) if self._k < self.probes else self._centre
            self._go(ctx, nxt, "orient" if self._k < self.probes else "return")
            return Status.RUNNING
        if phase in ("lower", "return"):
            if self._k == self.probes and self._round < self.rounds:
                # Again from the first round's centre: a probe set starting on the axis is unbiased.
                centre, _, _ = fit_circle(self._contacts)
                self._centre = Pose(np.array([centre[0], centre[1], self._centre.pos_m[2]]), self._centre.rot)
                self._contacts, self._k, self._round = [], 0, self._round + 1
                self._go(ctx, self._centre, "return")
                return Status.RUNNING
            if self._k == self.probes:
                return self._fit_and_centre(ctx)
            self._go(ctx, self._probe_pose(self._k), "orient")
        elif phase == "orient":
            # Hold still a moment: a probe that starts while the tool still turns meets the funnel
            # with its helix turned a little further, and the contacts stop lying on one circle.
            robot.hold()
            self._phase, self._settle_until = "settle", robot.time_s + self.settle_s
        elif phase == "settle" and robot.time_s >= self._settle_until:
            robot.tare()  # the probe reads the contact alone
            self._from = state.tool.pos_m.copy()
            # Out along the tool's own x: the tool turned by the probe's angle, so the probe's
            # direction turns with it (the same side of the helix faces the funnel every time).
            robot.move_velocity(np.array([self.probe_speed_m_s, 0.0, 0.0]), np.zeros(3),
                                stop_force_n=self.contact_n, guard="any")
            self._phase, self._probe_t0 = "probe", robot.time_s
        return Status.RUNNING

    def _probing(self, ctx: SkillContext, state) -> Status:
        robot = ctx.robot
        travel = float(np.linalg.norm(state.tool.pos_m - self._from))
        if robot.last_sample().mode == "hold" and robot.time_s > self._probe_t0:
            self._contacts.append(state.tool.pos_m.copy())
            ctx.event("probe", round=self._round, k=self._k, angle_deg=round(math.degrees(self._angles[self._k]), 1),
                      travel_mm=round(travel * 1e3, 3))
            self._k += 1
            # Straight back off the funnel first, turning only once clear: a part that turns while
            # its ridge still touches the funnel screws itself against it (50 N measured) and is
            # knocked over in the grasp, which biases every later contact.
            self._go(ctx, Pose(self._centre.pos_m.copy(), state.tool.rot.copy()), "back")
        elif travel > self.max_probe_m:
            return self._fail(ctx, Failure(
                f"no chamfer: probe {self._k + 1} of {self.probes} travelled {travel * 1e3:.1f} mm without a "
                f"contact (max_probe_mm = {self.max_probe_m * 1e3:g})", "max_probe_mm", travel * 1e3,
                self.max_probe_m * 1e3))
        self.result = {"probes": len(self._contacts)}
        return Status.RUNNING

    def _fit_and_centre(self, ctx: SkillContext) -> Status:
        centre, radius, worst = fit_circle(self._contacts)
        start = self._start_pose
        offset = np.array([centre[0] - start.pos_m[0], centre[1] - start.pos_m[1], 0.0])
        size = float(np.linalg.norm(offset))
        # The estimate is reported against the cell model's socket axis, not against where the
        # approach stopped: a move ends within its tolerance (0.6 mm short, measured), and that
        # residue is the robot's, not the socket's.
        nominal = ctx.robot.named_targets().get(self.nominal_target, start)
        estimate = np.array([centre[0] - nominal.pos_m[0], centre[1] - nominal.pos_m[1]])
        self.result = {"offset_x_mm": estimate[0] * 1e3, "offset_y_mm": estimate[1] * 1e3,
                       "offset_mm": float(np.linalg.norm(estimate)) * 1e3, "moved_mm": size * 1e3,
                       "radius_mm": radius * 1e3, "residual_mm": worst * 1e3, "probes": len(self._contacts)}
        if worst > self.max_residual_m:
            return self._fail(ctx, Failure(f"the contacts lie off a circle by {worst * 1e3:.2f} mm "
                                           f"(max_residual_mm = {self.max_residual_m * 1e3:g}): not a round mouth",
                                           "max_residual_mm", worst * 1e3, self.max_residual_m * 1e3))
        if size > self.max_offset_m:
            return self._fail(ctx, Failure(f"the socket's axis is {size * 1e3:.2f} mm away "
                                           f"(max_offset_mm = {self.max_offset_m * 1e3:g})", "max_offset_mm",
                                           size * 1e3, self.max_offset_m * 1e3))
        axis = Pose(start.pos_m + offset, start.rot.copy())
        ctx.knowledge["socket_axis"] = axis
        ctx.event("centred", offset_x_mm=round(estimate[0] * 1e3, 3), offset_y_mm=round(estimate[1] * 1e3, 3),
                  moved_mm=round(size * 1e3, 3), radius_mm=round(radius * 1e3, 3), residual_mm=round(worst * 1e3, 3))
        self._go(ctx, axis, "centre")
        return Status.RUNNING


__all__ = ["CenterOnSocket", "fit_circle"]
