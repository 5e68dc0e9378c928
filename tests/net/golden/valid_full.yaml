# yaml-language-server: $schema=../../../docs/net.schema.json
format: 1
name: every_feature
description: |
  Every key of the net format once: weights, read and inhibitor arcs, capacity,
  events, immediate transitions with priorities, actions and properties.
places:
  - {id: Idle, label: Waiting for a job, tokens: 1, capacity: 1}
  - {id: Busy, label: Working}
  - {id: Jobs, label: Queued jobs, tokens: 2, capacity: 5}
  - {id: Alarm, label: Too many jobs}
transitions:
  - id: submit
    label: A job arrives
    event: Job
    out: {Jobs: 1}
    inhibit: {Jobs: 5}
  - id: start
    label: Take a job
    priority: 1
    in: [Idle, Jobs]
    out: [Busy]
  - id: alarm
    read: {Jobs: 4}
    inhibit: [Alarm]
    out: [Alarm]
  - id: done
    event: Done
    in: [Busy]
    out: [Idle]
actions:
  Busy: {motion: planned, say: "Working."}
  Alarm: {say: "Too many jobs!", samples: {global: 500}}
properties:
  - {name: bounded, formula: "bounded(5)", graph: plain}
  - name: no_deadlock
    formula: deadlock_free
    description: The worker never gets stuck.
