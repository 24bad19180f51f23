"""Compile a spec into gymnasium (and later PettingZoo) environments; thin adapters."""
