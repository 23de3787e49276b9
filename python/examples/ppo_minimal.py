"""Minimal PPO on navbench.VectorImageNavEnv with PyTorch (Debian's
python3-torch): a small CNN over the frame and the goal (RGB-D each), an
actor and a critic, GAE and the clipped objective. No recurrence: a sketch
to start from, not `navbench train ddppo` (which trains the Table 1 row).

    /usr/bin/python3 python/examples/ppo_minimal.py --episodes EPISODES --scenes HOMES [--steps 4000]

Train on episodes made in train homes (`navbench episodes generate --scenes
TRAIN_HOMES`), never on the test homes.
"""
import argparse
import time

import numpy as np
import torch
from torch import nn

import navbench


def frames(obs):
    """Batched observations -> B x 8 x H x W floats: frame RGB-D, goal RGB-D."""
    def rgbd(rgb, depth):
        return np.concatenate([rgb.astype(np.float32) / 255.0, np.clip(depth / 10.0, 0, 1)[..., None]], axis=-1)
    x = np.concatenate([rgbd(obs["rgb"], obs["depth"]), rgbd(obs["goal_rgb"], obs["goal_depth"])], axis=-1)
    return torch.from_numpy(x).permute(0, 3, 1, 2).contiguous()


class Policy(nn.Module):
    def __init__(self, size):
        super().__init__()
        self.cnn = nn.Sequential(nn.Conv2d(8, 16, 4, 4), nn.ReLU(), nn.Conv2d(16, 32, 3, 2, 1), nn.ReLU(),
                                 nn.Flatten(), nn.Linear(32 * (size // 8) ** 2, 128), nn.ReLU())
        self.actor, self.critic = nn.Linear(128, 4), nn.Linear(128, 1)

    def forward(self, x):
        h = self.cnn(x)
        return self.actor(h), self.critic(h).squeeze(-1)


def train(episodes, scenes, steps=4000, envs=4, threads=2, size=32, rollout=32, epochs=4, lr=1e-3, seed=0, log=print):
    """PPO for `steps` environment steps; returns what happened."""
    torch.manual_seed(seed)
    env = navbench.VectorImageNavEnv(episodes, scenes, num_envs=envs, threads=threads, width=size, height=size,
                                     hfov_deg=104.82, seed=seed)
    obs, _ = env.reset()
    policy = Policy(size)
    opt = torch.optim.Adam(policy.parameters(), lr=lr)
    returns, successes, done_steps, t0 = [], [], 0, time.perf_counter()
    while done_steps < steps:
        xs, acts, logps, vals, rews, nds = [], [], [], [], [], []
        for _ in range(rollout):
            x = frames(obs)
            with torch.no_grad():
                logits, v = policy(x)
            dist = torch.distributions.Categorical(logits=logits)
            a = dist.sample()
            obs, r, term, trunc, info = env.step(a.numpy())
            done = term | trunc
            xs.append(x)
            acts.append(a)
            logps.append(dist.log_prob(a))
            vals.append(v)
            rews.append(torch.from_numpy(r))
            nds.append(torch.from_numpy((~done).astype(np.float32)))
            returns += list(info["episode_return"][done])
            successes += list(info["success"][done])
            done_steps += envs
        with torch.no_grad():
            next_v = policy(frames(obs))[1]
        # GAE(0.99, 0.95), as train ddppo.
        adv, last = torch.zeros(rollout, envs), torch.zeros(envs)
        values = torch.stack(vals + [next_v])
        for t in reversed(range(rollout)):
            delta = rews[t] + 0.99 * values[t + 1] * nds[t] - values[t]
            last = delta + 0.99 * 0.95 * nds[t] * last
            adv[t] = last
        ret = adv + values[:-1]
        adv = (adv - adv.mean()) / (adv.std() + 1e-5)
        x, a, old = torch.cat(xs), torch.cat(acts), torch.cat(logps)
        for _ in range(epochs):
            logits, v = policy(x)
            dist = torch.distributions.Categorical(logits=logits)
            ratio = torch.exp(dist.log_prob(a) - old)
            surrogate = torch.min(ratio * adv.flatten(), torch.clamp(ratio, 0.8, 1.2) * adv.flatten())
            loss = -surrogate.mean() + 0.5 * (v - ret.flatten()).pow(2).mean() - 0.01 * dist.entropy().mean()
            opt.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(policy.parameters(), 0.5)
            opt.step()
        recent = returns[-100:]
        log(f"ppo_minimal: {done_steps}/{steps} steps, {done_steps / (time.perf_counter() - t0):.0f} steps/s, "
            f"{len(returns)} episodes, mean return {np.mean(recent) if recent else float('nan'):.2f}, "
            f"success {100 * np.mean(successes[-100:]) if successes else 0:.0f}%")
    env.close()
    return {"steps": done_steps, "episode_returns": returns, "successes": successes, "loss": float(loss)}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", required=True, help="episodes made in train homes")
    p.add_argument("--scenes", required=True, help="their homes")
    p.add_argument("--steps", type=int, default=4000)
    p.add_argument("--envs", type=int, default=4)
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--size", type=int, default=32)
    a = p.parse_args()
    train(a.episodes, a.scenes, a.steps, a.envs, a.threads, a.size)


if __name__ == "__main__":
    main()
