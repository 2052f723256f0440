"""dqlcs.run, dqlcs.sweep, dqlcs.compare, dqlcs.metrics and dqlcs.compare_samples: the tool's results in-process."""
import csv
import re
import os

import numpy as np
import pytest

import dqlcs


def test_run_returns_trials_csv_and_writes_nothing_unless_asked(root, approach, tmp_path):
    os.chdir(tmp_path)
    t = dqlcs.run(approach, seed=7)
    assert os.listdir(tmp_path) == []
    with open(os.path.join(root, "tests", "golden", "approach_goal", "trials.csv")) as f:
        golden = list(csv.DictReader(f))
    assert len(t) == len(golden) == 100
    assert t.dtype.names == ("trial", "session", "start", "cycles", "outcome", "sim_time_s", "sim_time_ns", "cost")
    assert [int(c) for c in t.cycles] == [int(r["cycles"]) for r in golden]
    assert [f"{n // 10**9}.{n % 10**9:09d}" for n in t.sim_time_ns] == [r["sim_time_s"] for r in golden]
    assert list(t.outcome) == [r["outcome"] for r in golden]
    dqlcs.run(approach, seed=7, out=tmp_path / "out")
    assert (tmp_path / "out" / "trials.csv").read_text() == open(
        os.path.join(root, "tests", "golden", "approach_goal", "trials.csv")).read()


def test_run_into_a_folder_of_ones_own_files_refuses_at_once_and_keeps_them(approach, tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "paper.tex").write_text("mine\n")
    with pytest.raises(ValueError, match="did not write.*paper.tex"):
        dqlcs.run(approach, seed=7, trials=150000, out=mine)  # refused before 150000 trials are run
    assert sorted(p.name for p in mine.iterdir()) == ["paper.tex"]
    assert (mine / "paper.tex").read_text() == "mine\n"


def test_run_of_a_group_gives_each_robot_its_trials(root):
    g = dqlcs.run(os.path.join(root, "scenarios", "examples", "gaff_three_robots.toml"), seed=7, trials=4)
    assert sorted(g) == ["a", "b", "c"] and all(len(v) == 4 for v in g.values())


def test_sweep_gives_a_row_a_seed_and_does_not_depend_on_threads(approach):
    one = dqlcs.sweep(approach, seeds="1-6", trials=15)
    two = dqlcs.sweep(approach, seeds=[1, 2, 3, 4, 5, 6], trials=15, jobs=2)
    assert one.dtype.names[0] == "seed" and "main.last20" in one.dtype.names
    assert list(one.seed) == [1, 2, 3, 4, 5, 6]
    assert one.tobytes() == two.tobytes()
    both = dqlcs.sweep([approach, approach.replace("approach_goal", "locate_goal")], seeds="1-3", trials=5)
    assert sorted(both) == ["approach_goal", "locate_goal"]


def test_compare_gives_the_test_and_effect_size_of_each_pair(root, approach):
    bba = os.path.join(root, "scenarios", "examples", "bba_approach_goal.toml")
    c = dqlcs.compare([approach, bba], metric="last10", seeds="1-12", trials=20)
    assert c["metric"] == "last10" and c["seeds"] == 12 and not c["higher_is_better"]
    assert set(c["values"]) == {"approach_goal", "bba_approach_goal"}
    assert all(len(v) == 12 for v in c["values"].values())
    (pair,) = c["pairs"]
    assert 0.0 <= pair["p"] <= 1.0 and 0.0 <= pair["a12"] <= 1.0
    assert pair["difference_ci"][0] <= pair["median_difference"] <= pair["difference_ci"][1] or pair["better"] is None
    with pytest.raises(ValueError, match="unknown metric"):
        dqlcs.compare([approach, bba], metric="nope", seeds="1-2", trials=2)
    with pytest.raises(ValueError):
        dqlcs.compare([approach], seeds="1-2")


