# The story of `smartloc demo --world office_floor`: the robot starts lost at a pose drawn from
# the simulator's seed (anywhere on the floor, inside a subdivision) and explores; MCL runs
# global over the whole floor while the `lem` localizer accumulates the sonar ring; when LEM's
# best subdivision is probable and stable, lem_monitor raises SubdivisionLocated, the net seeds
# MCL inside that subdivision, and the first LocSucc switches to planned motion and hands over
# to smart localization. No crowd and no kidnapping: the net's hand-over is final (a kidnap
# would only show MCL's own global recovery, as in the hall). 40 simulated seconds at 10 scans
# per second: 400 cycles.
format: 1
name: lem_seeds_mcl
description: Start lost anywhere on the floor; LEM locates the room, MCL is seeded there, LocSucc.
duration_s: 40
start: random
start_clearance_m: 0.5
judge: {tolerance_m: 0.5, localize_within_cycles: 200, recover_within_cycles: 60}
