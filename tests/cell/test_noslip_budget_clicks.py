"""The grasp's noslip budget (contact.GRASP_OPTIONS) against the full one, on the bulb back-spin.

Noslip is global in MuJoCo, so once the bulb is in the socket it also sweeps every thread
contact and was most of the engaged phase's physics cost. The cheaper setting must keep the
physics the cue comes from: the same clicks, the same drops, the grasp still locked.
"""

from __future__ import annotations

import numpy as np
import pytest

from bt_insert.benchmarks.procedures import bulb_backspin
from bt_insert.sensing.analysis import analyze
from bt_insert.sensing.cue import CueDetectorConfig
from bt_insert.sim import contact

FULL_NOSLIP = 10  # the setting every measurement up to this budget was made with


def _clicks(monkeypatch: pytest.MonkeyPatch, noslip: int) -> dict:
    with monkeypatch.context() as patch:
        patch.setitem(contact.GRASP_OPTIONS, "noslip_iterations", noslip)
        run = bulb_backspin("locking_adapter", 4.0)
    log = run.log
    sel = log["t"] >= run.marks["backspin"]
    cfg = CueDetectorConfig(starts=run.cell.thread.starts, press_setpoint_n=10.0)
    a = analyze(log["t"][sel], log["fz"][sel], log["part_theta_rel"][sel], log["tool_z"][sel], cfg)
    slip = run.extra["slip_deg"]
    return {"noslip": int(run.cell.model.opt.noslip_iterations), "spikes": a.n_spikes,
            "amplitudes_n": [s.amplitude_n for s in a.spikes], "drops_m": [s.drop_m for s in a.spikes],
            "background_n": a.background_range_n, "slip_net_deg": float(abs(slip[-1] - slip[0])),
            "slip_ptp_deg": float(np.ptp(slip))}


def test_the_cheaper_noslip_keeps_the_clicks_and_the_grasp_of_the_full_one(monkeypatch):
    budget = _clicks(monkeypatch, contact.GRASP_OPTIONS["noslip_iterations"])
    full = _clicks(monkeypatch, FULL_NOSLIP)
    print("budget", budget, "\nfull", full)
    assert budget["noslip"] < full["noslip"] == FULL_NOSLIP  # the comparison really ran two settings
    assert budget["spikes"] == full["spikes"] == 4  # one click per turn, both ways
    # Measured 30.5–32.8 N against 30.2–32.6 N: the band is ±20 %.
    assert np.mean(budget["amplitudes_n"]) == pytest.approx(np.mean(full["amplitudes_n"]), rel=0.2)
    assert min(budget["drops_m"]) >= 2e-3 and min(full["drops_m"]) >= 2e-3
    assert budget["background_n"] < 2.5  # well under the detector's re-arm level between clicks
    assert budget["slip_net_deg"] <= 1.0 and budget["slip_ptp_deg"] <= 1.0
