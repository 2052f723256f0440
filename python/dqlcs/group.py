"""A group of robots ([[robots]], Gaff's DLCS, §4.2.1) for learners of your own, through PettingZoo's
two APIs: dqlcs.GroupAECEnv (agent by agent, pettingzoo.AECEnv) and dqlcs.GroupEnv (a round of
decisions at a time, pettingzoo.ParallelEnv). Each is the PettingZoo class when pettingzoo is
importable, and behaves the same without it.

The robots share one timed world, each on its own execution cycle, so they ask for their
decisions at different simulated times: each asks when its host has decoded its sensor packet.

- GroupAECEnv stops the world at every such moment: agent_selection is the robot that asks, and
  every robot keeps exactly the timing it has in `dqlcs run` (the world waits in that host's
  compute slot, no other event running). A robot whose trial ends (goal, E-stop, cycle limit,
  link failure, breakdown) is selected next with terminated or truncated set, and takes the step
  None, as PettingZoo's AEC API has it.
- GroupEnv (rounds=True, its default) runs a round: the host of a robot that asks holds its robot
  on its last command while the world runs on, until every live robot has asked; then
  step(actions) hands each its action at that moment, and the world runs to the next round. Each
  robot's observation is the decoded message it decides on, each reward the cost of its action in
  the round; but a robot that asked before the round's last waited for it (info "held_ns"), so the
  group's timing is not that of `dqlcs run` (docs/python.md measures by how much). With
  rounds=False it stops at each ask as GroupAECEnv does: the robots that ask (info "asks") take
  their actions, the others' actions are dropped. Use GroupAECEnv where the timing matters.

A robot's reward is minus the cost of Table 6.1 of the message its host decodes after its action
(or of the E-stop, at its end), as in dqlcs.Env. Robots not named in `robots` run their built-in
learners and share classifiers over the bus as in `dqlcs run`; a robot played from Python has no
classifiers and neither offers nor takes any. A robot whose trial ends before its first decision
is not among a group trial's agents (outcome(agent) says how it ended).
"""
import warnings
from collections.abc import Mapping

import numpy as np

from . import _dqlcs
from .env import Discrete, MultiBinary, TERMINATING, TRUNCATING, checked_seed, load

try:  # pettingzoo is optional: with it, the envs are its AECEnv and ParallelEnv
    from pettingzoo import AECEnv as _AECBase, ParallelEnv as _ParallelBase
except ImportError:
    class _AECBase:
        pass

    class _ParallelBase:
        pass


