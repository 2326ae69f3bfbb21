"""Cached Gen3-cell runs for the tests (each experiment runs once per test session), and the
bulb back-spin's clicks under patched grasp options (not cached: the options are not arguments)."""

import functools

import numpy as np
import pytest

from bt_insert.benchmarks import procedures as _cell
from bt_insert.benchmarks.procedures import BulbInGrip, approach_and_touch, breakaway_torque_nm, grasp_bulb, make_cell

backspin_test = functools.lru_cache(maxsize=None)(_cell.backspin_test)
bulb_backspin = functools.lru_cache(maxsize=None)(_cell.bulb_backspin)
misaligned_insertion = functools.lru_cache(maxsize=None)(_cell.misaligned_insertion)



def backspin_clicks(monkeypatch: pytest.MonkeyPatch, grasp_options: dict, thread: dict | None = None) -> dict:
    """Back-spin the grasped bulb 4 turns with ``contact.GRASP_OPTIONS`` patched to *grasp_options*:
    its clicks (drops read within 40 ms of each spike, the issue's "drop >= 2 mm within 40 ms"), the
    grasp's twist in the fingers, and what the model really ran with."""
    from bt_insert.sensing.analysis import analyze
    from bt_insert.sensing.cue import CueDetectorConfig
    from bt_insert.sim import contact

    with monkeypatch.context() as patch:
        for key, value in grasp_options.items():
            patch.setitem(contact.GRASP_OPTIONS, key, value)
        run = _cell.bulb_backspin("locking_adapter", 4.0, **({"thread": thread} if thread else {}))
    log = run.log
    sel = log["t"] >= run.marks["backspin"]
    cfg = CueDetectorConfig(starts=run.cell.thread.starts, press_setpoint_n=10.0)
    a = analyze(log["t"][sel], log["fz"][sel], log["part_theta_rel"][sel], log["tool_z"][sel], cfg,
                drop_window_s=0.04)
    slip = run.extra["slip_deg"]
    model = run.cell.model
    return {"noslip": int(model.opt.noslip_iterations), "impratio": float(model.opt.impratio),
            "thread_geoms": sum(1 for i in range(model.ngeom) if "ridge" in (model.geom(i).name or "")),
            "spikes": a.n_spikes, "amplitudes_n": [s.amplitude_n for s in a.spikes],
            "drops_m": [s.drop_m for s in a.spikes], "background_n": a.background_range_n,
            "slip_net_deg": float(abs(slip[-1] - slip[0])), "slip_ptp_deg": float(np.ptp(slip))}


__all__ = ["backspin_clicks", "BulbInGrip", "approach_and_touch", "backspin_test", "breakaway_torque_nm", "bulb_backspin", "grasp_bulb",
           "make_cell", "misaligned_insertion"]
