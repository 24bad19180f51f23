"""Machinery shared by the trainers. This package's ``__init__`` and ``config``/``schedules``
modules are torch-free; the others (nets, losses, buffers, logger, ...) import torch."""