class _Group:
    """What both APIs share: the world, the agents' spaces, infos, state and pictures."""

    metadata = {"render_modes": ["ansi", "rgb_array"]}

    def __init__(self, scenario, seed, overrides, robots, render_mode, rounds):
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode {render_mode!r} is not one of {self.metadata['render_modes']}")
        self.render_mode = render_mode
        if isinstance(robots, (str, bytes)) or robots is not None and not hasattr(robots, "__iter__"):
            raise ValueError(f"robots {robots!r} must be a list of robot names (e.g. ['a', 'b']), or None for all")
        if robots is not None:
            robots = list(robots)
            if not robots:
                raise ValueError("robots is empty: name the robots to play (e.g. ['a', 'b']), or give None for all")
            for r in robots:
                if not isinstance(r, str):
                    raise ValueError(f"robots: {r!r} is not a robot's name (a string)")
        self.scenario = load(scenario, overrides)
        self._env = _dqlcs.GroupEnvironment(self.scenario, robots or [], checked_seed(seed), rounds)
        names = self._env.robot_names
        self._index = {n: i for i, n in enumerate(names)}
        self.possible_agents = [n for i, n in enumerate(names) if self._env.played(i)]
        self.agents = []
        self.action_labels = [self._env.action_label(a) for a in range(self._env.action_count)]
        bits = self._env.condition_bits
        # One space object an agent, the same at every call (PettingZoo seeds them one by one).
        self.action_spaces = {n: Discrete(self._env.action_count) for n in self.possible_agents}
        self.observation_spaces = {n: MultiBinary(bits) for n in self.possible_agents}
        self.state_space = MultiBinary(bits * len(self.possible_agents))

    def action_space(self, agent):
        return self.action_spaces[agent]

    def observation_space(self, agent):
        return self.observation_spaces[agent]

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    @property
    def unwrapped(self):
        return self

    def observe(self, agent):
        """The condition bits of the last message robot `agent`'s host decoded (int8)."""
        return self._env.observation(self._index[agent])

    def state(self):
        """The group's state as its hosts know it: every played robot's observation, in
        possible_agents order (int8, bits x robots); sensor bits only, never a position."""
        return np.concatenate([self.observe(n) for n in self.possible_agents])

    def outcome(self, agent):
        """How robot `agent`'s trial in this group trial ended ("goal", "estop", ...), "" while it runs."""
        return self._env.outcome(self._index[agent]) or ""

    def rng(self, agent, name=None):
        """Robot `agent`'s stream called `name` (default "learner.<module>"), seeded as its built-in learner's."""
        return self._env.stream(self._index[agent], f"learner.{self._env.module_name}" if name is None else name)

    def render(self):
        """ansi: a line, each played robot's position and state; rgb_array: the room from above with
        every robot; None without a render_mode."""
        if self.render_mode is None:
            return None
        e = self._env
        if self.render_mode == "rgb_array":
            from .picture import room_picture
            return room_picture(self.scenario.map, [e.pose(i) for i in range(len(e.robot_names))] if e.begun else None)
        parts = []
        for n in self.possible_agents:
            i = self._index[n]
            x, y, _ = e.pose(i)
            state = "asks" if e.awaits(i) else (self.outcome(n) or "runs")
            parts.append(f"{n} ({x:.2f}, {y:.2f}) {state}")
        return f"group trial {e.trial} t={e.sim_time_ns / 1e9:.3f} s | " + "; ".join(parts)

    def close(self):
        pass

    def __str__(self):
        return self.metadata["name"]

    def _reset_world(self, seed, options):
        if options:
            warnings.warn(f"reset options {sorted(options)} ignored: dqlcs's group environments take none",
                          stacklevel=3)
        self._env.reset(checked_seed(seed))
        # The played robots up for this group trial and still running (a robot ended before its
        # first decision is not an agent of it).
        self.agents = [n for n in self.possible_agents if self._env.running(self._index[n])]

    def _checked_action(self, agent, action):
        if not self.action_space(agent).contains(action):
            raise ValueError(f"action {action!r} for {agent!r} is not in {self.action_space(agent)}")
        return int(action)

    def _info(self, agent):
        """Robot `agent`'s info: every key at every step, one type each (PettingZoo, like dqlcs.Env)."""
        e, i = self._env, self._index[agent]
        outcome = e.outcome(i)
        now, asked = e.sim_time_ns, (-1 if outcome is not None else e.asked_at_ns(i))
        state = e.state(i)
        return {"group_trial": e.trial, "cycle": e.cycles(i), "sim_time_s": now / 1e9, "sim_time_ns": now,
                "asks": e.awaits(i), "asked_at_ns": asked, "held_ns": now - asked if e.awaits(i) else 0, "cost": e.cost(i),
                "trial_cost": e.trial_cost(i), "state": state, "condition": e.condition_label(state),
                "packet": e.packet(i), "ended": outcome is not None, "outcome": outcome or "",
                "ended_at_ns": -1 if outcome is None else e.ended_at_ns(i)}

    def _begun(self):
        if not self._env.begun:
            raise RuntimeError("step before reset: call reset() to begin an episode")


class GroupAECEnv(_Group, _AECBase):
    """GroupAECEnv(scenario, seed=None, overrides=None, robots=None, render_mode=None): the
    robots named in `robots` (None: all) played from Python, one decision at a time (PettingZoo's
    AEC API: agent_iter, last, observe, step(action), rewards, terminations, truncations, infos)."""

    # Not parallelizable by PettingZoo's aec_to_parallel, which steps the agents in a fixed order:
    # here the world picks who asks next. GroupEnv is the parallel view.
    metadata = dict(_Group.metadata, name="dqlcs_group_aec_v0", is_parallelizable=False)

    def __init__(self, scenario, seed=None, overrides=None, robots=None, render_mode=None):
        _Group.__init__(self, scenario, seed, overrides, robots, render_mode, rounds=False)
        self.agent_selection = None
        self.rewards, self._cumulative_rewards, self.terminations, self.truncations, self.infos = {}, {}, {}, {}, {}

    def reset(self, seed=None, options=None):
        """The next group trial; with `seed`, the world and every robot's learner anew from it."""
        self._reset_world(seed, options)
        self.rewards = dict.fromkeys(self.agents, 0.0)
        self._cumulative_rewards = dict.fromkeys(self.agents, 0.0)
        self.terminations = dict.fromkeys(self.agents, False)
        self.truncations = dict.fromkeys(self.agents, False)
        self.infos = {n: self._info(n) for n in self.agents}
        self._select()

    def step(self, action):
        """The selected robot's action (None for one whose trial ended), then the world on to the
        next robot that asks, or that ended."""
        self._begun()
        agent = self.agent_selection
        if agent is None:
            raise RuntimeError("step after the group trial ended: call reset()")
        if self.terminations[agent] or self.truncations[agent]:
            if action is not None:
                raise ValueError(f"{agent!r}'s trial ended: its only action is None")
            for d in (self.rewards, self._cumulative_rewards, self.terminations, self.truncations, self.infos):
                del d[agent]
            self.agents.remove(agent)
            self.rewards = dict.fromkeys(self.agents, 0.0)
            self._select()
            return
        self._env.step(self._index[agent], self._checked_action(agent, action))
        self._cumulative_rewards[agent] = 0.0
        self.rewards = dict.fromkeys(self.agents, 0.0)
        e = self._env
        for n in self.agents:
            i = self._index[n]
            if self.terminations[n] or self.truncations[n]:
                continue  # ended before, waiting for its step None
            outcome = e.outcome(i)
            if outcome is None and not e.awaits(i):
                continue  # runs on, no news
            self.rewards[n] = -e.cost(i)
            self.terminations[n] = outcome in TERMINATING
            self.truncations[n] = outcome in TRUNCATING
            self.infos[n] = self._info(n)
        for n, r in self.rewards.items():
            self._cumulative_rewards[n] += r
        self._select()

    def last(self, observe=True):
        """(observation, reward since the agent last acted, terminated, truncated, info) of agent_selection."""
        agent = self.agent_selection
        if agent is None:
            raise RuntimeError("no agent is selected: the group trial ended or has not begun")
        return (self.observe(agent) if observe else None, self._cumulative_rewards[agent],
                self.terminations[agent], self.truncations[agent], self.infos[agent])

    def agent_iter(self, max_iter=2 ** 63):
        """agent_selection, until no agent is left or after max_iter steps."""
        while self.agents and max_iter > 0:
            max_iter -= 1
            yield self.agent_selection

    def _select(self):
        """The first robot whose trial ended (it steps None before the world runs on), else the one that asks."""
        ended = [n for n in self.agents if self.terminations[n] or self.truncations[n]]
        a = self._env.awaiting
        self.agent_selection = ended[0] if ended else (None if a is None else self._env.robot_names[a])


