"""`bt-insert bench threads` measures uniform cuts of the helix (3 mm shipped) and the fast cut."""

from bt_insert.benchmarks.threads import RIG_TREE, bench_physics
from bt_insert.paths import tree_path
from bt_insert.tree import load_tree


def test_the_thread_bench_rows_name_the_cut_they_measured():
    world = load_tree(tree_path(None, RIG_TREE)).world
    fast = bench_physics(world, "e27", None, steps=20, repeats=1)
    uniform = bench_physics(world, "e27", 3.0, steps=20, repeats=1)  # the shipped cut
    assert (fast["max_chord_mm"], fast["lead_in_chord_mm"]) == (6.0, 3.0)
    assert (uniform["max_chord_mm"], uniform["lead_in_chord_mm"]) == (3.0, 3.0)
    # Only the turns past the lead-in are cut coarser: fewer capsules, but not half.
    assert 0.5 * uniform["thread_geoms"] < fast["thread_geoms"] < uniform["thread_geoms"]
    assert fast["contacts"] > 0 and uniform["contacts"] > 0  # pressed on its socket, in contact
