# TurtleBot4, paper §IV-A.
robot:
  name: turtlebot4
  max_linear_mps: 0.3
  max_angular_radps: 1.2
  length_m: 0.342              # 342 x 339 x 351 mm
  width_m: 0.339
  height_m: 0.351
cbf:
  gamma: 0.9
  delta_s_m: 0.271
  delta_d_m: 0.271
risk:
  band_max_z_m: 0.451          # robot height + 0.1 m
