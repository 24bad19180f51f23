"""Trial slots: which planned trial of a study each Optuna trial is, and which are done.

A trial takes slot ``k`` by setting the user attribute ``slot`` right after ``ask``. A slot is
*finished* when a trial holding it is COMPLETE, PRUNED, or FAIL for a final reason (a
divergence, invalid hyperparameters). A FAIL trial whose ``fail_reason`` is missing (failed by
Optuna's heartbeat check), ``interrupted`` or an unexpected ``error`` is *retryable*: its slot
runs again with the same parameters and seed. Trials marked ``surplus`` (they lost a race for
a slot) never count. Pure functions over :class:`optuna.trial.FrozenTrial`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from optuna.trial import FrozenTrial, TrialState

SLOT = "slot"
FAIL_REASON = "fail_reason"
SURPLUS = "surplus"
INTERRUPTED = "interrupted"
_RETRYABLE = (INTERRUPTED, "error")


def retryable(trial: FrozenTrial) -> bool:
    """A FAIL trial whose slot must run again (interrupted, crashed, or failed as stale)."""
    if trial.state != TrialState.FAIL or trial.user_attrs.get(SURPLUS):
        return False
    reason = trial.user_attrs.get(FAIL_REASON)
    return reason is None or str(reason).startswith(_RETRYABLE)


def is_final(trial: FrozenTrial) -> bool:
    """COMPLETE, PRUNED, or FAIL for a reason that rerunning would not change."""
    if trial.user_attrs.get(SURPLUS) or SLOT not in trial.user_attrs:
        return False
    if trial.state in (TrialState.COMPLETE, TrialState.PRUNED):
        return True
    return trial.state == TrialState.FAIL and not retryable(trial)


@dataclass
class SlotState:
    """The trials of one slot: the one that finished it, those running, those to retry."""

    slot: int
    finished: FrozenTrial | None = None
    running: list[FrozenTrial] = field(default_factory=list)
    retry: list[FrozenTrial] = field(default_factory=list)

    @property
    def done(self) -> bool:
        return self.finished is not None

    @property
    def free(self) -> bool:
        """Neither finished nor taken by a running trial."""
        return self.finished is None and not self.running

    def owner(self) -> int | None:
        """Number of the running trial that holds the slot (the lowest), if any."""
        return min((t.number for t in self.running), default=None)


def slot_states(trials: Sequence[FrozenTrial], planned: int) -> list[SlotState]:
    """One :class:`SlotState` per planned slot (trials of other slots are ignored)."""
    states = [SlotState(k) for k in range(planned)]
    for trial in sorted(trials, key=lambda t: t.number):
        slot = trial.user_attrs.get(SLOT)
        if not isinstance(slot, int) or not 0 <= slot < planned or trial.user_attrs.get(SURPLUS):
            continue
        state = states[slot]
        if is_final(trial):
            if state.finished is None:
                state.finished = trial
        elif trial.state == TrialState.RUNNING:
            state.running.append(trial)
        elif retryable(trial):
            state.retry.append(trial)
    return states


def next_free_slot(states: Sequence[SlotState], history_free: int | None = None) -> int | None:
    """The lowest slot that is neither finished nor running, and may start now.

    ``history_free``: the slots below it come out the same whatever other trials are finished
    when they run (see :func:`history_free_slots`), so they may run side by side. A slot from
    it on waits until every lower slot is finished: it then sees exactly what it would see in
    one process, which keeps a parallel study equal to a serial one. None: no slot waits."""
    for state in states:
        if not state.free:
            continue
        if history_free is None or state.slot < history_free:
            return state.slot
        if all(s.done for s in states[: state.slot]):
            return state.slot
        return None
    return None


def history_free_slots(
    sampler_kind: str, sampler_startup: int, pruner_kind: str, pruner_startup: int, sampled: bool
) -> int:
    """How many leading slots do not depend on the other trials of their study.

    A slot's parameters depend on the finished trials only once TPE leaves its random start
    (``n_startup_trials`` complete trials; each sampler is seeded by the slot, so the random
    draws are the slot's own); the median pruner acts only from ``n_startup_trials`` complete
    trials on. While only slots below both limits run, fewer complete trials than either limit
    can exist, so each of those slots samples and prunes exactly as it would alone."""
    limits = [10**9]
    if sampled and sampler_kind == "tpe":
        limits.append(sampler_startup)
    if pruner_kind != "none":
        limits.append(pruner_startup)
    return min(limits)


def all_done(states: Sequence[SlotState]) -> bool:
    return all(s.done for s in states)


def retry_params(state: SlotState) -> dict[str, object] | None:
    """Parameters of the slot's latest retryable trial that got as far as sampling them."""
    for trial in reversed(state.retry):
        params = trial.user_attrs.get("params")
        if isinstance(params, dict):
            return dict(params)
        if trial.params:
            return dict(trial.params)
    return None
