# A polygonal office floor for seed 000 (global localization over convex subdivisions): a
# 30 m x 2 m corridor with four offices to the south and five to the north (one of them
# L-shaped), 0.2 m walls and 1 m doors. The free space is one simple polygon; its convex
# subdivisions E1..Em are computed by the reflex-corner cut of ALGORITHMS.md I.1.
name: office_floor
description: >-
  Polygonal office floor of seed 000: a long corridor, nine offices behind 1 m doors, convex
  subdivisions computed from the free-space outline by reflex-corner cuts.
grid_resolution_m: 0.05
walls:
  - kind: polyline
    closed: true
    points: &outline [[0, 6], [3, 6], [3, 5.8], [0, 5.8], [0, 0], [7.9, 0], [7.9, 5.8], [4, 5.8], [4, 6], [10.4, 6], [10.4, 5.8], [8.1, 5.8], [8.1, 0], [13.9, 0], [13.9, 5.8], [11.4, 5.8], [11.4, 6], [17, 6], [17, 5.8], [14.1, 5.8], [14.1, 0], [21.9, 0], [21.9, 5.8], [18, 5.8], [18, 6], [27.8, 6], [27.8, 5.8], [22.1, 5.8], [22.1, 0], [30, 0], [30, 5.8], [28.8, 5.8], [28.8, 6], [30, 6], [30, 8], [26, 8], [26, 8.2], [30, 8.2], [30, 14], [26.5, 14], [26.5, 12], [24.1, 12], [24.1, 8.2], [25, 8.2], [25, 8], [22, 8], [22, 8.2], [23.9, 8.2], [23.9, 14], [18.1, 14], [18.1, 8.2], [21, 8.2], [21, 8], [14, 8], [14, 8.2], [17.9, 8.2], [17.9, 14], [12.1, 14], [12.1, 8.2], [13, 8.2], [13, 8], [10.8, 8], [10.8, 8.2], [11.9, 8.2], [11.9, 14], [6.1, 14], [6.1, 8.2], [9.8, 8.2], [9.8, 8], [3.2, 8], [3.2, 8.2], [5.9, 8.2], [5.9, 14], [0, 14], [0, 8.2], [2.2, 8.2], [2.2, 8], [0, 8]]
  # furniture: desks and cabinets (solid polygons)
  - {kind: polygon, points: [[1.0, 1.0], [3.0, 1.0], [3.0, 1.8], [1.0, 1.8]]}
  - {kind: polygon, points: [[10.0, 12.4], [11.4, 12.4], [11.4, 13.6], [10.0, 13.6]]}
  - {kind: polygon, points: [[15.0, 0.4], [16.2, 0.4], [16.2, 2.4], [15.0, 2.4]]}
  - {kind: polygon, points: [[27.6, 8.6], [29.6, 8.6], [29.6, 9.4], [27.6, 9.4]]}
  - {kind: circle, center: [20.5, 12.0], radius: 0.45}
subdivisions:
  free_space: *outline
  rule: shortest
  merge: true
rooms:
  - {id: corridor, polygon: [[0, 6], [30, 6], [30, 8], [0, 8]]}
  - {id: S1, polygon: [[0, 0], [7.9, 0], [7.9, 5.8], [0, 5.8]]}
  - {id: S2, polygon: [[8.1, 0], [13.9, 0], [13.9, 5.8], [8.1, 5.8]]}
  - {id: S3, polygon: [[14.1, 0], [21.9, 0], [21.9, 5.8], [14.1, 5.8]]}
  - {id: S4, polygon: [[22.1, 0], [30, 0], [30, 5.8], [22.1, 5.8]]}
  - {id: N1, polygon: [[0, 8.2], [5.9, 8.2], [5.9, 14], [0, 14]]}
  - {id: N2, polygon: [[6.1, 8.2], [11.9, 8.2], [11.9, 14], [6.1, 14]]}
  - {id: N3, polygon: [[12.1, 8.2], [17.9, 8.2], [17.9, 14], [12.1, 14]]}
  - {id: N4, polygon: [[18.1, 8.2], [23.9, 8.2], [23.9, 14], [18.1, 14]]}
  - {id: N5, polygon: [[24.1, 8.2], [30, 8.2], [30, 14], [24.1, 14]]}
routes:
  - {id: corridor_walk, kind: loop, waypoints: [[0.8, 6.6], [29.2, 6.6], [29.2, 7.4], [0.8, 7.4]]}
  - {id: into_s2, kind: loop, waypoints: [[6.5, 6.8], [10.7, 6.8], [10.7, 3.0], [12.8, 3.0], [12.8, 4.6], [11.1, 4.6], [11.1, 7.2], [6.5, 7.2]]}
  - {id: n4_office, kind: wander, region: [[18.6, 8.7], [23.4, 8.7], [23.4, 11.2], [18.6, 11.2]]}
people:
  count: 3
  max_count: 15
robot:
  start: [4.0, 7.0, 0]
  radius_m: 0.25
goals: [[10.5, 3.0], [25.0, 7.0], [27.8, 12.5], [3.0, 11.0], [18.0, 4.0]]
