"""Slots, seeds, sampling, selection and intervals, driven with ask/tell (nothing trained)."""

from __future__ import annotations

import math

import numpy as np
import optuna
import pytest
from gymnasium.vector import VectorEnv
from optuna.trial import TrialState

from uavspec.spec.study import Advance, LogUniformParam, Pruner, Sampler, Select
from uavspec.study.final import t_interval, t_quantile_975
from uavspec.study.objective import EpisodeWindow, EvalCallback, objective, select
from uavspec.study.plan import sampler_seed, trial_seed
from uavspec.study.search import make_pruner, make_sampler, suggest
from uavspec.study.slots import (
    all_done,
    history_free_slots,
    next_free_slot,
    retry_params,
    slot_states,
)

optuna.logging.set_verbosity(optuna.logging.WARNING)
SPACE = {"learning_rate": LogUniformParam(low=1e-4, high=1e-2)}


def _study() -> optuna.Study:
    return optuna.create_study(direction="maximize")


def _trial(study: optuna.Study, slot: int, state: TrialState, **attrs: object) -> int:
    trial = study.ask()
    trial.set_user_attr("slot", slot)
    for key, value in attrs.items():
        trial.set_user_attr(key, value)
    if state == TrialState.COMPLETE:
        study.tell(trial, float(attrs.get("objective", 0.0)))  # type: ignore[arg-type]
    elif state != TrialState.RUNNING:
        study.tell(trial, state=state)
    return trial.number


def test_slot_states_count_final_trials_once() -> None:
    study = _study()
    _trial(study, 0, TrialState.COMPLETE)
    _trial(study, 1, TrialState.FAIL, fail_reason="interrupted", params={"learning_rate": 0.001})
    _trial(study, 1, TrialState.FAIL, fail_reason="surplus", surplus=True)
    _trial(study, 2, TrialState.FAIL, fail_reason="diverged: nan")
    _trial(study, 3, TrialState.RUNNING)
    _trial(study, 4, TrialState.FAIL)  # no reason: failed as stale by the heartbeat check
    _trial(study, 0, TrialState.COMPLETE)  # a duplicate: the first one finished the slot
    states = slot_states(study.get_trials(), 6)
    assert [s.done for s in states] == [True, False, True, False, False, False]
    assert [s.finished.number if s.finished else None for s in states] == [
        0,
        None,
        3,
        None,
        None,
        None,
    ]
    assert [len(s.retry) for s in states] == [0, 1, 0, 0, 1, 0]
    assert states[3].owner() == 4
    assert next_free_slot(states) == 1
    assert retry_params(states[1]) == {"learning_rate": 0.001}
    assert not all_done(states)


def test_seeds_depend_on_slot_and_stage_not_on_trial_numbers() -> None:
    seeds = [[trial_seed(7, s, k) for k in range(3)] for s in range(2)]
    assert seeds == [[trial_seed(7, s, k) for k in range(3)] for s in range(2)]
    assert len({x for row in seeds for x in row}) == 6
    assert sampler_seed(7, "ppo", 0, 1) != sampler_seed(7, "reinforce", 0, 1)
    assert all(0 <= x < 2**31 for row in seeds for x in row)


def test_fresh_seeded_samplers_give_the_same_params_for_the_same_history() -> None:
    rule = Sampler(kind="tpe", n_startup_trials=2)

    def view(study: optuna.Study, slot: int, fixed: dict[str, float] | None) -> optuna.Study:
        sampler = make_sampler(rule, 100 + slot, fixed)
        return optuna.load_study(
            study_name=study.study_name, storage=study._storage, sampler=sampler
        )

    def run(interrupt: bool) -> list[float]:
        study = _study()
        values = []
        for slot in range(4):
            fixed = None
            if interrupt and slot == 2:  # a killed attempt: FAIL, ignored by the sampler
                lost = view(study, slot, None).ask()
                suggest(lost, SPACE)
                study.tell(lost, state=TrialState.FAIL)
                fixed = lost.params
            trial = view(study, slot, fixed).ask()
            params = suggest(trial, SPACE)
            values.append(params["learning_rate"])
            study.tell(trial, -abs(math.log10(params["learning_rate"]) + 3))
        return values

    plain = run(False)
    assert plain == run(False)
    assert plain == run(True)
    assert len(set(plain)) == 4


def test_objective_is_the_mean_of_the_last_k() -> None:
    evaluations = [{"step": i, "eval/success_rate": v} for i, v in enumerate([0.1, 0.5, 0.7])]
    evaluations.append({"step": 3, "eval/success_rate": float("nan")})
    assert objective(evaluations, Select(last_k=2)) == pytest.approx(0.6)
    assert objective(evaluations, Select(last_k=5)) == pytest.approx((0.1 + 0.5 + 0.7) / 3)
    assert objective(evaluations, Select(metric="eval/episodic_return")) is None


