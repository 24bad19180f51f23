"""Policies as objects: whatever chooses an agent's actions in a game (a learner's actor, a
frozen checkpoint, a script). Every source satisfies :class:`~uavspec.policies.base.Policy`."""
