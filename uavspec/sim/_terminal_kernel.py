"""Compiled end-of-step algebra of a game (numba), one env at a time: from each agent's own
end, who was alive and the first outcome that fired, who is terminated, truncated and still
in play, the game's outcome code and its winner. The numpy reference is
:func:`uavspec.sim.world._decided_numpy`; both give the same booleans and codes."""

from __future__ import annotations

import numpy as np

from uavspec.sim._jit import njit


@njit()
def decide(
    own_end: np.ndarray,
    alive: np.ndarray,
    code: np.ndarray,
    timeout: np.ndarray,
    terminates: np.ndarray,
    winner_of: np.ndarray,
    team: np.ndarray,
    team_winner: np.ndarray,
    tie: int,
    eliminate: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(terminated, truncated, left, outcome, winner)`` of N games of M agents.

    ``own_end`` / ``alive`` (N, M) bool: the agent's own events ended its episode / it was
    alive during the step; ``code`` (N,) int64: 1 + the first of the K outcomes that fired (0:
    none); ``timeout`` (N,) bool: the episode limit. ``terminates`` (K + 2,) bool per code
    (0: none, K + 1: eliminated); ``winner_of`` (K + 4,) int64 the winner index of each
    outcome code; ``team`` (M,) int64 each agent's team index (0..T-1) and ``team_winner``
    (T,) its winner index; ``tie`` the winner index of a tie; ``eliminate``: a team with no
    agent in play ends the game (code K + 1). Returns ``terminated``, ``truncated`` and
    ``left`` (N, M) bool, ``outcome`` (N,) int64 (K + 2: all ended, K + 3: timeout) and
    ``winner`` (N,) int64 indices."""
    n, m = alive.shape
    k = terminates.shape[0] - 2
    teams = team_winner.shape[0]
    terminated = np.zeros((n, m), dtype=np.bool_)
    truncated = np.zeros((n, m), dtype=np.bool_)
    left = np.zeros((n, m), dtype=np.bool_)
    outcome = np.zeros(n, dtype=np.int64)
    winner = np.zeros(n, dtype=np.int64)
    in_play = np.zeros(teams, dtype=np.bool_)
    for i in range(n):
        anyone_alive = False
        anyone_in_play = False
        for t in range(teams):
            in_play[t] = False
        for j in range(m):
            if alive[i, j]:
                anyone_alive = True
                if not own_end[i, j]:
                    anyone_in_play = True
                    in_play[team[j]] = True
        c = code[i]
        last = 0
        if eliminate:
            count = 0
            only = 0
            for t in range(teams):
                if in_play[t]:
                    count += 1
                    only = t
            if count >= 1 and count < teams:
                last = tie if count > 1 else team_winner[only]
                if c == 0:
                    c = k + 1
        ends = terminates[c]
        cut = timeout[i] or (c > 0 and not ends)
        for j in range(m):
            if alive[i, j]:
                if own_end[i, j] or ends:
                    terminated[i, j] = True
                elif cut:
                    truncated[i, j] = True
                else:
                    left[i, j] = True
        o = 0
        if not anyone_alive:
            o = 0  # a game already over stays as it was
        elif c > 0:
            o = c
        elif not anyone_in_play:
            o = k + 2
        elif timeout[i]:
            o = k + 3
        outcome[i] = o
        winner[i] = last if eliminate and o == k + 1 else winner_of[o]
    return terminated, truncated, left, outcome, winner


@njit()
def event_codes(
    success: np.ndarray,
    crash_ground: np.ndarray,
    crash_obstacle: np.ndarray,
    out_of_bounds: np.ndarray,
    timeout: np.ndarray,
    ended: np.ndarray,
    collided: np.ndarray,
    crash_agent: int,
) -> np.ndarray:
    """(N,) int64 each agent's own ``event`` code: where its episode ``ended``, the first of
    its events that holds (1 success, 2 crash_ground, 3 crash_obstacle, 4 out_of_bounds, 5
    timeout; :data:`~uavspec.sim.types.OUTCOMES`), else 0; then ``crash_agent`` where it
    ``collided`` and no event holds. Each argument is (N,) bool."""
    n = ended.shape[0]
    out = np.zeros(n, dtype=np.int64)
    for i in range(n):
        c = 0
        if ended[i]:
            if success[i]:
                c = 1
            elif crash_ground[i]:
                c = 2
            elif crash_obstacle[i]:
                c = 3
            elif out_of_bounds[i]:
                c = 4
            elif timeout[i]:
                c = 5
        if c == 0 and collided[i]:
            c = crash_agent
        out[i] = c
    return out
