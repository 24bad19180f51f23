"""The report's figures as PNG files, drawn on Agg canvases (no pyplot, no global state).

- :func:`plot_learning_curves`: per stage, reward and episode length vs env step, one line per
  trial and the selected trial highlighted (the quadrotor paper's Figures 5-7), and the
  success rate at each evaluation with the selection window and the carried step-0 point;
- :func:`plot_trajectories`: evaluation episodes from above (x-y) and from the side (x-z) with
  the obstacles and the targets;
- :func:`plot_outcomes`: episodes by outcome, one bar per algorithm;
- :func:`plot_game_curves`: per stage and game algorithm, the win rate of every team while
  training and at the evaluations, and each role's return.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon, Rectangle

from uavspec.report.results import Results, stage_of, trial_curves

CURVES: tuple[tuple[str, str], ...] = (
    ("charts/episodic_return", "episodic return"),
    ("charts/episode_length", "episode length (steps)"),
)
OUTCOME_COLOURS = {
    "success": "tab:green",
    "crash_ground": "tab:brown",
    "crash_obstacle": "tab:red",
    "out_of_bounds": "tab:purple",
    "timeout": "tab:gray",
}
DPI = 100


def _save(figure: Figure, out: Path) -> Path:
    out.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(figure)
    figure.savefig(out, dpi=DPI, format="png")
    return out


def _empty(ax: Axes, text: str) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="gray")


SUCCESS_TITLE = "success rate at evaluations"


def evaluation_points(trial: Mapping[str, Any]) -> list[tuple[int, float]]:
    """(step, success rate) of a trial's periodic evaluations (``evaluations`` in
    results.json: the deterministic evaluation episodes, or the recent training episodes where
    the stage has none), in order; evaluations without a success rate are left out."""
    points = []
    for evaluation in trial.get("evaluations") or []:
        rate = evaluation.get("success_rate")
        if isinstance(rate, int | float) and not isinstance(rate, bool):
            points.append((int(evaluation["step"]), float(rate)))
    return points


def carried_point(trial: Mapping[str, Any]) -> tuple[int, float] | None:
    """(0, success rate) of the carried policy before the stage trained, if recorded."""
    carried = trial.get("carried_evaluation") or {}
    rate = carried.get("success_rate")
    return None if rate is None else (int(carried.get("step", 0)), float(rate))


def _success_axis(ax: Axes, trial: Mapping[str, Any], last_k: int, chosen: bool) -> None:
    """One trial's success rate at its evaluations (points joined), its last ``last_k``
    points (the selection window) filled, the carried step-0 point hollow; the selected
    trial's window is shaded."""
    points = evaluation_points(trial)
    if not points:
        return
    steps, rates = zip(*points, strict=True)
    (line,) = ax.plot(
        steps,
        rates,
        marker="o",
        mfc="none",
        lw=2.4 if chosen else 1.0,
        alpha=1.0 if chosen else 0.55,
        zorder=3 if chosen else 2,
        label=f"slot {trial['slot']}{' (selected)' if chosen else ''}",
    )
    window = points[-last_k:]
    name = f"last {last_k} (selection window)" if chosen else None
    ax.plot(*zip(*window, strict=True), "o", color=line.get_color(), zorder=4, label=name)
    carried = carried_point(trial)
    if carried is not None:
        ax.plot([carried[0], steps[0]], [carried[1], rates[0]], ":", color=line.get_color())
        name = "carried (step 0)" if chosen else None
        ax.plot(*carried, "s", mfc="none", color=line.get_color(), ms=8, zorder=4, label=name)
    if chosen:
        low, high = window[0][0], window[-1][0]
        pad = 0.02 * max(steps[-1], 1)
        ax.axvspan(low - pad, high + pad, color="gold", alpha=0.25, zorder=1)


def _success_title(stage: Mapping[str, Any]) -> str:
    rule = stage.get("select") or {}
    return f"{SUCCESS_TITLE} (window: last {int(rule.get('last_k', 1))})"


def _select_note(ax: Axes, stage: Mapping[str, Any]) -> None:
    """Name the select metric on the axis when it is not a success rate."""
    metric = str((stage.get("select") or {}).get("metric", ""))
    if metric and not metric.endswith("/success_rate"):
        style: dict[str, Any] = {"fontsize": "small", "color": "dimgray"}
        ax.text(0.99, 0.02, f"selected on {metric}", ha="right", transform=ax.transAxes, **style)


WIN_RATE = "charts/win_rate/"
EVAL_WIN_RATE = "eval/win_rate/"
ROLE_RETURN = "/charts/episodic_return"


def plays_games(run_dir: Path, results: Results, label: str, stage_name: str) -> bool:
    """Whether ``label``'s trials of the stage logged game metrics (team win rates)."""
    stage = stage_of(results["algorithms"][label], stage_name) or {}
    return any(
        any(k.startswith(WIN_RATE) for k in trial_curves(run_dir, t))
        for t in stage.get("trials", [])
    )


