"""A 3 m x 2 m room in two subdivisions: a LEM set that builds in about a second."""

TWO_CELLS = """\
name: two_cells
walls:
  - {kind: polyline, closed: true, points: [[0, 0], [3, 0], [3, 2], [0, 2]]}
  - {kind: polyline, points: [[1.5, 0], [1.5, 0.6]]}
subdivisions:
  - {id: W, polygon: [[0, 0], [1.5, 0], [1.5, 2], [0, 2]]}
  - {id: E, polygon: [[1.5, 0], [3, 0], [3, 2], [1.5, 2]]}
robot: {start: [0.7, 1.0, 0]}
"""
