name: blackboard
description: "The paper's hollow obstacle: a blackboard on two legs across the path of a TurtleBot4"
duration_s: 20
floor: {size_m: [20, 20], centre_m: [3, 0]}
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [5, 0]}
obstacles:
  - {type: blackboard, centre_m: [2.5, 0], yaw_rad: 1.5708, board_width_m: 1.6,
     board_height_m: 1.0, board_thickness_m: 0.05, bottom_height_m: 0.6, leg_radius_m: 0.03}
  - {type: wall, from_m: [-1, 2.5], to_m: [7, 2.5], height_m: 1.5, thickness_m: 0.1}
