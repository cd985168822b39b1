# Clearpath Jackal, paper §IV-B; safe distances of the upstream code.
robot:
  name: jackal
  max_linear_mps: 1.2
  max_angular_radps: 1.2
  length_m: 0.508              # 508 x 430 x 250 mm
  width_m: 0.43
  height_m: 0.25
cbf:
  delta_s_m: 0.333
  delta_d_m: 0.533
risk:
  band_max_z_m: 0.35           # robot height + 0.1 m
