mpc:
  horizon: 20
  goal_x_m: 15.0
cbf.gamma: 0.5
robot: {max_speed_mps: 0.3}
