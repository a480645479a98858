"""From a trained policy to robots: ONNX export (and, to come, the ROS 2 observation builder).

Uses ``mrtanav.env`` and ``mrtanav.policies`` only; nothing here imports ROS.
"""
