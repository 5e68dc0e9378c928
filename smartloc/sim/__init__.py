"""The simulator: worlds with moving people, a differential-drive robot, laser and sonar.

Modules: :mod:`~smartloc.sim.world` (world files), :mod:`~smartloc.sim.geometry` (shapes and
exact ray casting), :mod:`~smartloc.sim.subdivision` (convex subdivisions),
:mod:`~smartloc.sim.people`, :mod:`~smartloc.sim.robot`, :mod:`~smartloc.sim.sensors`,
:mod:`~smartloc.sim.motion` (wander, planner, pure pursuit), :mod:`~smartloc.sim.rasterize`
(worlds to occupancy grids) and :mod:`~smartloc.sim.simulator` (the stepping simulator, an
input source for ``smartloc run``). Import from the modules; this package imports nothing heavy.
"""
