# What to alert on (docs/deploy.md explains each). Checked by
# `promtool check rules` in tests/deploy.
groups:
  - name: vertiplan
    rules:
      - alert: VertiplanDown
        expr: up{job=~"vertiplan.*"} == 0
        for: 1m
        labels:
          severity: page
        annotations:
          summary: "vertiplan target {{ $labels.instance }} is not scraped"
      - alert: VertiplanShedding
        expr: sum by (instance) (rate(vertiplan_rejected_total{reason=~"queue_full|draining"}[5m])) > 0.1
        for: 5m
        labels:
          severity: warn
        annotations:
          summary: "{{ $labels.instance }} answers 503 (queue full) to more than 0.1 req/s"
      - alert: VertiplanQueueBacklog
        expr: max_over_time(vertiplan_queue_depth[5m]) > 24
        for: 10m
        labels:
          severity: warn
        annotations:
          summary: "{{ $labels.instance }} queue above 3/4 of capacity for 10 min: add workers or replicas"
      - alert: VertiplanDeadlineExpiries
        expr: sum by (instance) (rate(vertiplan_rejected_total{reason="deadline"}[10m])) > 0
        for: 10m
        labels:
          severity: warn
        annotations:
          summary: "{{ $labels.instance }} lets jobs expire in the queue"
      - alert: VertiplanSolveFailures
        expr: >
          sum by (instance) (rate(vertiplan_requests_total{outcome="failed"}[15m]))
          / clamp_min(sum by (instance) (rate(vertiplan_requests_total{outcome=~"succeeded|failed"}[15m])), 1e-9)
          > 0.2
        for: 15m
        labels:
          severity: warn
        annotations:
          summary: "more than 20% of solves on {{ $labels.instance }} fail"
      - alert: VertiplanSlowSolves
        expr: >
          histogram_quantile(0.95, sum by (le, mission) (rate(vertiplan_solve_duration_seconds_bucket[15m]))) > 30
        for: 15m
        labels:
          severity: info
        annotations:
          summary: "p95 solve time of {{ $labels.mission }} above 30 s"
