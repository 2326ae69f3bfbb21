"""The fast model (a speed lever, not shipped) against the full one on the whole bulb insertion.

See test_fast_model_clicks.py.
"""

from __future__ import annotations

import pytest

from bt_insert.sim import contact

from ..cli_runs import TREES, RunDir, run_cli

FULL_NOSLIP = 10
FULL_CUT = ("--set", "world.thread.max_chord_mm=3.0", "--set", "world.thread.lead_in_turns=0")  # 3 mm all along
FAST_NOSLIP = 2
FAST_CUT = ("--set", "world.thread.max_chord_mm=6.0", "--set", "world.thread.lead_in_turns=1")


def _insert(tmp_path, monkeypatch: pytest.MonkeyPatch, noslip: int, *sets: str) -> dict:
    out = tmp_path / f"noslip{noslip}"
    with monkeypatch.context() as patch:
        patch.setitem(contact.GRASP_OPTIONS, "noslip_iterations", noslip)
        code, _, err = run_cli("run", TREES / "bulb_insertion.yaml", "--out", out, "--quiet", *sets)
    summary = RunDir(code, "", err, out).summary
    assert code == 0, err
    return summary


def test_the_fast_model_inserts_the_bulb_as_the_full_one_does(tmp_path, monkeypatch):
    fast = _insert(tmp_path, monkeypatch, FAST_NOSLIP, *FAST_CUT)
    full = _insert(tmp_path, monkeypatch, FULL_NOSLIP, *FULL_CUT)
    keys = ("status", "outcome", "cue_time_s", "engaged_turns", "insertion_depth_mm", "max_abs_force_filt_n")
    print({k: (fast[k], full[k]) for k in keys}, fast["ground_truth"], full["ground_truth"])
    assert fast["outcome"] == full["outcome"] == "threaded" and fast["true_success"]
    # The cue on the same passage of the thread start: within 0.05 of a back-spin turn (0.3 s at
    # 60°/s; a turn is 6 s). Measured 17.078 s against 16.970 s.
    assert fast["cue_time_s"] == pytest.approx(full["cue_time_s"], abs=0.05 * 6.0)
    assert fast["engaged_turns"] == pytest.approx(full["engaged_turns"], abs=0.02)
    assert fast["insertion_depth_mm"] == pytest.approx(full["insertion_depth_mm"], abs=0.3)
    assert fast["max_abs_force_filt_n"] == pytest.approx(full["max_abs_force_filt_n"], rel=0.2)
    # Both on the socket's axis, within the coaxial tolerance (0.55 mm / 1.01°): measured
    # 0.14 mm / 0.14° against 0.18 mm / 0.25° (the coarser chords past the lead-in meet the root).
    b, f = fast["ground_truth"], full["ground_truth"]
    assert b["part_lateral_mm"] == pytest.approx(f["part_lateral_mm"], abs=0.25)
    assert b["part_tilt_deg"] == pytest.approx(f["part_tilt_deg"], abs=0.3)
