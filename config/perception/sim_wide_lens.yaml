# The simulator's truck camera (and the wide-angle lens the trucks can be fitted with): the
# Kannala-Brandt fit of the wide lens, 34 cm ahead of the rear axle, 26 cm up, pitched 14 degrees
# down; the metric bird's-eye view the lane detector works in. A real truck's file is made with
# `cyclops-calibrate camera` (the intrinsics) and `cyclops-calibrate lane` (the view).
camera:
  preset: wide_lens
mount:
  forward_m: 0.34
  left_m: 0.0
  height_m: 0.26
  pitch_down_deg: 14
view:
  near_m: 0.45
  far_m: 1.54
  half_width_m: 0.385
  px_per_m: 250
lane:
  preview_m: 1.34
