"""PPO training (Algorithm 1): rollouts, GAE, the clipped loss, checkpoints, logging."""

from mrtanav.train.config import TrainConfig, load_train_config
from mrtanav.train.run import train
from mrtanav.train.trainer import Trainer

__all__ = ["TrainConfig", "Trainer", "load_train_config", "train"]
