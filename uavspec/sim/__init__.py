"""Pure batched physics and geometry. Nothing here imports gymnasium or torch."""
