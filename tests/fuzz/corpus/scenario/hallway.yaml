name: hallway
description: "A 3.2 m hallway between two long walls: a small box, a cylinder, a table, a blackboard, and three pedestrians (head-on, diagonal, standing then walking)"
duration_s: 20
floor: {size_m: [30, 12], centre_m: [8, 0]}
robot: {profile: jackal, start_pose: [0, 0, 0], goal_m: [18, 0],
        route: [[2.0, -0.6, 0.8], [6.0, -0.7, 0.8], [9.0, 0.5, 0.8], [13.0, 0.6, 0.8], [18.0, 0.0, 0.8]]}
obstacles:
  - {type: wall, from_m: [-2, 1.6], to_m: [22, 1.6], height_m: 2.5, thickness_m: 0.1}
  - {type: wall, from_m: [-2, -1.6], to_m: [22, -1.6], height_m: 2.5, thickness_m: 0.1}
  - {type: box, centre_m: [3.0, 0.6], size_m: [0.3, 0.3, 0.3]}
  - {type: cylinder, centre_m: [5.5, 0.5], radius_m: 0.25, height_m: 0.9}
  - {type: table, centre_m: [8.0, -1.0], yaw_rad: 0, top_size_m: [1.2, 0.6], top_height_m: 0.75,
     leg_radius_m: 0.02, leg_inset_m: [0.05, 0.05]}
  - {type: blackboard, centre_m: [12.0, -0.9], yaw_rad: 0, board_width_m: 1.2,
     board_height_m: 0.9, board_thickness_m: 0.05, bottom_height_m: 0.7, leg_radius_m: 0.03}
pedestrians:
  - {name: head_on, waypoints_m: [[14, 0.9], [-1, 0.9]], speed_mps: 1.0, size_m: [0.5, 0.4, 1.8]}
  - {name: diagonal, waypoints_m: [[10, 1.4], [7, -1.4]], speed_mps: 0.8,
     start_when: {robot_within_m: 3.0, of_m: [8, 0]}, size_m: [0.5, 0.35, 1.75]}
  - {name: stop_and_go, waypoints_m: [[15, -1.2], [15, 1.2]], speed_mps: 0.7,
     start_when: {robot_within_m: 3.5, of_m: [15, 0]}, size_m: [0.5, 0.35, 1.7]}