def game_curves_figure(run_dir: Path, results: Results, stage_name: str) -> Figure:
    """One row per game algorithm, its selected trial: every team's win rate over the last
    100 training games, each role's training return, and every team's win rate (and the
    ties) at the evaluations, against the game steps."""
    labels = [
        a
        for a, r in results["algorithms"].items()
        if stage_of(r, stage_name) and plays_games(run_dir, results, a, stage_name)
    ]
    figure = Figure(figsize=(15, 3.2 * max(len(labels), 1)), layout="constrained")
    axes = figure.subplots(max(len(labels), 1), 3, squeeze=False)
    figure.suptitle(f"Games, stage {stage_name} (selected trial)")
    for row, label in enumerate(labels):
        stage = stage_of(results["algorithms"][label], stage_name) or {}
        trials = {t["slot"]: t for t in stage.get("trials", [])}
        trial = trials.get(stage.get("selected_slot")) or next(iter(trials.values()))
        curves = trial_curves(run_dir, trial)
        panels = (
            ("training win rate (last 100 games)", lambda k: k.startswith(WIN_RATE), WIN_RATE, "-"),
            ("training return per role", lambda k: k.endswith(ROLE_RETURN), "", "-"),
            ("win rate at evaluations", lambda k: k.startswith(EVAL_WIN_RATE)
             or k == "eval/tie_rate", EVAL_WIN_RATE, "o-"),
        )  # fmt: skip
        for col, (title, wanted, prefix, style) in enumerate(panels):
            ax = axes[row][col]
            shown = {_curve_name(k, prefix): k for k in curves if wanted(k)}
            for name in sorted(shown, key=lambda n: (n == "ties", n)):  # same colours per row
                steps, values = zip(*curves[shown[name]], strict=True)
                ax.plot(steps, values, style, mfc="none", label=name)
            ax.set_title(f"{label}: {title}", fontsize="medium")
            ax.set_xlabel("game step")
            ax.grid(alpha=0.3)
            if col != 1:
                ax.set_ylim(-0.05, 1.05)
            if ax.lines:
                ax.legend(fontsize="small")
            else:
                _empty(ax, "no curve recorded")
    if not labels:
        _empty(axes[0][0], "no game was played in this stage")
    return figure


def _curve_name(metric: str, prefix: str) -> str:
    """A team or role name of a game curve (``ties`` for the tie rate)."""
    if metric.endswith("tie_rate"):
        return "ties"
    return metric.removeprefix(prefix).removesuffix(ROLE_RETURN)


def plot_game_curves(run_dir: Path, results: Results, stage_name: str, out: Path) -> Path:
    """:func:`game_curves_figure` as a PNG at ``out``."""
    return _save(game_curves_figure(run_dir, results, stage_name), out)


def learning_curves_figure(run_dir: Path, results: Results, stage_name: str) -> Figure:
    """One row per algorithm: the :data:`CURVES` of every trial (the selected one bold),
    then its success rate at each evaluation with the selection window (the last
    ``select.last_k`` evaluations: filled points, shaded for the selected trial) and the
    carried policy's step-0 evaluation (a hollow square) where there is one. Game
    algorithms have their own figure (:func:`game_curves_figure`)."""
    labels = [
        a
        for a, r in results["algorithms"].items()
        if stage_of(r, stage_name) and not plays_games(run_dir, results, a, stage_name)
    ]
    columns = len(CURVES) + 1
    figure = Figure(figsize=(15, 3.2 * max(len(labels), 1)), layout="constrained")
    axes = figure.subplots(max(len(labels), 1), columns, squeeze=False)
    figure.suptitle(f"Learning curves, stage {stage_name}")
    for row, label in enumerate(labels):
        stage = stage_of(results["algorithms"][label], stage_name) or {}
        selected = stage.get("selected_slot")
        last_k = int((stage.get("select") or {}).get("last_k", 1))
        for trial in sorted(stage.get("trials", []), key=lambda t: t["slot"]):
            curves = trial_curves(run_dir, trial)
            chosen = trial["slot"] == selected
            for col, (metric, _) in enumerate(CURVES):
                points = curves.get(metric, [])
                if not points:
                    continue
                steps, values = zip(*points, strict=True)
                axes[row][col].plot(
                    steps,
                    values,
                    lw=2.4 if chosen else 1.0,
                    alpha=1.0 if chosen else 0.55,
                    zorder=3 if chosen else 2,
                    label=f"slot {trial['slot']}{' (selected)' if chosen else ''}",
                )
            _success_axis(axes[row][-1], trial, last_k, chosen)
        titles = [name for _, name in CURVES] + [_success_title(stage)]
        for col, name in enumerate(titles):
            ax = axes[row][col]
            ax.set_title(f"{label}: {name}", fontsize="medium")
            ax.set_xlabel("env step")
            ax.grid(alpha=0.3)
            if ax.lines:
                ax.legend(fontsize="small")
            else:
                _empty(ax, "no curve recorded")
        axes[row][-1].set(ylabel="success rate", ylim=(-0.05, 1.05))
        _select_note(axes[row][-1], stage)
    if not labels:
        _empty(axes[0][0], "no algorithm ran this stage")
    return figure


