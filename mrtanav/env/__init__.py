"""Tasks on top of the simulator: scenarios, goals, episode rules, the task seam, the batched driver."""

from mrtanav.env.config import ScenarioConfig, load_scenario, scenario_names
from mrtanav.env.task import StackSpec, StepRules, Task, TaskSpec, register_task
from mrtanav.env.tasks.mrta import action_values
from mrtanav.env.tasks.navigation import NavigationVecEnv
from mrtanav.env.vec_env import BatchedEnv, MRTAVecEnv, make_env

__all__ = ["BatchedEnv", "MRTAVecEnv", "NavigationVecEnv", "ScenarioConfig", "StackSpec", "StepRules", "Task",
           "TaskSpec", "action_values", "load_scenario", "make_env", "register_task", "scenario_names"]
