# The K-Track oval of the original Cyclops proving ground (Kookmin University drawing, units cm;
# here metres): two 7.70 m straights joined by semicircles; lane lines on R 4.90 (inner edge),
# R 5.25 (centre divider) and R 5.60 (outer edge); two 35 cm lanes; 2 cm white lines; the divider
# dashed 35 cm / 25 cm, the first dash 25 cm in. The reference line is the centre divider,
# driven counter-clockwise, so the inner lane is on the left (+) and the outer on the right (-).
track: k-track-oval
roads:
  - id: oval
    closed: true
    start: {x_m: 6.00, y_m: 0.75, heading_deg: 0}
    segments:
      - {line_m: 7.70}
      - {arc_radius_m: 5.25, arc_deg: 180}
      - {line_m: 7.70}
      - {arc_radius_m: 5.25, arc_deg: 180}
    lanes:
      - {id: inner, offset_m: 0.175, width_m: 0.35}
      - {id: outer, offset_m: -0.175, width_m: 0.35}
    markings:
      - {offset_m: 0.35, width_m: 0.02}
      - {offset_m: 0.0, width_m: 0.02, dash_m: 0.35, gap_m: 0.25, first_dash_m: 0.25}
      - {offset_m: -0.35, width_m: 0.02}
