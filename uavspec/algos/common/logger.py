"""Run logging: TensorBoard events plus two JSON-lines files beside them.

``metrics.jsonl`` holds learning metrics only (identical for identical seeds);
``perf.jsonl`` holds the ``perf/*`` timing and resource metrics (they vary run to run).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from torch.utils.tensorboard import SummaryWriter
from torch.utils.tensorboard.summary import hparams

METRICS_FILE = "metrics.jsonl"
PERF_FILE = "perf.jsonl"


def _json_float(value: float) -> float | str:
    """JSON has no NaN/inf: write them as strings."""
    return value if math.isfinite(value) else str(value)


def flatten_hparams(config: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested config -> flat ``{"actor.hidden": "[64, 64]", ...}`` of TensorBoard types."""
    flat: dict[str, Any] = {}
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            flat.update(flatten_hparams(value, f"{name}."))
        elif value is None or isinstance(value, list | tuple):
            flat[name] = str(value)
        else:
            flat[name] = value
    return flat


class RunLogger:
    """Writes every metric to TensorBoard and to the matching JSON-lines file."""

    def __init__(self, logdir: Path, hparam_dict: dict[str, Any]) -> None:
        logdir.mkdir(parents=True, exist_ok=True)
        self.logdir = logdir
        self.metrics_path = logdir / METRICS_FILE
        self.perf_path = logdir / PERF_FILE
        self.writer = SummaryWriter(log_dir=str(logdir))
        self.hparams = flatten_hparams(hparam_dict)
        self._metrics = self.metrics_path.open("w", encoding="utf-8")
        self._perf = self.perf_path.open("w", encoding="utf-8")

    def log(self, step: int, metrics: dict[str, float]) -> None:
        """Log ``metrics`` at env step ``step``; ``perf/*`` go to perf.jsonl, others to
        metrics.jsonl (keys sorted, so equal runs give equal bytes)."""
        learning = {k: v for k, v in metrics.items() if not k.startswith("perf/")}
        perf = {k: v for k, v in metrics.items() if k.startswith("perf/")}
        for name, value in metrics.items():
            self.writer.add_scalar(name, value, step)
        for stream, values in ((self._metrics, learning), (self._perf, perf)):
            if values:
                line = {"step": step, **{k: _json_float(float(v)) for k, v in values.items()}}
                stream.write(json.dumps(line, sort_keys=True) + "\n")
                stream.flush()

    def close(self, final_metrics: dict[str, float]) -> None:
        """Record the hyperparameters with the final metrics (TensorBoard's HPARAMS view)."""
        finals = {f"final/{k}": v for k, v in final_metrics.items() if math.isfinite(v)}
        exp, ssi, sei = hparams(self.hparams, finals)
        file_writer = self.writer._get_file_writer()
        for summary in (exp, ssi, sei):
            file_writer.add_summary(summary)
        for name, value in finals.items():
            self.writer.add_scalar(name, value)
        self.close_files()

    def close_files(self) -> None:
        """Close the event and JSON-lines files (idempotent; no hparams)."""
        self.writer.close()
        self._metrics.close()
        self._perf.close()