class GroupEnv(_Group, _ParallelBase):
    """GroupEnv(scenario, seed=None, overrides=None, robots=None, render_mode=None, rounds=True):
    the robots named in `robots` (None: all) played from Python through PettingZoo's parallel API:
    reset() -> (observations, infos), step(actions) -> (observations, rewards, terminations,
    truncations, infos), dicts by robot name, an action for every live robot at every step.

    rounds=True: a step is a round of decisions, every live robot's action used at once, each robot
    held by its host from its ask to the round's moment (info "held_ns"). rounds=False: the world
    stops at each ask, with the timing of `dqlcs run`, and only the robots that ask (info "asks")
    have their actions used; the others' are dropped, their observation is the message they last
    decided on and their reward 0."""

    metadata = dict(_Group.metadata, name="dqlcs_group_v0")

    def __init__(self, scenario, seed=None, overrides=None, robots=None, render_mode=None, rounds=True):
        if not isinstance(rounds, bool):
            raise ValueError(f"rounds {rounds!r} must be True or False")
        _Group.__init__(self, scenario, seed, overrides, robots, render_mode, rounds=rounds)
        self.rounds = rounds

    def reset(self, seed=None, options=None):
        """The next group trial, run until the first stop for decisions (in rounds, every played
        robot has asked); with `seed`, the world and every robot's learner anew from it."""
        self._reset_world(seed, options)
        return {n: self.observe(n) for n in self.agents}, {n: self._info(n) for n in self.agents}

    def step(self, actions):
        """An action for every live robot (exactly the ones in `agents`); the robots that ask take
        theirs now (in rounds, all of them) and the world runs to the next stop. The dicts hold
        every robot live at the step's start; the ones that ended leave `agents`."""
        self._begun()
        if not self.agents:
            raise RuntimeError("step after the group trial ended: call reset()")
        if not isinstance(actions, Mapping):
            raise TypeError(f"step takes a dict of actions by robot, one for every live robot {sorted(self.agents)} "
                            f"(e.g. {{{self.agents[0]!r}: 0}}), not {actions!r}")
        if set(actions) != set(self.agents):
            raise ValueError(f"step takes an action for every live robot, {sorted(self.agents)}, "
                             f"not {sorted(actions)}")
        e = self._env
        chosen = [(self._index[n], self._checked_action(n, actions[n])) for n in self.agents]
        for i, a in [(i, a) for i, a in chosen if e.awaits(i)]:
            e.step(i, a)
        live = list(self.agents)
        outcomes = {n: self.outcome(n) for n in live}
        obs = {n: self.observe(n) for n in live}
        # A robot's reward comes with its next ask, or its end: 0 for one still between the two.
        rewards = {n: -e.cost(self._index[n]) if outcomes[n] or e.awaits(self._index[n]) else 0.0 for n in live}
        terminations = {n: outcomes[n] in TERMINATING for n in live}
        truncations = {n: outcomes[n] in TRUNCATING for n in live}
        infos = {n: self._info(n) for n in live}
        self.agents = [n for n in live if not outcomes[n]]
        return obs, rewards, terminations, truncations, infos
