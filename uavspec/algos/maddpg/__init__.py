"""MADDPG: decentralised deterministic actors, one centralised critic per agent."""
