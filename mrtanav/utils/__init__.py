"""Small shared helpers (config validation, atomic files); no simulation or RL code."""
