"""The shipped model against the full one on the whole bulb insertion (see contact.py and
test_model_budget_clicks.py: 6 mm thread chords past a 3 mm lead-in turn and 4 noslip iterations,
against 3 mm chords all along and 10)."""

from __future__ import annotations

import pytest

from bt_insert.sim import contact
from bt_insert.world.threads import FULL_CUT

from ..cli_runs import TREES, RunDir, run_cli

FULL_SETS = tuple(arg for key, value in FULL_CUT.items() for arg in ("--set", f"world.thread.{key}={value}"))


def _insert(tmp_path, monkeypatch: pytest.MonkeyPatch, noslip: int, *sets: str) -> dict:
    out = tmp_path / f"noslip{noslip}"
    with monkeypatch.context() as patch:
        patch.setitem(contact.GRASP_OPTIONS, "noslip_iterations", noslip)
        code, _, err = run_cli("run", TREES / "bulb_insertion.yaml", "--out", out, "--quiet", *sets)
    summary = RunDir(code, "", err, out).summary
    assert code == 0, err
    return summary


def test_the_shipped_model_inserts_the_bulb_as_the_full_one_does(tmp_path, monkeypatch):
    shipped = _insert(tmp_path, monkeypatch, contact.GRASP_OPTIONS["noslip_iterations"])
    full = _insert(tmp_path, monkeypatch, contact.FULL_NOSLIP_ITERATIONS, *FULL_SETS)
    assert shipped["overrides"] == [] and len(full["overrides"]) == len(FULL_CUT)  # two cuts really ran
    keys = ("status", "outcome", "cue_time_s", "engaged_turns", "insertion_depth_mm", "max_abs_force_filt_n")
    print({k: (shipped[k], full[k]) for k in keys}, shipped["ground_truth"], full["ground_truth"])
    assert shipped["outcome"] == full["outcome"] == "threaded" and shipped["true_success"]
    # The cue on the same passage of the thread start: within 0.05 of a back-spin turn (0.3 s at
    # 60°/s; a turn is 6 s).
    assert shipped["cue_time_s"] == pytest.approx(full["cue_time_s"], abs=0.05 * 6.0)
    assert shipped["engaged_turns"] == pytest.approx(full["engaged_turns"], abs=0.02)
    assert shipped["insertion_depth_mm"] == pytest.approx(full["insertion_depth_mm"], abs=0.3)
    assert shipped["max_abs_force_filt_n"] == pytest.approx(full["max_abs_force_filt_n"], rel=0.2)
    # The bulb's end pose (the coarser chords past the lead-in meet the bulb's root).
    s, f = shipped["ground_truth"], full["ground_truth"]
    assert s["part_lateral_mm"] == pytest.approx(f["part_lateral_mm"], abs=0.25)
    assert s["part_tilt_deg"] == pytest.approx(f["part_tilt_deg"], abs=0.3)
