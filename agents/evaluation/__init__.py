"""The evaluation pipeline's steps that are shared by ``agents.evaluate``, ``agents.benchmark`` and
training's final evaluation: :mod:`.stats` (interquartile means, bootstrap intervals, normalised
scores, probabilities of improvement, tiers)."""
