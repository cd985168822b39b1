name: corner
description: "An L-shaped corridor, 26 s: the robot turns left at the corner; a walker comes round it towards the robot, one overtakes the robot and walks on ahead, one waits beyond the corner and walks off ahead of it"
duration_s: 26
floor: {size_m: [22, 22], centre_m: [6, 6]}
robot: {profile: jackal, start_pose: [0, 0, 0], goal_m: [10.0, 12.0],
        route: [[5.0, 0.0, 0.8], [8.9, -0.1, 0.6], [9.8, 0.6, 0.5], [10.0, 2.0, 0.6], [10.0, 6.0, 0.8]]}
obstacles:
  - {type: wall, from_m: [-2, -1.2], to_m: [12.0, -1.2], height_m: 2.4, thickness_m: 0.1}
  - {type: wall, from_m: [12.0, -1.2], to_m: [12.0, 16], height_m: 2.4, thickness_m: 0.1}
  - {type: wall, from_m: [-2, 1.2], to_m: [8.8, 1.2], height_m: 2.4, thickness_m: 0.1}
  - {type: wall, from_m: [8.8, 1.2], to_m: [8.8, 16], height_m: 2.4, thickness_m: 0.1}
  - {type: cylinder, centre_m: [11.6, -0.8], radius_m: 0.25, height_m: 0.9}
  - {type: box, centre_m: [11.75, 3.2], size_m: [0.3, 0.6, 1.1]}
  - {type: table, centre_m: [9.1, 7.0], yaw_rad: 1.5708, top_size_m: [1.2, 0.4], top_height_m: 0.75,
     top_thickness_m: 0.03, leg_radius_m: 0.02, leg_inset_m: [0.05, 0.05]}
  - {type: box, centre_m: [9.1, 10.5], size_m: [0.4, 0.4, 0.5]}
pedestrians:
  - {name: around_corner, waypoints_m: [[10.7, 9.0], [10.7, -0.6], [1.0, -0.6]], speed_mps: 1.0,
     start_when: {robot_within_m: 2.5, of_m: [6.5, 0]}, size_m: [0.5, 0.35, 1.75]}
  - {name: overtaker, waypoints_m: [[-1.5, 0.7], [8.4, 0.7], [9.65, 1.8], [9.65, 25]], speed_mps: 1.4,
     start_when: {robot_within_m: 1.5, of_m: [2.0, 0]}, size_m: [0.5, 0.4, 1.8]}
  - {name: waiter, waypoints_m: [[11.4, 4.5], [11.4, 25]], speed_mps: 0.8,
     start_when: {robot_within_m: 2.2, of_m: [10.0, 2.5]}, size_m: [0.45, 0.35, 1.7]}
