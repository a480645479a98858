"""The MRTA task on top of the simulator: scenarios, goals, episode rules, observation, reward."""

from mrtanav.env.config import ScenarioConfig, load_scenario, scenario_names
from mrtanav.env.vec_env import MRTAVecEnv, action_values

__all__ = ["MRTAVecEnv", "ScenarioConfig", "action_values", "load_scenario", "scenario_names"]
