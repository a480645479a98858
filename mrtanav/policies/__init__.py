"""Controllers behind one interface: ``act(obs, deterministic) -> PolicyOutput`` with actions
(B, N, 2) class indices, and log-probs, entropy and values for learned controllers."""

from mrtanav.policies.actor_critic import ActorCriticPolicy
from mrtanav.policies.base import Policy, PolicyOutput
from mrtanav.policies.networks import NetworkConfig, PaperActorCritic
from mrtanav.policies.scripted import NearestGoalPolicy, RandomPolicy

__all__ = ["ActorCriticPolicy", "NearestGoalPolicy", "NetworkConfig", "PaperActorCritic", "Policy",
           "PolicyOutput", "RandomPolicy"]
