"""ROS 2 wiring of mrtanav's deployment core (all logic lives in ``mrtanav.deploy``)."""
