"""dqlcs.Env: a scenario as a Gymnasium environment of Curly (Gymnasium 1.x's Env API).

An episode is one trial of the scenario's plan. Between two decisions the timed world runs as it
runs for dqlcs's own learners: the radio modem's characters, the serial switch, the sonar's time
of flight and the hold, every one a timed event, and the learner's decision taken in the host
computer's compute slot (thesis §5.1.6). The learner sees what the host sees: decoded sensor bits.
"""
import os

import numpy as np

from . import _dqlcs
from ._paths import SCENARIOS
from .spaces import Discrete as _Discrete, MultiBinary as _MultiBinary

try:  # gymnasium is optional: with it, Env is a gymnasium.Env with gymnasium's spaces
    import gymnasium as _gym
    from gymnasium.spaces import Discrete, MultiBinary
    _Base = _gym.Env
except ImportError:  # numpy alone
    _gym = None
    Discrete, MultiBinary = _Discrete, _MultiBinary

    from .spaces import Standalone

    class _Base(Standalone):
        """What gymnasium.Env gives an environment, for when gymnasium is not installed."""
        metadata = {"render_modes": []}
        _np_random = None

        @property
        def np_random(self):
            if self._np_random is None:
                self._np_random = np.random.default_rng()
            return self._np_random

        def reset(self, *, seed=None, options=None):
            if seed is not None:
                self._np_random = np.random.default_rng(seed)

        def close(self):
            pass

TERMINATING = ("goal", "estop")                           # terminated = True
TRUNCATING = ("timeout", "link_failure", "breakdown")     # truncated = True


def find_scenario(scenario):
    """The file a scenario argument names: a path as it is, or the name of a shipped scenario
    ("approach_goal": scenarios/thesis/approach_goal.toml in the build tree, or share/dqlcs/scenarios
    under an install's prefix), as `dqlcs run NAME` finds it. Raises ValueError, listing the
    names there, for a name no shipped scenario has."""
    text = os.fspath(scenario)
    if not isinstance(text, str) or not _dqlcs.is_shipped_name(text) or os.path.exists(text):
        return text
    return _dqlcs.find_shipped(text, [SCENARIOS])


def load(scenario, overrides=None):
    """A scenario file or a shipped scenario's name, loaded and compiled with `overrides`."""
    return _dqlcs.load_scenario(find_scenario(scenario), override_list(overrides))


def checked_seed(seed):
    """`seed` as an int, as `dqlcs run --seed` takes it (0 .. 2**63 - 1); None stays None."""
    if seed is None:
        return None
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= int(seed) <= _dqlcs.MAX_SEED:
        raise ValueError(f"seed {seed!r} must be an integer in [0, {_dqlcs.MAX_SEED}]")
    return int(seed)


def override_list(overrides):
    """{"timing.hold_s": 0.5, ...} as (key, TOML value text) pairs, as `--set key=value` takes them."""
    if overrides is None:
        return []
    if not isinstance(overrides, dict):
        raise TypeError(f"overrides is a dict of key: value, not {type(overrides).__name__}")
    out = []
    for key, value in overrides.items():
        if isinstance(value, bool):
            text = "true" if value else "false"
        elif isinstance(value, (int, np.integer)):
            text = str(int(value))
        elif isinstance(value, (float, np.floating)):
            if not np.isfinite(value):
                raise ValueError(f"overrides['{key}'] = {float(value)!r}: a scenario's numbers are finite")
            text = repr(float(value))
        elif isinstance(value, str):
            text = value
        else:
            raise TypeError(f"overrides['{key}']: a bool, int, float or str, not {type(value).__name__}")
        out.append((str(key), text))
    return out


