"""REINFORCE: Monte-Carlo policy gradient with a scheduled-std Gaussian policy."""
