# The robot of `smartloc demo --world office_floor` (docs/demo.md): LEM seeds MCL, closed loop.
# The net is nets/lem_then_mcl.yaml and decides everything: while the robot is lost MCL runs
# global over the whole floor and the `lem` localizer accumulates the sonar ring; when
# lem_monitor raises SubdivisionLocated the `seed` behaviour puts MCL's samples inside the
# located subdivision; the first LocSucc hands over to ordinary smart localization.
# `smartloc bench lem-demo` runs this config against itself without the LEM stage (net
# smart_localization, no lem localizer, monitor or seed behaviour), so only the seeding differs.
# The MCL options are the exhibition hall's [G], its sensor resetting included; the monitors'
# v_threshold_mm2 and corruption_max are the office floor's own (docs/demo.md).
format: 1
name: demo_office_floor
description: Closed-loop LEM-seeded smart localization on the simulated office floor
net: lem_then_mcl
source:
  plugin: simulator
  options:
    world: office_floor
    frames: scan                     # one cycle per laser scan, with the latest sonar ring
localizers:
  - plugin: mcl
    options:
      global_samples: 8000           # ~25 per square metre of the floor's free space
      tracking_samples: 300
      beams: 30
      sensor_model: likelihood_field
      likelihood_field: {sigma_hit: 0.25, z_hit: 0.8, z_rand: 0.2}
      global_injection: 0.05
      global_tempering: 0.2
      estimate: mean
      alpha_slow: 0.01
      alpha_fast: 0.3
      doubt_injection: 0.5           # while the global belief fails the monitors' reliability
      doubt_reliability: 0.6         # test (reliability_min below), redraw half the samples
      doubt_spread_m2: 1000.0        # at every update, however spread the belief (sensor resetting)
      doubt_at: best                 # judged at the best sample, not the mean of several modes
      injection_candidates: 5        # each injected sample: the best-fitting of 5 uniform draws
      seeded_injection_share: 0.8    # once LEM seeded a subdivision, 80 % of the injected samples
      seeded_tempering: 0.5          # are drawn inside it, weighted less tempered (0.5, not 0.2)
  - plugin: dead_reckoning
  - plugin: lem
    options:
      world: office_floor            # the LEM set is built at start-up (26 subdivisions)
      sensor: sonar                  # the 16-sonar ring of the last window_s seconds [S]
      window_s: 2.0                  # the CLEM's accumulation window [G]
      update_every_s: 0.5            # a matching + Bayes step every half window, not every scan [G]
      stable_cycles: 3               # located: the same best subdivision three steps running [G]
pose_sources: {localizer: mcl, odometry: dead_reckoning}
monitors:
  - plugin: smart_monitors
    options:
      v_threshold_mm2: 2.5e5         # 0.25 m²: the samples' RMS spread within the 0.5 m tolerance
      reliability_min: 0.6
      corruption_mode: front
      corruption_max: 0.45
      raycast_method: edt
  - plugin: lem_monitor
behaviours:
  - plugin: motion
    options: {speed: 0.4}
  - plugin: pose_source
  - plugin: update_gate
  - plugin: speech
    options: {speak: false}
  - plugin: samples
  - plugin: seed
    options: {reseed_on_change: true}  # another located subdivision seeds again
seed: 34                             # `smartloc demo --world office_floor` (docs/demo.md)
