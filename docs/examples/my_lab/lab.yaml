# A world of one's own for the simulator and the demo (docs/simulator.md, "The demo in your own
# world"): an L-shaped lab, a round table, a cabinet, one walking loop.
name: my_lab
description: An L-shaped lab with a round table and a cabinet.
grid_resolution_m: 0.05
walls:
  - kind: polyline
    closed: true
    points: &outline [[0, 0], [12, 0], [12, 6], [6, 6], [6, 10], [0, 10]]
  - {kind: circle, center: [3.0, 3.0], radius: 0.5}                  # the round table
  - {kind: polygon, points: [[9, 4], [11, 4], [11, 5], [9, 5]]}      # a cabinet
subdivisions:
  free_space: *outline
routes:
  - {id: round, kind: loop, waypoints: [[1.5, 1.5], [8, 1.5], [8, 3], [1.5, 5]]}
people: {count: 2, max_count: 8, radius_m: [0.2, 0.28], speed_mps: [0.5, 1.0]}
robot: {start: [1.0, 1.0, 0], radius_m: 0.3}
goals: [[10, 1.5], [3, 8]]
