"""A deep Q-network (Mnih et al. 2015) of your own, in PyTorch, learning approach_goal (§6.2.2.1)
through dqlcs.VectorEnv: NUM_ENVS robots, each in a world of its own, step together and feed one
network and one replay memory.

    PYTHONPATH=build/release/python /usr/bin/python3 docs/examples/python/dqn.py [SEED] [TRIALS] [NUM_ENVS]

TRIALS counts the trials of all the robots together (default 100, approach_goal's plan, the
robot experience the thesis's QLCS gets); prints the trials' cycles in the order they ended and
the mean of the first and last 20. The network sees what the QLCS sees: the condition bits the
host decodes. Its settings are the arguments of learn(), each said there; docs/results.md
measures it over 1000 seeds against the QLCS (dqn_vs_qlcs.py).

Reproducible on one machine: torch runs on one thread with its deterministic algorithms, its
generator and the action draws seeded from SEED; PyTorch's float kernels are chosen by CPU, so
another machine may draw a network that differs in its last bits and so learns another way.
"""
import sys

import numpy as np
import torch

import dqlcs


def learn(seed=1, trials=100, num_envs=4, scenario="approach_goal", hidden=64, lr=1e-3, gamma=0.9, batch=64,
          memory=10_000, start=64, epsilon_start=1.0, epsilon_end=0.05, epsilon_steps=300, target_every=50,
          reward_scale=100.0):
    """Trains until `trials` trials have ended over the NUM_ENVS robots; returns each trial's
    (cycles, outcome, sim_time_ns, cost) in the order they ended (by step, then robot).

    hidden        units in each of the network's two hidden layers (ReLU)
    lr            Adam's learning rate
    gamma         discount of the next state's value
    batch         transitions a gradient step
    memory        transitions the replay memory holds (the oldest go first)
    start         transitions stored before the first gradient step
    epsilon_*     exploration falls linearly from epsilon_start to epsilon_end over epsilon_steps
                  robot steps (decisions of all robots counted), then stays
    target_every  gradient steps between copies of the network into the target network
    reward_scale  rewards (minus the costs of Table 6.1, tens to a thousand) divided by this
    One gradient step a robot step (NUM_ENVS a vector step), the Huber loss, bootstrapping through
    a truncation (the cycle limit) and not through a termination (goal, E-stop).
    """
    torch.manual_seed(seed)
    torch.set_num_threads(1)
    torch.use_deterministic_algorithms(True)
    rng = np.random.default_rng(seed)
    env = dqlcs.VectorEnv(scenario, num_envs=num_envs)
    bits, n_actions = env.single_observation_space.n, int(env.single_action_space.n)

    def network():
        return torch.nn.Sequential(torch.nn.Linear(bits, hidden), torch.nn.ReLU(), torch.nn.Linear(hidden, hidden),
                                   torch.nn.ReLU(), torch.nn.Linear(hidden, n_actions))

    q, target = network(), network()
    target.load_state_dict(q.state_dict())
    optimiser = torch.optim.Adam(q.parameters(), lr=lr)
    obs_m = np.zeros((memory, bits), np.float32)
    next_m = np.zeros((memory, bits), np.float32)
    act_m = np.zeros(memory, np.int64)
    rew_m = np.zeros(memory, np.float32)
    term_m = np.zeros(memory, np.float32)
    stored, updates, steps, ended = 0, 0, 0, []
    # Worlds seed*num_envs .. seed*num_envs + num_envs - 1: the robots of two seeds never share one.
    obs, _ = env.reset(seed=seed * num_envs)
    restarting = np.zeros(num_envs, bool)  # the step after an episode's end resets it (NEXT_STEP)
    while len(ended) < trials:
        epsilon = max(epsilon_end, epsilon_start - (epsilon_start - epsilon_end) * steps / epsilon_steps)
        with torch.no_grad():
            greedy = q(torch.as_tensor(obs, dtype=torch.float32)).argmax(1).numpy()
        explore = rng.random(num_envs) < epsilon
        actions = np.where(explore, rng.integers(n_actions, size=num_envs), greedy)
        next_obs, rewards, terminations, truncations, infos = env.step(actions)
        for i in np.flatnonzero(~restarting):  # a reset's step is no transition
            k = stored % memory
            obs_m[k], next_m[k], act_m[k] = obs[i], next_obs[i], actions[i]
            rew_m[k], term_m[k] = rewards[i] / reward_scale, float(terminations[i])
            stored += 1
            steps += 1
            if infos["ended"][i]:
                ended.append((int(infos["cycle"][i]), str(infos["outcome"][i]), int(infos["sim_time_ns"][i]),
                              float(infos["trial_cost"][i])))
            if stored >= start:
                sample = rng.integers(min(stored, memory), size=batch)
                o, a, r, o2, t = (torch.as_tensor(x[sample]) for x in (obs_m, act_m, rew_m, next_m, term_m))
                with torch.no_grad():
                    y = r + gamma * (1.0 - t) * target(o2).max(1).values
                loss = torch.nn.functional.smooth_l1_loss(q(o).gather(1, a[:, None]).squeeze(1), y)
                optimiser.zero_grad()
                loss.backward()
                optimiser.step()
                updates += 1
                if updates % target_every == 0:
                    target.load_state_dict(q.state_dict())
        restarting = terminations | truncations
        obs = next_obs
    env.close()
    return ended[:trials]


def random_policy(seed=1, trials=100, num_envs=4, scenario="approach_goal"):
    """The same trials' record under uniform random actions: the baseline a learner must beat."""
    rng = np.random.default_rng(seed)
    env = dqlcs.VectorEnv(scenario, num_envs=num_envs)
    env.reset(seed=seed * num_envs)
    ended = []
    while len(ended) < trials:
        _, _, _, _, infos = env.step(rng.integers(int(env.single_action_space.n), size=num_envs))
        for i in np.flatnonzero(infos["ended"]):
            ended.append((int(infos["cycle"][i]), str(infos["outcome"][i]), int(infos["sim_time_ns"][i]),
                          float(infos["trial_cost"][i])))
    env.close()
    return ended[:trials]


if __name__ == "__main__":
    seed = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    trials = int(sys.argv[2]) if len(sys.argv) > 2 else 100
    num_envs = int(sys.argv[3]) if len(sys.argv) > 3 else 4
    record = learn(seed, trials, num_envs)
    cycles = [t[0] for t in record]
    print("\n".join(f"trial {k + 1}: {c} cycles, {o}" for k, (c, o, _, _) in enumerate(record)))
    print(f"mean cycles: first 20 {np.mean(cycles[:20]):.2f}, last 20 {np.mean(cycles[-20:]):.2f}")