def test_bad_arguments_raise(approach):
    for seeds in ("x", "5-1", [], [-1]):
        with pytest.raises(ValueError):
            dqlcs.sweep(approach, seeds=seeds, trials=2)
    for trials in (0, -3, 1.5):
        with pytest.raises(ValueError):
            dqlcs.run(approach, trials=trials)
    with pytest.raises(ValueError):
        dqlcs.run(approach, seed=2 ** 63)
    with pytest.raises(dqlcs.ScenarioError, match="from overrides"):
        dqlcs.run(approach, overrides={"trials.count": 0})


def test_a_seed_list_is_a_set_of_integers(approach):
    """A repeated seed would count one run as several: refused as --seeds refuses it, for a text
    and for a list alike; a float, a bool or an empty list is not a seed list."""
    for seeds, says in (("3,3,3", "seed 3 is given 3 times"), ([3, 3, 3], "seed 3 is given 3 times"),
                        ("1-5,3-7", "'1-5' and '3-7' overlap in seeds 3-5"), ([1, 2, 2], "seed 2 is given 2 times"),
                        ([1.7, 2.2], "1.7 is not a seed"), (True, "must be an integer"), ([True], "True is not a seed"),
                        ([], "seeds is empty")):
        with pytest.raises(ValueError, match=re.escape(says)):
            dqlcs.sweep(approach, seeds=seeds, trials=2)
        with pytest.raises(ValueError, match=re.escape(says)):
            dqlcs.compare([approach, approach.replace("approach_goal", "locate_goal")], seeds=seeds, trials=2)
    assert list(dqlcs.sweep(approach, seeds=np.array([4, 2]), trials=2).seed) == [4, 2]


def test_frame_needs_pandas_and_says_so(approach):
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pandas"):
            dqlcs.run(approach, trials=2, frame=True)
        return
    df = dqlcs.run(approach, trials=2, frame=True)
    assert list(df.columns)[:4] == ["trial", "session", "start", "cycles"] and len(df) == 2


def test_metrics_score_a_run_s_trials_as_sweep_does():
    for seed in (1, 2):
        trials = dqlcs.run("approach_goal", seed=seed)
        mine = dqlcs.metrics(trials)
        swept = dqlcs.sweep("approach_goal", seeds=[seed])
        assert set(mine) == set(swept.dtype.names) - {"seed"}
        for column, value in mine.items():
            assert np.isnan(value) and np.isnan(swept[column][0]) or value == swept[column][0], column
    short = dqlcs.metrics([(6, "goal", 9_000_000_000, 310.0)] * 30)
    assert short["main.last20"] == 6.0 and short["main.trials"] == 30 and short["run.sim_s"] == 270.0
    with pytest.raises(ValueError, match="outcome 'won'"):
        dqlcs.metrics([(6, "won", 1, 1.0)] * 30)
    with pytest.raises(ValueError, match="last 20"):
        dqlcs.metrics([(6, "goal", 1, 1.0)] * 10)


def test_compare_samples_is_the_rank_test_and_effect_size_of_compare():
    c = dqlcs.compare_samples([1, 2, 3, 4], [5, 6, 7, 8])
    assert c["u"] == 0 and c["a12"] == 0 and c["exact"] and c["p"] == pytest.approx(2 / 70)
    assert c["a"]["median"] == 2.5 and c["b"]["n"] == 4 and c["magnitude"] == "large"
    never = dqlcs.compare_samples([1, 2, np.inf], [np.inf, np.inf, 3])
    assert never["a12"] < 0.5
    assert dqlcs.compare_samples([1, 2, 3], [2, 3, 4], seed=5) == dqlcs.compare_samples([1, 2, 3], [2, 3, 4], seed=5)
    with pytest.raises(ValueError, match="nan"):
        dqlcs.compare_samples([1, np.nan], [2, 3])
    with pytest.raises(ValueError, match="empty"):
        dqlcs.compare_samples([], [2, 3])
