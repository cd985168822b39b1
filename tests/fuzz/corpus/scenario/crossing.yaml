name: crossing
description: "A pedestrian crossing at 1.2 m/s in front of a TurtleBot4 at 0.3 m/s, a table beside the path"
duration_s: 20
floor: {size_m: [20, 20], centre_m: [3, 0]}
# The scripted route creeps up to 2.0 m and lets the pedestrian pass 0.15 m ahead of it.
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [6, 0], route: [[1.2, 0, 0.3], [2.0, 0, 0.1]]}
obstacles:
  - {type: table, centre_m: [3.5, 1.1], yaw_rad: 0, top_size_m: [1.2, 0.7], top_height_m: 0.75,
     leg_radius_m: 0.025, leg_inset_m: [0.06, 0.05]}
pedestrians:
  - {name: crosser, waypoints_m: [[2.5, 3.0], [2.5, -3.0]], speed_mps: 1.2, start_time_s: 5.8,
     size_m: [0.5, 0.35, 1.75]}
