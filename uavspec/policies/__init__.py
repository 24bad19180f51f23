"""Policies as objects: whatever chooses an agent's actions in a game (a learner's actor, a
frozen checkpoint, a script). Every source satisfies :class:`~uavspec.policies.base.Policy`.

Modules: :mod:`~uavspec.policies.base` (the protocol and ``GameView``),
:mod:`~uavspec.policies.facts` (what a source is built against), :mod:`~uavspec.policies.
scripts` (the scripted policies, one file each, registered in
:data:`~uavspec.policies.registry.SCRIPTS`) and :mod:`~uavspec.policies.sources` (the spec's
``PolicySource`` and ``make_policy``)."""
