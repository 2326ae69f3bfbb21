"""The grasp's noslip budget against the full one on the whole bulb insertion (see contact.py)."""

from __future__ import annotations

import pytest

from bt_insert.sim import contact

from ..cli_runs import TREES, RunDir, run_cli

FULL_NOSLIP = 10


def _insert(tmp_path, monkeypatch: pytest.MonkeyPatch, noslip: int) -> dict:
    out = tmp_path / f"noslip{noslip}"
    with monkeypatch.context() as patch:
        patch.setitem(contact.GRASP_OPTIONS, "noslip_iterations", noslip)
        code, _, err = run_cli("run", TREES / "bulb_insertion.yaml", "--out", out, "--quiet")
    summary = RunDir(code, "", err, out).summary
    assert code == 0, err
    return summary


def test_the_cheaper_noslip_inserts_the_bulb_as_the_full_one_does(tmp_path, monkeypatch):
    budget = _insert(tmp_path, monkeypatch, contact.GRASP_OPTIONS["noslip_iterations"])
    full = _insert(tmp_path, monkeypatch, FULL_NOSLIP)
    keys = ("status", "outcome", "cue_time_s", "engaged_turns", "insertion_depth_mm", "max_abs_force_filt_n")
    print({k: (budget[k], full[k]) for k in keys}, budget["ground_truth"], full["ground_truth"])
    assert budget["outcome"] == full["outcome"] == "threaded" and budget["true_success"]
    # The cue on the same passage of the thread start: within 0.05 of a back-spin turn (0.3 s at
    # 60°/s; a turn is 6 s). Measured with the 192-line funnel: 17.153 s against 16.970 s (with
    # the 48-line one 17.122 against 17.135: renumbering the socket's geoms alone moved the
    # 5-iteration run's cue by 0.03 s, the noslip sweep being order-dependent).
    assert budget["cue_time_s"] == pytest.approx(full["cue_time_s"], abs=0.05 * 6.0)
    assert budget["engaged_turns"] == pytest.approx(full["engaged_turns"], abs=0.02)
    assert budget["insertion_depth_mm"] == pytest.approx(full["insertion_depth_mm"], abs=0.3)
    b, f = budget["ground_truth"], full["ground_truth"]
    assert b["part_lateral_mm"] == pytest.approx(f["part_lateral_mm"], abs=0.1)
    assert b["part_tilt_deg"] == pytest.approx(f["part_tilt_deg"], abs=0.2)
