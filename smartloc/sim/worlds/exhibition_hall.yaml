# The KIST exhibition hall test environment of seed 001 (an office set up like the Hyundai
# Heavy Industry exhibition hall): about 10 m x 35 m, mostly non-polygonal (round exhibits,
# curved partitions in front of the long walls), with visitors walking loops around the
# exhibits. Coordinates follow the paper's figures: x across the hall (0..10 m), y along it
# (0..35 m); the robot starts where Fig. 8(a) has it, [3.9, 14.5, -1 deg].
name: exhibition_hall
description: >-
  KIST exhibition hall of seed 001, 10 m x 35 m: round exhibits, curved partitions, visitors
  walking loops around the exhibits (0 to 30 people), a crowd gathering round the robot at
  t = 60 s for 40 s (the Fig. 9 story).
grid_resolution_m: 0.05
walls:
  - {kind: polyline, points: [[0, 33.5], [0, 0], [10, 0], [10, 33.5]]}
  # the far end is an apse: a shallow arc from (10, 33.5) over (5, 35) to (0, 33.5)
  - {kind: arc, center: [5, 25.917], radius: 9.083, start_deg: 56.6, end_deg: 123.4}
  # round exhibits
  - {kind: circle, center: [2.6, 4.5], radius: 0.7}
  - {kind: circle, center: [7.2, 7.4], radius: 0.9}
  - {kind: circle, center: [2.8, 11], radius: 0.6}
  - {kind: circle, center: [7.4, 13.8], radius: 0.5}
  - {kind: circle, center: [5, 19.5], radius: 1}
  - {kind: circle, center: [2.4, 26], radius: 0.7}
  - {kind: circle, center: [7.4, 28], radius: 0.8}
  - {kind: circle, center: [4.6, 32], radius: 0.6}
  # curved partitions (thin walls on circle arcs, counter-clockwise from start to end)
  - {kind: arc, center: [5, 19.5], radius: 2.6, start_deg: 35, end_deg: 145}
  - {kind: arc, center: [5, 19.5], radius: 2.6, start_deg: 215, end_deg: 325}
  - {kind: arc, center: [3.5, 8], radius: 3, start_deg: 145, end_deg: 215}
  - {kind: arc, center: [6.5, 24.5], radius: 3, start_deg: -35, end_deg: 35}
  - {kind: arc, center: [3.5, 30], radius: 3, start_deg: 150, end_deg: 210}
  - {kind: arc, center: [6.5, 3], radius: 3, start_deg: -30, end_deg: 30}
  - {kind: arc, center: [1.2, 15.5], radius: 1.6, start_deg: -60, end_deg: 60}
  - {kind: arc, center: [3.6, 1.6], radius: 3, start_deg: 150, end_deg: 180}
  - {kind: arc, center: [6.2, 12.5], radius: 3.4, start_deg: -28, end_deg: 28}
  - {kind: arc, center: [5, 31], radius: 4.4, start_deg: -24, end_deg: 18}
  - {kind: arc, center: [4.2, 19.8], radius: 3.4, start_deg: 160, end_deg: 200}
  - {kind: arc, center: [4, 25], radius: 3.5, start_deg: 165, end_deg: 195}
  - {kind: arc, center: [4, 12], radius: 3.3, start_deg: 160, end_deg: 200}
  - {kind: arc, center: [6, 20.5], radius: 3.3, start_deg: -20, end_deg: 20}
  - {kind: arc, center: [5, 8], radius: 4.5, start_deg: -15, end_deg: 15}
  - {kind: arc, center: [5.8, 15.8], radius: 3.6, start_deg: -12, end_deg: 12}
  - {kind: arc, center: [5, 27.6], radius: 4.5, start_deg: -12, end_deg: 12}
  # two small display cases
  - {kind: polygon, points: [[8.6, 17.6], [9.4, 17.6], [9.4, 18.6], [8.6, 18.6]]}
  - {kind: polygon, points: [[0.6, 21.4], [1.4, 21.4], [1.4, 22.4], [0.6, 22.4]]}
