# A polygonal office floor for seed 000 (global localization over convex subdivisions): a
# 30 m x 2 m corridor with five offices to the south and five to the north, 0.2 m walls and
# 1 m doors. Like a real floor (and like the environment of seed 000's Fig. 1, whose
# subdivisions differ in shape and size) no two offices are alike: they differ in size,
# proportions and door position, and several have a feature of their own (a pillar corner, a
# niche, an L shape, a chamfered corner, a shaft behind a small store room). The free space is
# one simple polygon; its convex subdivisions E1..Em are computed by the reflex-corner cut of
# ALGORITHMS.md I.1.
name: office_floor
description: >-
  Polygonal office floor of seed 000: a long corridor, ten offices of different sizes and
  shapes behind 1 m doors, convex subdivisions computed from the free-space outline by
  reflex-corner cuts.
grid_resolution_m: 0.05
walls:
  - kind: polyline
    closed: true
    points: &outline [[0, 6], [3, 6], [3, 5.8], [0, 5.8], [0, 0], [6.9, 0], [6.9, 1], [7.9, 1], [7.9, 5.8], [4, 5.8], [4, 6], [10.4, 6], [10.4, 5.8], [8.1, 5.8], [8.1, 0], [11.9, 0], [11.9, 5.8], [11.4, 5.8], [11.4, 6], [12.6, 6], [12.6, 5.8], [12.1, 5.8], [12.1, 3], [14.9, 3], [14.9, 5.8], [13.6, 5.8], [13.6, 6], [16, 6], [16, 5.8], [15.1, 5.8], [15.1, 0.8], [17.5, 0.8], [17.5, 0], [19.5, 0], [19.5, 0.8], [21.9, 0.8], [21.9, 5.8], [17, 5.8], [17, 6], [27.8, 6], [27.8, 5.8], [22.1, 5.8], [22.1, 2.5], [25, 2.5], [25, 0], [30, 0], [30, 5.8], [28.8, 5.8], [28.8, 6], [30, 6], [30, 8], [26, 8], [26, 8.2], [30, 8.2], [30, 14], [26.5, 14], [26.5, 11], [24.1, 11], [24.1, 8.2], [25, 8.2], [25, 8], [23.4, 8], [23.4, 8.2], [23.9, 8.2], [23.9, 13.2], [19.5, 13.2], [19.5, 14], [18, 14], [18, 13.2], [15.1, 13.2], [15.1, 8.2], [22.4, 8.2], [22.4, 8], [13.6, 8], [13.6, 8.2], [14.9, 8.2], [14.9, 14], [12.1, 14], [12.1, 8.2], [12.6, 8.2], [12.6, 8], [10.8, 8], [10.8, 8.2], [11.9, 8.2], [11.9, 12.5], [10.4, 14], [5.1, 14], [5.1, 8.2], [9.8, 8.2], [9.8, 8], [3.2, 8], [3.2, 8.2], [4.9, 8.2], [4.9, 12], [0, 12], [0, 8.2], [2.2, 8.2], [2.2, 8], [0, 8]]
  # furniture: desks and cabinets (solid polygons), a round column
  - {kind: polygon, points: [[1.0, 1.0], [3.0, 1.0], [3.0, 1.8], [1.0, 1.8]]}
  - {kind: polygon, points: [[5.6, 12.6], [7.0, 12.6], [7.0, 13.6], [5.6, 13.6]]}
  - {kind: polygon, points: [[20.2, 1.4], [21.4, 1.4], [21.4, 2.6], [20.2, 2.6]]}
  - {kind: polygon, points: [[27.6, 8.6], [29.6, 8.6], [29.6, 9.4], [27.6, 9.4]]}
  - {kind: circle, center: [20.5, 12.0], radius: 0.45}
subdivisions:
  free_space: *outline
  rule: shortest
  merge: true
rooms:
  - {id: corridor, polygon: [[0, 6], [30, 6], [30, 8], [0, 8]]}
  - {id: S1, polygon: [[0, 0], [6.9, 0], [6.9, 1], [7.9, 1], [7.9, 5.8], [0, 5.8]]}
  - {id: S2, polygon: [[8.1, 0], [11.9, 0], [11.9, 5.8], [8.1, 5.8]]}
  - {id: S3, polygon: [[12.1, 3], [14.9, 3], [14.9, 5.8], [12.1, 5.8]]}
  - {id: S4, polygon: [[15.1, 0.8], [17.5, 0.8], [17.5, 0], [19.5, 0], [19.5, 0.8], [21.9, 0.8], [21.9, 5.8], [15.1, 5.8]]}
  - {id: S5, polygon: [[22.1, 2.5], [25, 2.5], [25, 0], [30, 0], [30, 5.8], [22.1, 5.8]]}
  - {id: N1, polygon: [[0, 8.2], [4.9, 8.2], [4.9, 12], [0, 12]]}
  - {id: N2, polygon: [[5.1, 8.2], [11.9, 8.2], [11.9, 12.5], [10.4, 14], [5.1, 14]]}
  - {id: N3, polygon: [[12.1, 8.2], [14.9, 8.2], [14.9, 14], [12.1, 14]]}
  - {id: N4, polygon: [[15.1, 8.2], [23.9, 8.2], [23.9, 13.2], [19.5, 13.2], [19.5, 14], [18, 14], [18, 13.2], [15.1, 13.2]]}
  - {id: N5, polygon: [[24.1, 8.2], [30, 8.2], [30, 14], [26.5, 14], [26.5, 11], [24.1, 11]]}
routes:
  - {id: corridor_walk, kind: loop, waypoints: [[0.8, 6.6], [29.2, 6.6], [29.2, 7.4], [0.8, 7.4]]}
  - {id: into_s2, kind: loop, waypoints: [[6.5, 6.8], [10.7, 6.8], [10.7, 4.6], [9.0, 4.6], [9.0, 1.5], [11.1, 1.5], [11.1, 7.2], [6.5, 7.2]]}
  - {id: n4_office, kind: wander, region: [[18.6, 8.7], [23.4, 8.7], [23.4, 11.2], [18.6, 11.2]]}
people:
  count: 3
  max_count: 15
robot:
  start: [4.0, 7.0, 0]
  radius_m: 0.25
goals: [[10.5, 3.0], [25.0, 7.0], [27.8, 12.5], [3.0, 11.0], [18.0, 4.0]]