def plot_learning_curves(run_dir: Path, results: Results, stage_name: str, out: Path) -> Path:
    """:func:`learning_curves_figure` as a PNG at ``out``."""
    return _save(learning_curves_figure(run_dir, results, stage_name), out)


def _draw_obstacles(top: Axes, side: Axes, obstacles: Mapping[str, Sequence[Any]]) -> None:
    """Cylinders ``[x, y, r, h]``, boxes ``[cx, cy, cz, hx, hy, hz, cos yaw, sin yaw]`` (half
    sizes; the last two may be missing: axis-aligned), spheres ``[x, y, z, r]``, in metres."""
    style: dict[str, Any] = {"facecolor": "tab:olive", "edgecolor": "darkolivegreen", "alpha": 0.45}
    for x, y, r, h in obstacles.get("cylinders", []):
        top.add_patch(Circle((x, y), r, **style))
        side.add_patch(Rectangle((x - r, 0.0), 2 * r, h, **style))
    for cx, cy, cz, hx, hy, hz, *turn in obstacles.get("boxes", []):
        c, s = turn if turn else (1.0, 0.0)  # cos and sin of the yaw
        box = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
        corners = [(cx + c * u - s * v, cy + s * u + c * v) for u, v in box]
        top.add_patch(Polygon(corners, closed=True, **style))
        half = abs(c) * hx + abs(s) * hy
        side.add_patch(Rectangle((cx - half, cz - hz), 2 * half, 2 * hz, **style))
    for x, y, z, r in obstacles.get("spheres", []):
        top.add_patch(Circle((x, y), r, **style))
        side.add_patch(Circle((x, z), r, **style))


def plot_trajectories(evaluation: Mapping[str, Any], label: str, out: Path) -> Path:
    """Top-down and side views of the recorded evaluation episodes, coloured by outcome."""
    figure = Figure(figsize=(11, 4.8), layout="constrained")
    top, side = figure.subplots(1, 2)
    figure.suptitle(f"Evaluation trajectories: {label} ({evaluation.get('scenario', '?')})")
    _draw_obstacles(top, side, evaluation.get("obstacles") or {})
    seen: set[str] = set()
    for episode in evaluation.get("trajectories") or []:
        positions = episode.get("positions") or []
        if not positions:
            continue
        outcome = str(episode.get("outcome", "?"))
        colour = OUTCOME_COLOURS.get(outcome, "black")
        name = None if outcome in seen else outcome
        seen.add(outcome)
        xs, ys, zs = zip(*positions, strict=True)
        top.plot(xs, ys, color=colour, lw=1.4, label=name)
        side.plot(xs, zs, color=colour, lw=1.4)
        top.plot(xs[0], ys[0], "o", color=colour, ms=4)
        side.plot(xs[0], zs[0], "o", color=colour, ms=4)
        tx, ty, tz = episode.get("target", (xs[-1], ys[-1], zs[-1]))
        top.plot(tx, ty, "*", color="gold", mec="black", ms=12, zorder=4)
        side.plot(tx, tz, "*", color="gold", mec="black", ms=12, zorder=4)
    top.set(title="top view (obstacles of episode 0)", xlabel="x (m)", ylabel="y (m)")
    side.set(title="side view", xlabel="x (m)", ylabel="z (m)")
    top.set_aspect("equal", adjustable="datalim")
    for ax in (top, side):
        ax.grid(alpha=0.3)
    if seen:
        top.legend(fontsize="small")
    else:
        _empty(top, "no trajectory recorded")
    return _save(figure, out)


def plot_outcomes(results: Results, out: Path) -> Path:
    """Grouped bars: episodes per outcome (x) for each algorithm (one colour each)."""
    evaluated = {
        a: r["evaluation"] for a, r in results["algorithms"].items() if r.get("evaluation")
    }
    names = list(OUTCOME_COLOURS)
    for evaluation in evaluated.values():
        names += [k for k in evaluation.get("outcomes", {}) if k not in names]
    figure = Figure(figsize=(8, 4), layout="constrained")
    ax = figure.subplots()
    width = 0.8 / max(len(evaluated), 1)
    for i, (label, evaluation) in enumerate(evaluated.items()):
        counts = [evaluation.get("outcomes", {}).get(n, 0) for n in names]
        xs = [j + (i - (len(evaluated) - 1) / 2) * width for j in range(len(names))]
        bars = ax.bar(xs, counts, width, label=label)
        ax.bar_label(bars, fontsize="small")
    ax.set_xticks(range(len(names)), names)
    ax.set(title="Evaluation episodes by outcome", ylabel="episodes")
    if evaluated:
        ax.legend()
    else:
        _empty(ax, "no evaluation recorded")
    return _save(figure, out)
