"""The bundled task variants (each one file behind :class:`mrtanav.env.task.Task`)."""

from mrtanav.env.tasks.mrta import MRTATask
from mrtanav.env.tasks.navigation import NavigationRewardConfig, NavigationTask

__all__ = ["MRTATask", "NavigationTask", "NavigationRewardConfig"]
