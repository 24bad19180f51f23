"""PPO: clipped surrogate, GAE, optional value clipping, dual-clip and normalisation."""
