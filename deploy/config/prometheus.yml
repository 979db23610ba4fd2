# Scrape config for one vertiplan daemon on this host (metrics share the API
# port; see docs/service.md for the series).
scrape_configs:
  - job_name: vertiplan
    scrape_interval: 15s
    metrics_path: /metrics
    static_configs:
      - targets: ["127.0.0.1:8080"]
