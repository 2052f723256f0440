"""dqlcs: a Distributed Q-learning Classifier System on a timed 1990s robot, from Python.

    import dqlcs
    env = dqlcs.Env("scenarios/thesis/approach_goal.toml")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

docs/python.md is the reference; docs/examples/python/ has learners to start from.
"""
from ._dqlcs import __version__, ScenarioError, Stream, load_scenario
from .env import Env, find_scenario
from .group import GroupAECEnv, GroupEnv
from .results import compare, compare_samples, metrics, run, sweep
from .spaces import Discrete, MultiBinary
from .vector import VectorEnv

ENV_ID = "dqlcs/Curly-v0"

try:  # with gymnasium, gymnasium.make("dqlcs/Curly-v0") and gymnasium.make_vec too
    import gymnasium as _gym
    if ENV_ID not in _gym.registry:
        _gym.register(id=ENV_ID, entry_point="dqlcs.env:Env", vector_entry_point="dqlcs.vector:VectorEnv")
except ImportError:
    pass

__all__ = ["Env", "VectorEnv", "GroupEnv", "GroupAECEnv", "find_scenario", "run", "sweep", "compare", "metrics", "compare_samples", "Discrete", "MultiBinary", "ScenarioError", "Stream", "load_scenario", "ENV_ID", "__version__"]
