# A producer that never waits: "submit" puts a job in the queue and stays ready, so the
# queue grows without limit. `smartloc analyze` proves it with Karp-Miller coverability and
# shows the firing sequence that pumps each unbounded place (docs/analysis.md).
format: 1
name: unbounded_queue
places:
  - {id: ready, tokens: 1}
  - {id: queue}
  - {id: served}
transitions:
  - {id: submit, in: [ready], out: [ready, queue]}
  - {id: serve, in: [queue], out: [served]}
