"""dqlcs.VectorEnv: many worlds of one scenario stepped together in native code (#51), for learners
that want many samples (deep RL), as EnvPool steps its environments.

Each sub-environment is a dqlcs.Env of its own: its world, its seed, its trials. One call steps
them all on a pool of threads that persists between calls, with the GIL released; observations,
rewards, terminations, truncations and infos come back as numpy arrays. Sub-env i reset with seed s
gives, byte for byte, the transcript of a single Env reset with seed s and given the same actions,
whatever the number of threads. With gymnasium importable it is a gymnasium.vector.VectorEnv, the
vector entry point of dqlcs/Curly-v0:

    gymnasium.make_vec("dqlcs/Curly-v0", num_envs=64, vectorization_mode="vector_entry_point")
"""
import numpy as np

from . import _dqlcs
from .env import _gym, checked_seed, load

try:  # a gymnasium with its vector API: a gymnasium.vector.VectorEnv, with gymnasium's spaces
    if _gym is None:
        raise ImportError("no gymnasium")
    from gymnasium.spaces import Discrete, MultiBinary, MultiDiscrete
    from gymnasium.vector import AutoresetMode, VectorEnv as _Base
except ImportError:  # numpy alone: what gymnasium.vector.VectorEnv gives a vector environment
    from .spaces import Discrete, MultiBinary, Standalone
    MultiDiscrete = None
    AutoresetMode = None

    class _Base(Standalone):
        metadata = {}
        closed = False

        def close(self, **kwargs):
            self.closed = True

# The autoreset modes by the names the world takes, and Gymnasium's values for them.
_MODES = {"next_step": "NextStep", "same_step": "SameStep"}


def _mode_name(mode):
    """'next_step' or 'same_step', from either name or Gymnasium's AutoresetMode (DISABLED is not offered)."""
    value = getattr(mode, "value", mode)
    for name, gym_value in _MODES.items():
        if value in (name, gym_value):
            return name
    raise ValueError(f"autoreset_mode {mode!r} is not one of next_step, same_step (Gymnasium's AutoresetMode "
                     "NEXT_STEP, SAME_STEP)")


class VectorEnv(_Base):
    """VectorEnv(scenario="approach_goal", num_envs=1, seed=None, overrides=None, module=None,
    compute_s=None, threads=1, autoreset_mode="next_step", render_mode=None)

    scenario        a scenario file or a shipped scenario's name, as dqlcs.Env takes it
    num_envs        how many sub-environments
    seed            the first sub-environment's scenario seed before the first reset's seeds
                    (None: the file's); the i-th takes seed + i
    threads         the threads that step them, the caller's among them (no result depends on it)
    autoreset_mode  "next_step" (Gymnasium's default) or "same_step", or an AutoresetMode
    overrides, module, compute_s, render_mode: as dqlcs.Env

    observations  (num_envs, condition bits) int8
    rewards       (num_envs,) float64, minus each cost of Table 6.1
    terminations  the goal was sensed or the E-stop tripped; truncations: the cycle limit or the link
    infos         a dict of arrays, each key with a `_key` mask (all True: every key applies to every
                  sub-environment): trial, session, cycle, sim_time_ns, cost, trial_cost, state,
                  action (-1 where a reset took the step), ended, outcome ("" while it runs); with
                  "same_step", final_obs and final_info (reward, terminated, truncated) where an
                  episode ended in the step, masked by _final_obs and _final_info
    """

    metadata = {"render_modes": ["rgb_array", "ansi"], "render_fps": 4}

    def __init__(self, scenario="approach_goal", num_envs=1, seed=None, overrides=None, module=None,
                 compute_s=None, threads=1, autoreset_mode="next_step", render_mode=None, max_episode_steps=None):
        if max_episode_steps is not None:
            raise ValueError("max_episode_steps: a trial's cycle limit is the scenario's [trials] max_cycles; "
                             "set it with overrides={'trials.max_cycles': N}")
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or not 1 <= num_envs <= 65536:
            raise ValueError(f"num_envs {num_envs!r} must be an integer from 1 to 65536")
        if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or not 1 <= threads <= 1024:
            raise ValueError(f"threads {threads!r} must be an integer from 1 to 1024")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} is not one of {self.metadata['render_modes']}")
        mode = _mode_name(autoreset_mode)
        self.render_mode = render_mode
        self.scenario = load(scenario, overrides)
        self._v = _dqlcs.VectorEnvironment(self.scenario, int(num_envs), "" if module is None else str(module),
                                           None if compute_s is None else float(compute_s), checked_seed(seed),
                                           int(threads), mode)
        self.num_envs = int(num_envs)
        n_actions, bits = self._v.action_count, self._v.condition_bits
        self.single_action_space = Discrete(n_actions)
        self.single_observation_space = MultiBinary(bits)
        self.action_space = (MultiDiscrete(np.full(self.num_envs, n_actions)) if MultiDiscrete is not None
                             else None)
        self.observation_space = MultiBinary((self.num_envs, bits)) if MultiDiscrete is not None else None
        self.action_labels = [self._v.action_label(a) for a in range(n_actions)]
        self.metadata = dict(self.metadata)
        self.metadata["autoreset_mode"] = AutoresetMode(_MODES[mode]) if AutoresetMode is not None else mode
        self._begun = False
        # The instance's step is the compiled one itself (the method below says what it does; it
        # refuses a step before reset too): no Python frame between the learner and the worlds.
        self.step = self._v.step

    def reset(self, *, seed=None, options=None):
        """Begins every sub-environment's next episode. `seed`: an int s (sub-env i gets s + i), a
        list of one seed (or None) a sub-environment, or None (each its next trial). Returns
        (observations, infos)."""
        if options:
            raise ValueError(f"reset takes no options, not {sorted(options)}")
        if seed is None:
            seeds = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            first = checked_seed(seed)
            seeds = [checked_seed(first + i) for i in range(self.num_envs)]
        else:
            seeds = [checked_seed(s) for s in seed]
            if len(seeds) != self.num_envs:
                raise ValueError(f"reset takes {self.num_envs} seeds, one a sub-environment, not {len(seeds)}")
        self._begun = True
        return self._v.reset(seeds)

    def step(self, actions):
        """Hands sub-environment i its action actions[i] and runs them all to their next decision.
        Returns (observations, rewards, terminations, truncations, infos)."""
        return self._v.step(actions)

    def render(self):
        """rgb_array: each sub-environment's room from above, a tuple of (H, W, 3) arrays; ansi: a
        line of text a sub-environment; None without a render_mode."""
        if self.render_mode is None:
            return None
        if self.render_mode == "ansi":
            return tuple(f"sub-env {i} pose ({x:.2f}, {y:.2f}) m {np.degrees(h):.0f} deg"
                         for i, (x, y, h) in enumerate(self._v.pose(i) for i in range(self.num_envs)))
        from .picture import room_picture
        return tuple(room_picture(self.scenario.map, self._v.pose(i) if self._begun else None)
                     for i in range(self.num_envs))

    def close_extras(self, **kwargs):
        pass

    @property
    def threads(self):
        return self._v.threads

    def __repr__(self):
        return f"<dqlcs.VectorEnv {self.scenario.name} num_envs={self.num_envs} threads={self.threads}>"

    __str__ = __repr__
