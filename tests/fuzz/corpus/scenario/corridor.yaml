name: corridor
description: "A 100 m corridor, 120 s: obstacles of every kind on alternating sides and four pedestrians (two head-on, diagonal, standing then walking)"
duration_s: 120
floor: {size_m: [112, 8], centre_m: [51, 0]}
robot: {profile: jackal, start_pose: [0, 0, 0], goal_m: [100, 0],
        route: [[6.0, -0.1, 0.9], [16.0, 0.1, 0.9], [24.0, 0.2, 0.9], [30.0, -0.3, 0.9], [36.0, -0.5, 0.9],
                [42.0, -0.6, 0.9], [46.0, -0.4, 0.9], [51.7, 0.0, 0.9], [58.0, -0.5, 0.9], [62.0, -0.5, 0.9],
                [70.0, 0.3, 0.9], [76.0, -0.4, 0.9], [84.0, -0.6, 0.9], [90.0, 0.1, 0.9]]}
obstacles:
  - {type: wall, from_m: [-3, 1.8], to_m: [104, 1.8], height_m: 2.5, thickness_m: 0.1}
  - {type: wall, from_m: [-3, -1.8], to_m: [104, -1.8], height_m: 2.5, thickness_m: 0.1}
  - {type: box, centre_m: [8.0, -1.2], size_m: [0.5, 0.5, 1.0]}
  - {type: cylinder, centre_m: [16.0, -0.9], radius_m: 0.3, height_m: 1.0}
  - {type: table, centre_m: [24.0, -1.2], yaw_rad: 0, top_size_m: [1.2, 0.6], top_height_m: 0.75,
     leg_radius_m: 0.02, leg_inset_m: [0.05, 0.05]}
  - {type: blackboard, centre_m: [33.0, 1.2], yaw_rad: 0, board_width_m: 1.2,
     board_height_m: 0.9, board_thickness_m: 0.05, bottom_height_m: 0.7, leg_radius_m: 0.03}
  - {type: box, centre_m: [42.0, 0.4], size_m: [0.3, 0.3, 0.3]}
  - {type: table, centre_m: [51.0, -1.25], yaw_rad: 0.3, top_size_m: [0.45, 0.45], top_height_m: 0.45,
     top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: table, centre_m: [52.5, 1.25], yaw_rad: -0.4, top_size_m: [0.45, 0.45], top_height_m: 0.45,
     top_thickness_m: 0.03, leg_radius_m: 0.015, leg_inset_m: [0.03, 0.03]}
  - {type: cylinder, centre_m: [60.0, 0.5], radius_m: 0.2, height_m: 0.9}
  - {type: box, centre_m: [70.0, -1.3], size_m: [1.0, 0.6, 0.8]}
  - {type: table, centre_m: [80.0, 1.2], yaw_rad: 0, top_size_m: [1.2, 0.6], top_height_m: 0.75,
     leg_radius_m: 0.02, leg_inset_m: [0.05, 0.05]}
  - {type: cylinder, centre_m: [90.0, -0.9], radius_m: 0.4, height_m: 1.2}
pedestrians:
  - {name: head_on, waypoints_m: [[30, 1.0], [-2, 1.0]], speed_mps: 1.0, size_m: [0.5, 0.4, 1.8]}
  - {name: diagonal, waypoints_m: [[44, -1.4], [48, 1.4]], speed_mps: 0.8,
     start_when: {robot_within_m: 4.0, of_m: [46, 0]}, size_m: [0.5, 0.35, 1.75]}
  - {name: stop_and_go, waypoints_m: [[65, -1.3], [65, 1.3]], speed_mps: 0.7,
     start_when: {robot_within_m: 4.0, of_m: [65, 0]}, size_m: [0.5, 0.35, 1.7]}
  - {name: head_on_late, waypoints_m: [[100, 0.4], [70, 0.4]], speed_mps: 1.0,
     start_when: {robot_within_m: 15.0, of_m: [85, 0]}, size_m: [0.5, 0.4, 1.75]}
