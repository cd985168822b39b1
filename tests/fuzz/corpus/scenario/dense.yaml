name: dense
description: "A room of tables and chairs: many thin legs around a TurtleBot4's path"
duration_s: 40
floor: {size_m: [20, 12], centre_m: [5, 0]}
robot: {profile: turtlebot4, start_pose: [0, 0, 0], goal_m: [10, 0]}
obstacles:
  - {type: wall, from_m: [-1, 2.6], to_m: [11, 2.6], height_m: 2.0, thickness_m: 0.1}
  - {type: wall, from_m: [-1, -2.6], to_m: [11, -2.6], height_m: 2.0, thickness_m: 0.1}
  - {type: table, centre_m: [2.0, 1.2], yaw_rad: 0.1, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [3.5, -0.9], yaw_rad: -0.2, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [5.5, 0.3], yaw_rad: 1.5708, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [7.2, -1.3], yaw_rad: 0.0, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [8.4, 1.5], yaw_rad: 0.4, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [1.0, -1.6], yaw_rad: 0.0, top_size_m: [1.2, 0.7], top_height_m: 0.75, leg_radius_m: 0.02}
  - {type: table, centre_m: [1.5, 0.0], yaw_rad: 0.3, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [2.9, 0.6], yaw_rad: -0.5, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [4.3, -0.2], yaw_rad: 0.8, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [4.6, 1.4], yaw_rad: 0.1, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [6.4, -0.4], yaw_rad: -0.9, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [6.6, 1.0], yaw_rad: 0.4, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [8.0, 0.2], yaw_rad: 1.2, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [9.1, -0.8], yaw_rad: 0.2, top_size_m: [0.45, 0.45], top_height_m: 0.45, top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
