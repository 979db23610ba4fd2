# Prometheus scrape configuration for vertiplan.
#  - compose: the daemon is the service "vertiplan" on port 8080;
#  - a plain host: run the daemon on 127.0.0.1:8080 and Prometheus beside it
#    (prometheus --config.file=deploy/prometheus/prometheus.yml
#     --web.listen-address=127.0.0.1:9090).
# Kubernetes clusters usually discover pods instead (prometheus.io/* pod
# annotations in deploy/k8s); see docs/deploy.md.
global:
  scrape_interval: 15s
  evaluation_interval: 15s

rule_files:
  - alerts.yml

scrape_configs:
  - job_name: vertiplan
    metrics_path: /metrics
    static_configs:
      - targets: ["vertiplan:8080"]
        labels:
          deployment: compose
  - job_name: vertiplan-host
    metrics_path: /metrics
    static_configs:
      - targets: ["127.0.0.1:8080"]
        labels:
          deployment: host
