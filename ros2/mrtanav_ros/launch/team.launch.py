"""N namespaced policy nodes, tb3_0 .. tb3_{N-1}: ros2 launch mrtanav_ros team.launch.py policy:=/path/p.onnx n:=2"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def _nodes(context):  # noqa: ANN001, ANN202
    n = int(LaunchConfiguration("n").perform(context))
    args = {k: LaunchConfiguration(k).perform(context) for k in ("policy", "scenario", "timeout")}
    return [Node(package="mrtanav_ros", executable="policy_node", namespace=f"tb3_{i}", name="mrtanav_policy",
                 parameters=[{"policy": args["policy"], "scenario": args["scenario"], "robot": i,
                              "timeout": float(args["timeout"])}]) for i in range(n)]


def generate_launch_description() -> LaunchDescription:
    return LaunchDescription([
        DeclareLaunchArgument("policy", description="the exported graph, FILE.onnx (mrtanav export)"),
        DeclareLaunchArgument("n", default_value="2", description="robots tb3_0 .. tb3_{n-1}"),
        DeclareLaunchArgument("scenario", default_value="paper-test", description="team size, goals, sensor model"),
        DeclareLaunchArgument("timeout", default_value="0.5", description="stale-input stop (s)"),
        OpaqueFunction(function=_nodes),
    ])
