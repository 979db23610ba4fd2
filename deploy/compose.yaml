# docker compose -f deploy/compose.yaml up --build
# The daemon and a Prometheus scraping it, both published on the host's
# loopback only (127.0.0.1:8080 and 127.0.0.1:9090).
name: vertiplan
services:
  vertiplan:
    build:
      context: ..
      dockerfile: deploy/docker/Dockerfile
    image: vertiplan:0.1.0
    ports:
      - "127.0.0.1:8080:8080"
    environment:
      CYCLONEDDS_URI: file:///etc/vertiplan/cyclonedds.xml
      VERTIPLAN_DDS_ENABLED: "false"
    volumes:
      - vertiplan-state:/var/lib/vertiplan
    # > drain_timeout_s (20 in deploy/docker/vertiplan.json).
    stop_grace_period: 30s
    stop_signal: SIGTERM
    read_only: true
    user: "10001:10001"
    restart: unless-stopped
  prometheus:
    image: prom/prometheus:v2.42.0
    command:
      - --config.file=/etc/prometheus/prometheus.yml
      - --storage.tsdb.path=/prometheus
      - --storage.tsdb.retention.time=7d
    ports:
      - "127.0.0.1:9090:9090"
    volumes:
      - ./prometheus/prometheus.yml:/etc/prometheus/prometheus.yml:ro
      - ./prometheus/alerts.yml:/etc/prometheus/alerts.yml:ro
      - prometheus-data:/prometheus
    depends_on:
      vertiplan:
        condition: service_healthy
    restart: unless-stopped
volumes:
  vertiplan-state: {}
  prometheus-data: {}
