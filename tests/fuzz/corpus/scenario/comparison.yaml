name: comparison
description: "The paper's comparison world (Table I): table, cylinder, two boxes with a 3 m gap, a pedestrian at 1.0 m/s"
duration_s: 20
floor: {size_m: [40, 30], centre_m: [7, 0]}
# The scripted route passes right of the table's legs and the cylinder, then through the gap.
robot: {profile: jackal, start_pose: [0, 0, 0], goal_m: [15, 0],
        route: [[1.5, -0.8, 1.2], [3.5, -0.9, 1.2], [6.0, -0.95, 1.2], [7.2, 0.0, 1.2]]}
obstacles:
  - {type: table, centre_m: [2.5, 0.5], yaw_rad: -1.0177, top_size_m: [1.5, 0.8],
     top_height_m: 1.015, top_thickness_m: 0.03, leg_radius_m: 0.02, leg_inset_m: [0.07, 0.02]}
  - {type: cylinder, centre_m: [5, 0], radius_m: 0.5, height_m: 1.0}
  - {type: box, centre_m: [8.15, 2.06], size_m: [1.01, 1.0, 2.0]}
  - {type: box, centre_m: [8.15, -1.94], size_m: [1.01, 1.0, 2.0]}
pedestrians:
  - {name: actor2, waypoints_m: [[13, 10.8], [13, -2.5]], speed_mps: 1.0, loop: true,
     size_m: [0.5, 0.4, 1.8]}
