"""Controllers behind one interface: ``act(obs) -> actions (B, N, 2)`` class indices."""

from mrtanav.policies.scripted import NearestGoalPolicy, RandomPolicy

__all__ = ["NearestGoalPolicy", "RandomPolicy"]
