"""The shipped grasp (contact.GRASP_OPTIONS) against the reference one, on the bulb back-spin.

The reference grasp held the bulb with MuJoCo's noslip pass; the shipped one with stiff friction
rows alone (impratio 100, no pass), because the pass is global and once the bulb is in the socket
it also swept every thread contact. The cheaper grasp must keep the physics the cue comes from:
the same clicks, the same drops, the grasp still locked.
"""

from __future__ import annotations

import numpy as np
import pytest

from bt_insert.benchmarks.procedures import bulb_backspin
from bt_insert.sensing.analysis import analyze
from bt_insert.sensing.cue import CueDetectorConfig
from bt_insert.sim import contact


def _clicks(monkeypatch: pytest.MonkeyPatch, options: dict) -> dict:
    with monkeypatch.context() as patch:
        for key, value in options.items():
            patch.setitem(contact.GRASP_OPTIONS, key, value)
        run = bulb_backspin("locking_adapter", 4.0)
    log = run.log
    sel = log["t"] >= run.marks["backspin"]
    cfg = CueDetectorConfig(starts=run.cell.thread.starts, press_setpoint_n=10.0)
    # drop_m is read within 40 ms of each spike: the "drop >= 2 mm within 40 ms".
    a = analyze(log["t"][sel], log["fz"][sel], log["part_theta_rel"][sel], log["tool_z"][sel], cfg,
                drop_window_s=0.04)
    slip = run.extra["slip_deg"]
    return {"noslip": int(run.cell.model.opt.noslip_iterations), "impratio": float(run.cell.model.opt.impratio),
            "spikes": a.n_spikes, "amplitudes_n": [s.amplitude_n for s in a.spikes],
            "drops_m": [s.drop_m for s in a.spikes], "background_n": a.background_range_n,
            "slip_net_deg": float(abs(slip[-1] - slip[0])), "slip_ptp_deg": float(np.ptp(slip))}


def test_the_stiff_friction_grasp_keeps_the_clicks_and_the_grasp_of_the_reference_one(monkeypatch):
    shipped = _clicks(monkeypatch, dict(contact.GRASP_OPTIONS))
    reference = _clicks(monkeypatch, contact.REFERENCE_GRASP_OPTIONS)
    print("shipped", shipped, "\nreference", reference)
    # The comparison really ran two grasps: no noslip pass against 10 iterations.
    assert shipped["noslip"] == 0 < reference["noslip"] == contact.REFERENCE_GRASP_OPTIONS["noslip_iterations"]
    assert shipped["impratio"] > reference["impratio"]
    assert shipped["spikes"] == reference["spikes"] == 4  # one click per turn, both ways
    # Measured 31–35 N against 30–33 N: the band is ±20 %.
    assert np.mean(shipped["amplitudes_n"]) == pytest.approx(np.mean(reference["amplitudes_n"]), rel=0.2)
    assert min(shipped["drops_m"]) >= 2e-3 and min(reference["drops_m"]) >= 2e-3
    assert shipped["background_n"] < 2.5  # well under the detector's re-arm level between clicks
    assert shipped["slip_net_deg"] <= 1.0 and shipped["slip_ptp_deg"] <= 1.0