def test_select_prefers_complete_then_pruned_and_breaks_ties_by_slot() -> None:
    study = _study()
    _trial(study, 0, TrialState.COMPLETE, objective=0.5)
    _trial(study, 1, TrialState.PRUNED, objective=0.9)
    _trial(study, 2, TrialState.COMPLETE, objective=0.5)
    _trial(study, 3, TrialState.COMPLETE, objective=0.2)
    trials = study.get_trials()
    assert select(trials, Select(mode="max")).user_attrs["slot"] == 0  # type: ignore[union-attr]
    assert select(trials, Select(mode="min")).user_attrs["slot"] == 3  # type: ignore[union-attr]
    pruned_only = [t for t in trials if t.state == TrialState.PRUNED]
    assert select(pruned_only, Select()).user_attrs["slot"] == 1  # type: ignore[union-attr]
    assert select([], Select()) is None


def test_t_interval_known_answers() -> None:
    assert t_quantile_975(1) == 12.706
    assert t_quantile_975(60) == pytest.approx(2.0003, abs=1e-3)
    # mean 0.5, s = 0.1, n = 3: 0.5 ± 4.303 * 0.1 / sqrt(3)
    lo, hi = t_interval([0.4, 0.5, 0.6])  # type: ignore[misc]
    assert (lo, hi) == pytest.approx((0.5 - 0.248434, 0.5 + 0.248434), abs=1e-6)
    assert t_interval([0.3]) is None
    assert t_interval([0.0, 1.0]) == (0.0, 1.0)


def test_eval_callback_prunes_below_the_median_and_records_every_evaluation() -> None:
    study = optuna.create_study(
        direction="maximize", pruner=make_pruner(Pruner(n_startup_trials=1))
    )
    good = study.ask()
    for step, value in ((100, 0.8), (200, 0.9)):
        good.report(value, step)
    study.tell(good, 0.9)
    callback = EvalCallback(study.ask(), Select(), prune=True)
    assert callback(100, {"eval/success_rate": 0.1, "charts/episodic_return": 2.0}) is False
    assert callback.pruned_at == 100
    assert callback.evaluations == [
        {"step": 100, "charts/episodic_return": 2.0, "eval/success_rate": 0.1}
    ]
    unpruned = EvalCallback(study.ask(), Select(), prune=False)
    assert unpruned(100, {"eval/success_rate": 0.1}) is True


def test_the_step_0_evaluation_of_a_carried_policy_is_kept_apart() -> None:
    """A poor carried policy (step 0) neither prunes the trial nor enters its objective."""
    study = optuna.create_study(
        direction="maximize", pruner=make_pruner(Pruner(n_startup_trials=1))
    )
    good = study.ask()
    for step, value in ((0, 0.9), (100, 0.8), (200, 0.9)):
        good.report(value, step)
    study.tell(good, 0.9)
    trial = study.ask()
    callback = EvalCallback(trial, Select(last_k=3), prune=True)
    assert callback(0, {"eval/success_rate": 0.0}) is True
    assert callback.carried == {"step": 0, "eval/success_rate": 0.0}
    assert callback.evaluations == [] and callback.pruned_at is None
    assert trial.storage.get_trial(trial._trial_id).intermediate_values == {}
    callback(100, {"eval/success_rate": 0.85})
    callback(200, {"eval/success_rate": 0.95})
    assert objective(callback.evaluations, Select(last_k=3)) == pytest.approx(0.9)


class _Episodes(VectorEnv):  # type: ignore[misc]
    """Ends one episode per step with the given successes."""

    def __init__(self, successes: list[bool]) -> None:
        self.successes = iter(successes)
        self.num_envs = 1
        self.metadata = {}

    def step(self, actions: object) -> tuple[object, ...]:
        success = next(self.successes)
        episode = {"success": np.array([success]), "r": np.array([1.0]), "l": np.array([5])}
        infos = {"episode": episode, "_episode": np.array([True])}
        return None, None, None, None, infos


def test_advance_holds_once_the_window_is_full_and_good_enough() -> None:
    window = EpisodeWindow(_Episodes([True, True, True, False, False]), 3)
    rule = Advance(threshold=0.9, episodes=3)
    held = []
    for _ in range(5):
        window.step(None)
        held.append(window.holds(rule))
    assert held == [False, False, True, False, False]
    callback = EvalCallback(None, Select(), prune=False, advance=rule, windows=[window])
    assert callback(10, {}) is True and callback.advanced_at is None
    window.window.extend([{"success_rate": 1.0}] * 3)
    assert callback(20, {}) is False and callback.advanced_at == 20


