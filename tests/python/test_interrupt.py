"""Ctrl-C stops dqlcs.run between two trials (#50): KeyboardInterrupt is raised, and nothing is
written into `out` (no set, and the folder the run made is gone again). The SIGINT comes from a
timer a moment after the run starts; the run asks for a million trials, so a run that ignored it
would run on for minutes and fail the test by not raising."""
import os
import signal
import threading

import pytest

import dqlcs

GROUP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scenarios", "examples",
                     "gaff_three_robots.toml")


@pytest.mark.parametrize("scenario", ["approach_goal", GROUP], ids=["one robot", "a group"])
def test_ctrl_c_stops_a_run_and_writes_nothing(scenario, tmp_path):
    out = tmp_path / "out"
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            dqlcs.run(scenario, trials=1_000_000, out=out)
    finally:
        timer.cancel()
    assert not out.exists()
    assert len(dqlcs.run(scenario, trials=2)) > 0  # and the next run runs
