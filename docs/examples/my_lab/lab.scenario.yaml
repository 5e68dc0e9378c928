# What happens in the lab's demo: a crowd of six at 15 s for 15 s, a kidnapping into the wing
# at 40 s, 60 s in all (docs/demo.md, "The scenario file").
format: 1
name: lab_crowd
description: Start lost, a crowd gathers and leaves, a kidnapping into the wing.
duration_s: 60
crowds:
  - {time_s: 15, duration_s: 15, count: 6, distance_m: 0.75}
kidnaps:
  - {time_s: 40, to: [3.0, 8.0, 0]}
judge: {tolerance_m: 0.5, localize_within_cycles: 40, recover_within_cycles: 60}
