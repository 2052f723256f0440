"""What the Python package refuses (#50), each with a message that names the argument, the value
and what is accepted, where it once converted silently or failed deep inside: threads, a state
out of a module's range, a stream's bad parameters, and a group's robots given as a string or
none at all."""
import os

import pytest

import dqlcs

GROUP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scenarios", "examples",
                     "gaff_three_robots.toml")


@pytest.mark.parametrize("jobs", [-1, 0, 1.5, True, "2"])
def test_sweep_and_compare_refuse_jobs_that_are_not_threads(jobs):
    with pytest.raises(ValueError, match=r"jobs .* must be an integer from 1 to 65535"):
        dqlcs.sweep(["approach_goal"], seeds="1-2", trials=5, jobs=jobs)
    with pytest.raises(ValueError, match=r"jobs .* must be an integer from 1 to 65535"):
        dqlcs.compare(["approach_goal", "approach_goal"], seeds="1-2", trials=5, jobs=jobs, labels=["a", "b"])


def test_condition_label_refuses_a_state_the_module_does_not_have():
    env = dqlcs.Env("approach_goal")
    assert env.condition_label(7) != ""
    for state in (8, 99, -1):
        with pytest.raises(ValueError, match=rf"condition_label\({state}\): a state of module 'approach' is 0 to 7"):
            env.condition_label(state)
    group = dqlcs.GroupEnv(GROUP)
    with pytest.raises(ValueError, match=r"condition_label\(99\)"):
        group._env.condition_label(99)


def test_a_stream_refuses_parameters_no_distribution_has():
    s = dqlcs.Stream(1, "x")
    with pytest.raises(ValueError, match=r"below\(0\): n must be at least 1"):
        s.below(0)
    for p in (-0.1, 1.5, float("nan")):
        with pytest.raises(ValueError, match=r"p must be a probability in \[0, 1\]"):
            s.bernoulli(p)
    for mean, sd in ((0.0, -1.0), (0.0, float("inf")), (float("nan"), 1.0)):
        with pytest.raises(ValueError, match=r"standard deviation finite and >= 0"):
            s.normal(mean, sd)
    # What they accept still draws as before: the same seed and name, the same numbers.
    a, b = dqlcs.Stream(1, "x"), dqlcs.Stream(1, "x")
    assert [a.below(4), a.bernoulli(0.0), a.bernoulli(1.0), a.normal(0.0, 0.0)] == \
        [b.below(4), b.bernoulli(0.0), b.bernoulli(1.0), b.normal(0.0, 0.0)]


@pytest.mark.parametrize("cls", [dqlcs.GroupEnv, dqlcs.GroupAECEnv])
def test_a_group_refuses_robots_as_a_string_or_none_at_all(cls):
    with pytest.raises(ValueError, match=r"robots 'ab' must be a list of robot names"):
        cls(GROUP, robots="ab")
    with pytest.raises(ValueError, match=r"robots is empty"):
        cls(GROUP, robots=[])
    with pytest.raises(ValueError, match=r"robots: 1 is not a robot's name"):
        cls(GROUP, robots=["a", 1])
    assert cls(GROUP, robots=["a", "b"]).possible_agents == ["a", "b"]


def test_env_on_a_scenario_it_cannot_play_says_what_would_work(root):
    with pytest.raises(ValueError, match=r"use dqlcs.GroupEnv .* or dqlcs.GroupAECEnv"):
        dqlcs.Env(GROUP)
    holistic = os.path.join(root, "scenarios", "thesis", "holistic.toml")
    with pytest.raises(ValueError, match=r"reads sensors only; module='approach' \(or .*\) would work"):
        dqlcs.Env(holistic)
    assert dqlcs.Env(holistic, module="approach").module == "approach"


def test_an_override_that_is_not_a_finite_number_says_so():
    with pytest.raises(ValueError, match=r"overrides\['learner.alpha'\] = nan: a scenario's numbers are finite"):
        dqlcs.Env("approach_goal", overrides={"learner.alpha": float("nan")})
    with pytest.raises(ValueError, match=r"= inf"):
        dqlcs.run("approach_goal", trials=2, overrides={"learner.alpha": float("inf")})


def test_a_parallel_step_takes_a_dict_of_actions():
    env = dqlcs.GroupEnv(GROUP)
    env.reset(seed=1)
    with pytest.raises(TypeError, match=r"step takes a dict of actions by robot, one for every live robot"):
        env.step(0)


def test_run_into_a_folder_takes_the_command_line_s_lock(tmp_path):
    import fcntl
    out = tmp_path / "out"
    out.mkdir()
    fd = os.open(out, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # as a dqlcs run writing into it holds it
        with pytest.raises(ValueError, match=r"^out .*out: another dqlcs process is writing into it"):
            dqlcs.run("approach_goal", trials=2, out=out)
        assert os.listdir(out) == []  # nothing written, nothing half-written
    finally:
        os.close(fd)
    assert len(dqlcs.run("approach_goal", trials=2, out=out)) == 2
    assert "trials.csv" in os.listdir(out)


def test_run_refuses_an_out_no_folder_can_have():
    with pytest.raises(ValueError, match=r"holds a NUL character"):
        dqlcs.run("approach_goal", trials=2, out="/tmp/a\0b")
    with pytest.raises(ValueError, match=r"^out /proc/dqlcs-x: cannot create it"):
        dqlcs.run("approach_goal", trials=2, out="/proc/dqlcs-x")
    with pytest.raises(ValueError, match=r"must be a folder's path"):
        dqlcs.run("approach_goal", trials=2, out=3)


def test_two_overrides_of_one_file_keep_their_results_apart(approach):
    fast = dqlcs.load_scenario(approach, [("learner.alpha", "0.5")])
    slow = dqlcs.load_scenario(approach, [("learner.alpha", "0.05")])
    for call in (lambda **k: dqlcs.sweep([fast, slow], seeds="1-3", trials=25, **k),
                 lambda **k: dqlcs.compare([fast, slow], seeds="1-3", trials=25, **k)):
        with pytest.raises(ValueError, match=r"two scenarios are named 'approach_goal' .* give labels="):
            call()
        with pytest.raises(ValueError, match=r"'x' is given twice"):
            call(labels=["x", "x"])
        with pytest.raises(ValueError, match=r"labels has 1 labels for 2 scenarios"):
            call(labels=["x"])
    s = dqlcs.sweep([fast, slow], seeds="1-3", trials=25, labels=["fast", "slow"])
    assert sorted(s) == ["fast", "slow"]
    assert list(s["fast"]["main.last20"]) == list(dqlcs.sweep(fast, seeds="1-3", trials=25)["main.last20"])
    assert list(s["slow"]["main.last20"]) == list(dqlcs.sweep(slow, seeds="1-3", trials=25)["main.last20"])
    assert list(s["fast"]["main.last20"]) != list(s["slow"]["main.last20"])
    c = dqlcs.compare([fast, slow], metric="last20", seeds="1-3", trials=25, labels=["fast", "slow"])
    assert sorted(c["values"]) == ["fast", "slow"]
    assert (c["pairs"][0]["a"], c["pairs"][0]["b"]) == ("fast", "slow")
    assert c["pairs"][0]["better"] in (None, "fast", "slow")
