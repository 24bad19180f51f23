"""DDPG: deterministic actor with Gaussian exploration noise, one critic with targets."""
