# A long symmetric corridor, the hard case for global localization: 40 m x 2 m with a door
# niche every 5 m on both sides. It is symmetric under the half turn about its centre and
# nearly so under translations by 5 m, so a laser sees the same thing in many places.
name: corridor
description: >-
  Long symmetric corridor (40 m x 2 m, door niches every 5 m on both sides): many places look
  alike, the hard case for global localization.
grid_resolution_m: 0.05
walls:
  - kind: polyline
    closed: true
    points: &outline [[0, 0], [1.9, 0], [1.9, -0.3], [3.1, -0.3], [3.1, 0], [6.9, 0], [6.9, -0.3], [8.1, -0.3], [8.1, 0], [11.9, 0], [11.9, -0.3], [13.1, -0.3], [13.1, 0], [16.9, 0], [16.9, -0.3], [18.1, -0.3], [18.1, 0], [21.9, 0], [21.9, -0.3], [23.1, -0.3], [23.1, 0], [26.9, 0], [26.9, -0.3], [28.1, -0.3], [28.1, 0], [31.9, 0], [31.9, -0.3], [33.1, -0.3], [33.1, 0], [36.9, 0], [36.9, -0.3], [38.1, -0.3], [38.1, 0], [40, 0], [40, 2], [38.1, 2], [38.1, 2.3], [36.9, 2.3], [36.9, 2], [33.1, 2], [33.1, 2.3], [31.9, 2.3], [31.9, 2], [28.1, 2], [28.1, 2.3], [26.9, 2.3], [26.9, 2], [23.1, 2], [23.1, 2.3], [21.9, 2.3], [21.9, 2], [18.1, 2], [18.1, 2.3], [16.9, 2.3], [16.9, 2], [13.1, 2], [13.1, 2.3], [11.9, 2.3], [11.9, 2], [8.1, 2], [8.1, 2.3], [6.9, 2.3], [6.9, 2], [3.1, 2], [3.1, 2.3], [1.9, 2.3], [1.9, 2], [0, 2]]
subdivisions:
  free_space: *outline
rooms:
  - {id: corridor, polygon: [[0, 0], [40, 0], [40, 2], [0, 2]]}
routes:
  - {id: end_to_end, kind: loop, waypoints: [[0.8, 0.6], [39.2, 0.6], [39.2, 1.4], [0.8, 1.4]]}
people:
  count: 0
  max_count: 10
robot:
  start: [12.0, 1.0, 0]
  radius_m: 0.3
goals: [[37.5, 1.0], [2.5, 1.0]]
