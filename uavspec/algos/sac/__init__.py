"""SAC: twin Q with target networks, tanh-squashed Gaussian actor, entropy tuning."""
