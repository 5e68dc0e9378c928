# The story of `smartloc demo` in the exhibition hall (seed 001, Fig. 9, plus a kidnapping):
# the robot starts lost and explores; MCL converges and LocSucc switches it to planned motion;
# at 12 s the twelve nearest visitors gather round it for 28 s (update skipped, "Please move
# back.", odometry pose), then leave and localization is normal again; at 60 s the robot is
# carried into gallery A, the net notices (NotLocSucc), and global localization finds it
# again. 78 simulated seconds at 10 scans per second: 780 cycles.
format: 1
name: fig9_crowd_and_kidnap
description: Start lost, localize, a crowd gathers and leaves, a kidnapping is recovered.
duration_s: 78
crowds:
  - {time_s: 12, duration_s: 28, count: 12, distance_m: 0.75}
kidnaps:
  - {time_s: 60, to: [8.0, 10.5, 180]}
judge: {tolerance_m: 0.5, localize_within_cycles: 40, recover_within_cycles: 60}
