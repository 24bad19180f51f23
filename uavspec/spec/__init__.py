"""The spec language: pydantic models and the YAML loader (line-aware, extends, overrides)."""
