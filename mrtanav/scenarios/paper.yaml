# The paper's stage-1 experiment (Elfakharany & Ismail 2021, Sec. 5.1): ROBOTIS turtlebot3_square,
# 4 m x 4 m outside, 0.15 m walls (free interior [-1.85, 1.85]^2), no obstacles, 2 Waffle Pi robots
# with the authors' fixed starts, goals from the 33 training index pairs, E_g = 50.
name: paper
description: "Paper stage 1 (training): 2 robots, 4 m x 4 m fenced arena, 33 goal pairs, E_g 50"
n_robots: 2
geometry:
  arena: {xmin: -1.85, xmax: 1.85, ymin: -1.85, ymax: 1.85, wall_thickness: 0.15}
starts:
  mode: fixed
  # env_handler.py start list indices 13 and 37; yaw from the spawn quaternion z = 1000 / 1, w = 1
  # (Gazebo normalises it: yaw = 2 atan2(z, 1)), docs/authors-code.md 1.4
  poses: [[1.529, 0.873, 3.139593], [-1.392, -0.736, 1.570796]]
goals:
  mode: table
  # goals_handler.py stage-1 arrays reshaped to 2 x 18 (docs/authors-code.md 2.1), exact values
  candidates:
    - [[1.481, 0.2898], [0.98, 0.2764], [0.3566, 0.279], [0.9715, 0.97], [0.3338, 0.9646], [0.3365, 1.561], [0.92, 1.4925], [1.5395, 1.4978], [0, -1], [-1.5119, 1.5723], [-0.9243, 1.5543], [-0.318, 1.5457], [-0.8987, 0.9813], [-0.3421, 0.957], [-0.318, 0.3379], [-0.9547, 0.3921], [-1.559, 0.4572], [1, 0]]
    - [[-1.5595, -0.3251], [-0.8939, -0.337], [-0.302, -0.338], [-0.8966, -0.9418], [-0.3062, -0.9783], [-0.3104, -1.523], [-0.9319, -1.5295], [-1.5119, -1.4508], [0, 1], [1.5547, -1.5328], [0.996, -1.5458], [0.3214, -1.5523], [1.025, -1.0102], [0.3469, -0.9859], [0.3745, -0.3901], [0.958, -0.3684], [1.5871, -0.3797], [-1, 0]]
  # the 33 training index pairs (goals_handler.py, test=False)
  combos: [[1, 3], [1, 6], [1, 10], [2, 0], [2, 1], [2, 3], [2, 15], [2, 16], [3, 3], [3, 4], [3, 8], [3, 11], [3, 15], [4, 1], [4, 3], [4, 10], [4, 11], [4, 12], [5, 2], [5, 4], [5, 10], [6, 2], [6, 3], [7, 5], [7, 7], [7, 13], [9, 17], [10, 6], [13, 7], [15, 17], [17, 9], [17, 11], [17, 17]]
  E_g: 50
