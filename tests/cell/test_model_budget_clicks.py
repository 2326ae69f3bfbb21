"""The shipped model against the full one, on the bulb back-spin.

The shipped model buys its speed in two places (README, Performance): the thread's capsules are
6 mm chords of the helix past a 3 mm lead-in turn on each ridge (fewer thread contacts), and the
grasp's noslip pass, which is global in MuJoCo and so sweeps every thread contact once the bulb
is in the socket, runs 4 iterations. The full model is 3 mm chords all along and 10 iterations,
every measurement before the noslip budget (c2e9149; from then to 9def254 the cut was 3 mm with 5
iterations). The cheaper model must keep the physics the cue comes from: the same clicks, the
same drops, the press between them, the grasp still locked.
"""

from __future__ import annotations

import numpy as np
import pytest

from bt_insert.benchmarks.procedures import bulb_backspin
from bt_insert.sensing.analysis import analyze
from bt_insert.sensing.cue import CueDetectorConfig
from bt_insert.sim import contact
from bt_insert.world.threads import FULL_CUT


def _clicks(monkeypatch: pytest.MonkeyPatch, noslip: int, cut: dict) -> dict:
    with monkeypatch.context() as patch:
        patch.setitem(contact.GRASP_OPTIONS, "noslip_iterations", noslip)
        run = bulb_backspin("locking_adapter", 4.0, thread={"preset": "e27", **cut})
    log = run.log
    sel = log["t"] >= run.marks["backspin"]
    cfg = CueDetectorConfig(starts=run.cell.thread.starts, press_setpoint_n=10.0)
    # drop_m is read within 40 ms of each spike: the "drop >= 2 mm within 40 ms".
    a = analyze(log["t"][sel], log["fz"][sel], log["part_theta_rel"][sel], log["tool_z"][sel], cfg,
                drop_window_s=0.04)
    slip = run.extra["slip_deg"]
    n_thread = sum(1 for i in range(run.cell.model.ngeom) if "ridge" in (run.cell.model.geom(i).name or ""))
    return {"noslip": int(run.cell.model.opt.noslip_iterations), "thread_geoms": n_thread, "spikes": a.n_spikes,
            "amplitudes_n": [s.amplitude_n for s in a.spikes], "drops_m": [s.drop_m for s in a.spikes],
            "background_n": a.background_range_n, "slip_net_deg": float(abs(slip[-1] - slip[0])),
            "slip_ptp_deg": float(np.ptp(slip))}


def test_the_shipped_model_keeps_the_clicks_and_the_grasp_of_the_full_one(monkeypatch):
    shipped = _clicks(monkeypatch, contact.GRASP_OPTIONS["noslip_iterations"], {})
    full = _clicks(monkeypatch, contact.FULL_NOSLIP_ITERATIONS, dict(FULL_CUT))
    print("shipped", shipped, "\nfull", full)
    # The comparison really ran two models: fewer iterations, fewer capsules (102 against 148:
    # the lead-in turn of each ridge is cut as finely as the full model's).
    assert shipped["noslip"] < full["noslip"] == contact.FULL_NOSLIP_ITERATIONS
    assert shipped["thread_geoms"] < 0.75 * full["thread_geoms"]
    assert shipped["spikes"] == full["spikes"] == 4  # one click per turn, both models
    # The band is ±20 % of the full model's filtered amplitude.
    assert np.mean(shipped["amplitudes_n"]) == pytest.approx(np.mean(full["amplitudes_n"]), rel=0.2)
    assert min(shipped["drops_m"]) >= 2e-3 and min(full["drops_m"]) >= 2e-3
    assert shipped["background_n"] < 2.5  # well under the detector's re-arm level between clicks
    assert shipped["slip_net_deg"] <= 1.0 and shipped["slip_ptp_deg"] <= 1.0
