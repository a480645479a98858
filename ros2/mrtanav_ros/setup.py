from setuptools import setup

setup(
    name="mrtanav_ros",
    version="0.1.0",
    packages=["mrtanav_ros"],
    data_files=[("share/ament_index/resource_index/packages", ["resource/mrtanav_ros"]),
                ("share/mrtanav_ros", ["package.xml"]), ("share/mrtanav_ros/launch", ["launch/team.launch.py"])],
    install_requires=["setuptools", "mrtanav[deploy]"],
    entry_points={"console_scripts": ["policy_node = mrtanav_ros.node:main"]},
)
