# The biped robot of the seed paper, Table I (Park, Kim & Yamamoto [12]).
lipm:
  name: paper
  mass_kg: 50.0
  com_height_m: 0.697
  height_m: 1.35
  foot_length_m: 0.23
  foot_width_m: 0.14
  sigma_x_m: 0.11
  sigma_y_m: 0.06
  dt_s: 0.001
  gravity_mps2: 9.81
