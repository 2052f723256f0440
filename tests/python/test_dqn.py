"""The deep-RL example (#51): docs/examples/python/dqn.py's DQN in PyTorch learns approach_goal
through dqlcs.VectorEnv within a bounded number of trials, better than random actions, and its
comparison with the QLCS (dqn_vs_qlcs.py) writes its table and figure.
"""
import os
import subprocess
import sys

import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="not checked: the DQN example (no torch importable: Debian's "
                                            "python3-torch, tools/setup.sh installs it)")


def test_the_dqn_learns_approach_goal_better_than_random_actions():
    import dqn
    record = dqn.learn(seed=3, trials=80, num_envs=4)
    assert len(record) == 80
    learned = [t[0] for t in record[-20:]]
    random = [t[0] for t in dqn.random_policy(seed=3, trials=80, num_envs=4)]
    assert np.mean(learned) < 10 < np.mean(random)  # forward fast docks in 6 or 7 cycles
    again = dqn.learn(seed=3, trials=80, num_envs=4)
    assert again == record  # one machine, one thread: the same seed learns the same way


def test_the_comparison_with_the_qlcs_writes_its_table_and_curves(root, tmp_path):
    script = os.path.join(root, "docs", "examples", "python", "dqn_vs_qlcs.py")
    run = subprocess.run([sys.executable, script, "--seeds", "1-2", "--trials", "40", "--out", str(tmp_path),
                          "--jobs", "1"], capture_output=True, text=True, cwd=root)
    assert run.returncode == 0, run.stderr
    summary = (tmp_path / "summary.md").read_text()
    assert summary == run.stdout
    assert "seeds 1-2 (2 seeds), 40 trials" in summary and summary.count("\n| ") == 6
    assert "(`run.sim_s`, s)" in summary and "never reached the criterion" in summary
    svg = (tmp_path / "curves.svg").read_text()
    assert svg.startswith("<svg") and svg.count("<polyline") == 3
    bad = subprocess.run([sys.executable, script, "--seeds", "1,1", "--out", str(tmp_path)], capture_output=True,
                         text=True, cwd=root)
    assert bad.returncode != 0 and "give each seed once" in bad.stderr