def test_slots_that_depend_on_other_trials_wait_for_every_lower_slot() -> None:
    study = _study()
    _trial(study, 0, TrialState.COMPLETE)
    _trial(study, 1, TrialState.RUNNING)
    states = slot_states(study.get_trials(), 4)
    assert next_free_slot(states) == 2  # one process: no slot waits
    assert next_free_slot(states, history_free=3) == 2  # slot 2 is free of history
    assert next_free_slot(states, history_free=2) is None  # slot 2 waits for slot 1
    _trial(study, 1, TrialState.COMPLETE)
    assert next_free_slot(slot_states(study.get_trials(), 4), history_free=2) == 2


def test_history_free_slots_follow_the_start_up_phases() -> None:
    assert history_free_slots("tpe", 10, "median", 5, sampled=True) == 5
    assert history_free_slots("tpe", 3, "median", 5, sampled=True) == 3
    assert history_free_slots("tpe", 3, "none", 5, sampled=False) > 10**6  # nothing sampled
    assert history_free_slots("random", 0, "none", 0, sampled=True) > 10**6


def _evals(success: float, ret: float) -> list[dict[str, float]]:
    return [
        {"step": s, "eval/success_rate": success, "charts/episodic_return": ret + s} for s in (1, 2)
    ]


def test_tie_breakers_decide_between_trials_whose_metric_ties() -> None:
    """The trees-stage case: both trials 0 % success, slot 1 has the better return."""
    from uavspec.spec.study import TieBreaker
    from uavspec.study.objective import SLOT_ORDER, selection

    study = _study()
    _trial(study, 0, TrialState.COMPLETE, objective=0.0, evaluations=_evals(0.0, -100.0))
    _trial(study, 1, TrialState.COMPLETE, objective=0.0, evaluations=_evals(0.0, -35.0))
    trials = study.get_trials()
    plain = selection(trials, Select(last_k=2))
    assert plain is not None and plain.trial.user_attrs["slot"] == 0
    assert plain.decided_by == SLOT_ORDER
    breaker = TieBreaker(metric="charts/episodic_return", mode="max")
    rule = Select(last_k=2, tie_breakers=[breaker])
    chosen = selection(trials, rule)
    assert chosen is not None and chosen.trial.user_attrs["slot"] == 1
    assert chosen.decided_by == "charts/episodic_return"
    lowest = selection(
        trials, Select(last_k=2, tie_breakers=[TieBreaker(metric=breaker.metric, mode="min")])
    )
    assert lowest is not None and lowest.trial.user_attrs["slot"] == 0
    assert lowest.decided_by == "charts/episodic_return"


def test_a_metric_that_differs_decides_before_any_tie_breaker() -> None:
    from uavspec.spec.study import TieBreaker
    from uavspec.study.objective import selection

    study = _study()
    _trial(study, 0, TrialState.COMPLETE, objective=0.1, evaluations=_evals(0.1, -100.0))
    _trial(study, 1, TrialState.COMPLETE, objective=0.0, evaluations=_evals(0.0, 50.0))
    _trial(study, 2, TrialState.COMPLETE, objective=0.1, evaluations=[{"step": 1}])
    rule = Select(tie_breakers=[TieBreaker(metric="charts/episodic_return")])
    chosen = selection(study.get_trials(), rule)
    # slots 0 and 2 tie on the metric; slot 2 never reported the tie-breaker: it ranks last
    assert chosen is not None and chosen.trial.user_attrs["slot"] == 0
    assert chosen.decided_by == "charts/episodic_return"
    study = _study()
    _trial(study, 0, TrialState.COMPLETE, objective=0.1, evaluations=_evals(0.1, -100.0))
    _trial(study, 1, TrialState.COMPLETE, objective=0.3, evaluations=_evals(0.3, -200.0))
    chosen = selection(study.get_trials(), rule)
    assert chosen is not None and chosen.trial.user_attrs["slot"] == 1
    assert chosen.decided_by == "eval/success_rate"


def test_a_pinned_slot_is_selected_whatever_the_metrics() -> None:
    from uavspec.study.objective import PINNED, selection

    study = _study()
    _trial(study, 0, TrialState.COMPLETE, objective=0.9)
    _trial(study, 1, TrialState.COMPLETE, objective=0.1)
    _trial(study, 2, TrialState.FAIL)
    trials = study.get_trials()
    chosen = selection(trials, Select(slot=1))
    assert chosen is not None and chosen.trial.user_attrs["slot"] == 1
    assert chosen.decided_by == PINNED
    # a pinned slot that did not finish (failed, or dropped by --quick): the metric decides
    fallback = selection(trials, Select(slot=2))
    assert fallback is not None and fallback.trial.user_attrs["slot"] == 0
    assert fallback.decided_by == "eval/success_rate"