class Env(_Base):
    """Curly's timed world for a learner of your own, one module of a scenario.

    Env(scenario="approach_goal", seed=None, overrides=None, module=None, compute_s=None, render_mode=None)

    scenario   a scenario file (e.g. "scenarios/thesis/approach_goal.toml"), or a shipped
               scenario's name ("approach_goal"); env.scenario.file is the file it came to
    seed       the scenario seed of the first episode (as `dqlcs run --seed`); None: the file's
    overrides  {"key": value} applied as `dqlcs run --set key=value` would be
    module     the module the learner plays; None: the final session's driving module. It must
               read sensors only and have actions.
    compute_s  the learner's own compute time in seconds, charged in the host's compute slot
               in place of the scenario's [timing] host_compute_ms
    render_mode "rgb_array" (a picture of the room and the robot) or "ansi" (a line of text)

    observation  the module's condition: its sensor bits as a numpy int8 array, first input leftmost
    action       an index into the module's action table, Discrete(2**action bits)
    reward       minus the cost of Table 6.1 of the new sensor reading (or of the E-stop)
    terminated   the goal was sensed, or the E-stop tripped
    truncated    the cycle limit was reached, or the radio link failed
    """

    metadata = {"render_modes": ["rgb_array", "ansi"], "render_fps": 4}

    def __init__(self, scenario="approach_goal", seed=None, overrides=None, module=None, compute_s=None,
                 render_mode=None):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} is not one of {self.metadata['render_modes']}")
        self.render_mode = render_mode
        self.scenario = load(scenario, overrides)
        self._env = _dqlcs.Environment(self.scenario, "" if module is None else str(module),
                                       None if compute_s is None else float(compute_s), checked_seed(seed))
        self.action_space = Discrete(self._env.action_count)
        self.observation_space = MultiBinary(self._env.condition_bits)
        self.action_labels = [self._env.action_label(a) for a in range(self._env.action_count)]
        self._maker = _dqlcs.InfoMaker(self._env)
        # The instance's step is the compiled one itself (the method below says what it does): a
        # Python frame between the learner and the world would cost a tenth of a cycle's time.
        self.step = self._maker.step

    # ---------------------------------------------------------------- Gymnasium's API
    def reset(self, *, seed=None, options=None):
        """Begins the next trial of the plan; with `seed`, the world anew from that scenario seed
        and the trials from the first. Returns (observation, info)."""
        seed = checked_seed(seed)  # a numpy integer too, as a plain int: gymnasium's seeding takes int alone
        super().reset(seed=seed)
        if options:
            raise ValueError(f"reset takes no options, not {sorted(options)}")
        return self._maker.reset(seed)

    def step(self, action):
        """Hands in the decision and runs the world to the next one.
        Returns (observation, reward, terminated, truncated, info)."""
        return self._maker.step(action)  # one call: the action checked, the step, the five values

    def render(self):
        """rgb_array: the room from above (walls, obstacles, beacons, the robot and its heading)
        as an (H, W, 3) uint8 array; ansi: a line of text; None without a render_mode."""
        if self.render_mode is None:
            return None
        if self.render_mode == "ansi":
            return self._text()
        from .picture import room_picture
        return room_picture(self.scenario.map, self._env.pose if self._env.begun else None)

    def close(self):
        pass

    # ---------------------------------------------------------------- beyond Gymnasium
    def rng(self, name=None):
        """A fresh random stream seeded as the built-in one called `name` is (default
        "learner.<module>", the stream the built-in QLCS of this module draws from)."""
        return self._env.stream(f"learner.{self._env.module_name}" if name is None else name)

    @property
    def module(self):
        return self._env.module_name

    def condition_label(self, state):
        """The scenario's reading of a condition (an int), e.g. "goal is 3 units away"."""
        return self._env.condition_label(int(state))

    def _text(self):
        e = self._env
        x, y, h = e.pose
        end = f", {e.outcome}" if e.ended else ""
        return (f"trial {e.trial} cycle {e.cycles} t={e.sim_time_ns / 1e9:.3f} s pose ({x:.2f}, {y:.2f}) m "
                f"{np.degrees(h):.0f} deg | {e.module_name}: {e.condition_label(e.state)}{end}")

    def __repr__(self):
        return f"<dqlcs.Env {self.scenario.name} module={self.module} seed={self._env.seed}>"

    __str__ = __repr__  # gymnasium.Env's own __str__ would say "<Env instance>"
