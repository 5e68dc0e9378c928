# The robot of `smartloc demo` (smartloc/demo/exhibition_hall.robot.yaml) with the update
# timeout switched on: the same parts and options, but the net is
# nets/smart_localization_timeout.yaml and the update_timeout monitor runs after
# smart_monitors (docs/verification.md, "The update timeout"). The demo itself keeps the
# shipped net. Measured with
#   smartloc bench demo --seeds 20 --config docs/examples/update-timeout/hall_timeout.robot.yaml
format: 1
name: demo_exhibition_hall_timeout
description: The demo robot with the update timeout (nets/smart_localization_timeout.yaml)
net: smart_localization_timeout
source:
  plugin: simulator
  options:
    world: exhibition_hall
    people: 30                       # the hall's maximum: visitors near the robot form the crowd
    frames: scan
    sim:
      sonar: {enabled: false}        # nothing in the loop reads the sonar ring
localizers:
  - plugin: mcl
    options:
      global_samples: 8000           # ~25 per square metre of the hall's 323 m² free space
      tracking_samples: 300
      beams: 30
      sensor_model: likelihood_field
      likelihood_field: {sigma_hit: 0.25, z_hit: 0.8, z_rand: 0.2}   # soft: walking visitors
      global_injection: 0.05
      global_tempering: 0.2          # one scan cannot collapse the belief on a look-alike
      estimate: mean
      alpha_slow: 0.01               # augmented MCL: inject samples when the match
      alpha_fast: 0.3                # drops (a kidnapping) [R, Thrun et al. 8.3.5]
      doubt_injection: 0.5           # while the global belief fails the monitors' reliability
      doubt_reliability: 0.6         # test (reliability_min below), redraw half the samples
      doubt_spread_m2: 1000.0        # at every update, however spread the belief (sensor resetting)
      doubt_at: best                 # judged at the best sample, not the mean of several modes
      injection_candidates: 5        # each injected sample: the best-fitting of 5 uniform draws
  - plugin: dead_reckoning
pose_sources: {localizer: mcl, odometry: dead_reckoning}
monitors:
  - plugin: smart_monitors
    options:
      v_threshold_mm2: 3.0e6         # 3 m²: the hall is small (the paper's 3e7 is 30 m²)
      reliability_min: 0.6
      corruption_mode: front         # people stand in front of the walls: count short beams
      corruption_max: 0.55           # a crowd drives it to 0.6-1; a kidnapping less often
      raycast_method: edt            # no lookup table to build at start-up
  - plugin: update_timeout
    options: {after_s: 10.0}         # [G] the monitor's default
behaviours:
  - plugin: motion
    options: {speed: 0.4}            # a guide robot's pace among visitors, m/s
  - plugin: pose_source
  - plugin: update_gate
  - plugin: speech
    options: {speak: false}
  - plugin: samples
seed: 1
