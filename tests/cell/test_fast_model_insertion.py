"""The fast model against the full one on the whole bulb insertion (see test_fast_model_clicks.py)."""

from __future__ import annotations

import pytest

from bt_insert.sim import contact

from ..cli_runs import TREES, RunDir, run_cli

FULL_NOSLIP = 10
FULL_CHORD_MM = 3.0


def _insert(tmp_path, monkeypatch: pytest.MonkeyPatch, noslip: int, *sets: str) -> dict:
    out = tmp_path / f"noslip{noslip}"
    with monkeypatch.context() as patch:
        patch.setitem(contact.GRASP_OPTIONS, "noslip_iterations", noslip)
        code, _, err = run_cli("run", TREES / "bulb_insertion.yaml", "--out", out, "--quiet", *sets)
    summary = RunDir(code, "", err, out).summary
    assert code == 0, err
    return summary


def test_the_fast_model_inserts_the_bulb_as_the_full_one_does(tmp_path, monkeypatch):
    fast = _insert(tmp_path, monkeypatch, contact.GRASP_OPTIONS["noslip_iterations"])
    full = _insert(tmp_path, monkeypatch, FULL_NOSLIP, "--set", f"world.thread.max_chord_mm={FULL_CHORD_MM}")
    keys = ("status", "outcome", "cue_time_s", "engaged_turns", "insertion_depth_mm", "max_abs_force_filt_n")
    print({k: (fast[k], full[k]) for k in keys}, fast["ground_truth"], full["ground_truth"])
    assert fast["outcome"] == full["outcome"] == "threaded" and fast["true_success"]
    # The cue on the same passage of the thread start: within 0.05 of a back-spin turn (0.3 s at
    # 60°/s; a turn is 6 s). Measured 16.879 s against 16.970 s.
    assert fast["cue_time_s"] == pytest.approx(full["cue_time_s"], abs=0.05 * 6.0)
    assert fast["engaged_turns"] == pytest.approx(full["engaged_turns"], abs=0.02)
    assert fast["insertion_depth_mm"] == pytest.approx(full["insertion_depth_mm"], abs=0.3)
    assert fast["max_abs_force_filt_n"] == pytest.approx(full["max_abs_force_filt_n"], rel=0.2)
    # Both on the socket's axis; the 6 mm chords' flats centre the cap closer than 3 mm's
    # (measured 0.013 mm / 0.05° against 0.176 mm / 0.25°), far inside the 0.5 mm a drift check reads.
    b, f = fast["ground_truth"], full["ground_truth"]
    assert b["part_lateral_mm"] == pytest.approx(f["part_lateral_mm"], abs=0.25)
    assert b["part_tilt_deg"] == pytest.approx(f["part_tilt_deg"], abs=0.3)
