"""One robot's policy node: thin rclpy wiring around ``mrtanav.deploy.controller.RobotController``.

Parameters: ``policy`` (FILE.onnx from ``mrtanav export``), ``scenario`` (team size, goals, sensor
model), ``robot`` (index i; the node runs in namespace ``tb3_<i>``), ``timeout`` (s), ``shield``
(bool, default false: the action shield of docs/deploy.md, MRTA graphs only). Subscribes
``scan`` (sensor_msgs/LaserScan) and ``odom`` (nav_msgs/Odometry) in its namespace, every other
robot's ``/tb3_<j>/odom``, and ``/goals`` (geometry_msgs/PoseArray); publishes ``cmd_vel``
(geometry_msgs/Twist) at 1 / dt (5 Hz) and ``claimed_goal`` (std_msgs/Int32). Stale or missing
inputs stop the robot with a warning. Not run against a live ROS 2 graph here (docs/deploy.md).
"""

from __future__ import annotations

from mrtanav.deploy.observation import yaw_of_quaternion

try:  # the node needs ROS 2; the package still imports (and lints) without it
    import rclpy
    from geometry_msgs.msg import PoseArray, Twist
    from nav_msgs.msg import Odometry
    from rclpy.node import Node
    from sensor_msgs.msg import LaserScan
    from std_msgs.msg import Int32
except ImportError:  # pragma: no cover - exercised where ROS 2 is installed
    rclpy = None
    Node = object


class PolicyNode(Node):
    def __init__(self) -> None:
        super().__init__("mrtanav_policy")
        from mrtanav.deploy.controller import RobotController, onnx_actor
        from mrtanav.deploy.observation import Scan
        from mrtanav.env.config import load_scenario

        policy = self.declare_parameter("policy", "").value
        self.scen = load_scenario(self.declare_parameter("scenario", "paper-test").value)
        self.robot = int(self.declare_parameter("robot", 0).value)
        timeout = float(self.declare_parameter("timeout", 0.5).value)
        shield = bool(self.declare_parameter("shield", False).value)
        self.ctrl = RobotController(self.scen, self.robot, onnx_actor(policy, self.scen), timeout, shield)
        self._scan_type = Scan
        self.create_subscription(LaserScan, "scan", self._on_scan, 10)
        for j in range(self.scen.n_robots):
            self.create_subscription(Odometry, f"/tb3_{j}/odom", lambda m, j=j: self._on_odom(j, m), 10)
        self.create_subscription(PoseArray, "/goals", self._on_goals, 10)
        self.cmd = self.create_publisher(Twist, "cmd_vel", 10)
        self.claim = self.create_publisher(Int32, "claimed_goal", 10)
        self.create_timer(self.scen.task.dt, self._tick)

    def _now(self) -> float:
        return self.get_clock().now().nanoseconds / 1e9

    def _on_scan(self, m) -> None:  # noqa: ANN001
        self.ctrl.on_scan(self._scan_type(m.ranges, m.angle_min, m.angle_increment, m.range_min, m.range_max),
                          self._now())

    def _on_odom(self, j: int, m) -> None:  # noqa: ANN001
        p = m.pose.pose
        self.ctrl.on_pose(j, (p.position.x, p.position.y, yaw_of_quaternion(p.orientation)), self._now())

    def _on_goals(self, m) -> None:  # noqa: ANN001
        self.ctrl.on_goals([[p.position.x, p.position.y] for p in m.poses], self._now())

    def _tick(self) -> None:
        c = self.ctrl.tick(self._now())
        if c.stale:
            self.get_logger().warn(f"stopped: stale or missing {', '.join(c.stale)}")
        t = Twist()
        t.linear.x, t.angular.z = c.v, c.w
        self.cmd.publish(t)
        if c.claimed is not None:
            self.claim.publish(Int32(data=c.claimed))


def main() -> None:
    if rclpy is None:
        raise SystemExit("mrtanav_ros needs ROS 2 (rclpy); see docs/deploy.md")
    rclpy.init()
    node = PolicyNode()
    try:
        rclpy.spin(node)
    finally:
        node.destroy_node()
        rclpy.shutdown()