rooms:
  - {id: entrance, polygon: [[0, 0], [10, 0], [10, 2], [0, 2]]}
  - {id: gallery A, polygon: [[0, 2], [10, 2], [10, 16], [0, 16]]}
  - {id: centre piece, polygon: [[0, 16], [10, 16], [10, 23], [0, 23]]}
  - {id: gallery B, polygon: [[0, 23], [10, 23], [10, 35], [0, 35]]}
routes:
  - {id: around_a, kind: loop, waypoints: [[3.95, 4.5], [3.77, 5.17], [3.28, 5.67], [2.6, 5.85], [1.93, 5.67], [1.43, 5.17], [1.25, 4.5], [1.43, 3.83], [1.92, 3.33], [2.6, 3.15], [3.28, 3.33], [3.77, 3.82]]}
  - {id: around_b, kind: loop, waypoints: [[8.75, 7.4], [8.54, 8.18], [7.98, 8.74], [7.2, 8.95], [6.43, 8.74], [5.86, 8.18], [5.65, 7.4], [5.86, 6.63], [6.42, 6.06], [7.2, 5.85], [7.98, 6.06], [8.54, 6.62]]}
  - {id: around_c, kind: loop, waypoints: [[4.05, 11], [3.88, 11.62], [3.42, 12.08], [2.8, 12.25], [2.17, 12.08], [1.72, 11.62], [1.55, 11], [1.72, 10.38], [2.17, 9.92], [2.8, 9.75], [3.42, 9.92], [3.88, 10.38]]}
  - {id: around_e, kind: loop, waypoints: [[6.75, 19.5], [6.52, 20.38], [5.88, 21.02], [5, 21.25], [4.12, 21.02], [3.48, 20.38], [3.25, 19.5], [3.48, 18.62], [4.12, 17.98], [5, 17.75], [5.88, 17.98], [6.52, 18.62]]}
  - {id: around_f, kind: loop, waypoints: [[3.75, 26], [3.57, 26.68], [3.08, 27.17], [2.4, 27.35], [1.73, 27.17], [1.23, 26.68], [1.05, 26], [1.23, 25.32], [1.72, 24.83], [2.4, 24.65], [3.08, 24.83], [3.57, 25.32]]}
  - {id: around_g, kind: loop, waypoints: [[8.85, 28], [8.66, 28.73], [8.12, 29.26], [7.4, 29.45], [6.68, 29.26], [6.14, 28.73], [5.95, 28], [6.14, 27.28], [6.67, 26.74], [7.4, 26.55], [8.12, 26.74], [8.66, 27.27]]}
  - {id: around_h, kind: loop, waypoints: [[5.85, 32], [5.68, 32.62], [5.22, 33.08], [4.6, 33.25], [3.97, 33.08], [3.52, 32.62], [3.35, 32], [3.52, 31.38], [3.97, 30.92], [4.6, 30.75], [5.22, 30.92], [5.68, 31.38]]}
  - {id: grand_tour, kind: loop, waypoints: [[5, 1.2], [8.55, 1.4], [8.55, 10.5], [8.1, 16], [8, 21.5], [8.5, 25.5], [8.5, 31], [6.2, 33], [2, 33.4], [1.4, 29.5], [1, 26.4], [2, 23.2], [1.7, 20], [2.4, 17.5], [4.5, 15.2], [4.8, 9], [4.6, 2]]}
  - {id: lobby, kind: wander, region: [[0.5, 0.4], [9.5, 0.4], [9.5, 1.8], [0.5, 1.8]]}
  - {id: far_end, kind: wander, region: [[3.0, 33.6], [7.0, 33.6], [7.0, 34.4], [3.0, 34.4]]}
people:
  count: 10
  max_count: 30
  radius_m: [0.2, 0.28]
  speed_mps: [0.4, 1.1]
robot:
  start: [3.9, 14.5, -1]
  radius_m: 0.3
events:
  - {kind: crowd, time_s: 60, duration_s: 40, count: 8, distance_m: 0.9}
goals: [[5.0, 9.2], [8.4, 19.0], [5.0, 23.8], [5.0, 33.2], [1.2, 19.5], [5.0, 15.5]]
