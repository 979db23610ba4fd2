# Daemon configuration and the Cyclone DDS XML. Keys of vertiplan.json are
# ServiceConfig's (service/config.h); `vertiplan serve --check-config`
# validates them (tests/deploy checks this file that way).
apiVersion: v1
kind: ConfigMap
metadata:
  name: vertiplan-config
  namespace: vertiplan
  labels:
    app.kubernetes.io/name: vertiplan
data:
  # HTTP tier: stateless replicas behind the vertiplan-http Service.
  vertiplan.json: |
    {
      "listen": "0.0.0.0:8080",
      "workers": 2,
      "http_threads": 8,
      "log_format": "json",
      "log_level": "info",
      "log_output": "stdout",
      "queue_capacity": 32,
      "max_body_bytes": 1048576,
      "max_wait_s": 30,
      "max_solve_s": 120,
      "retry_after_s": 1,
      "drain_timeout_s": 20,
      "job_ttl_s": 600,
      "max_jobs": 10000,
      "warm_start_enabled": true,
      "warm_start_capacity": 32,
      "warm_start_ttl_s": 3600,
      "warm_start_snapshot": false,
      "warm_start_snapshot_path": "/var/lib/vertiplan/warmstart.json"
    }
  # DDS shards: each owns its sites' warm-start cache and snapshots it to
  # its volume, so a restarted shard starts warm.
  vertiplan-dds.json: |
    {
      "listen": "0.0.0.0:8080",
      "workers": 2,
      "http_threads": 8,
      "log_format": "json",
      "log_level": "info",
      "log_output": "stdout",
      "queue_capacity": 32,
      "max_body_bytes": 1048576,
      "max_wait_s": 30,
      "max_solve_s": 120,
      "retry_after_s": 1,
      "drain_timeout_s": 20,
      "job_ttl_s": 600,
      "max_jobs": 10000,
      "warm_start_enabled": true,
      "warm_start_capacity": 32,
      "warm_start_ttl_s": 3600,
      "warm_start_snapshot": true,
      "warm_start_snapshot_path": "/var/lib/vertiplan/warmstart.json"
    }
  # Cyclone DDS 0.10 syntax. Multicast off everywhere; discovery by unicast
  # to every shard pod through the headless Service's per-pod DNS names
  # (one Peer per StatefulSet ordinal; add one when scaling up).
  cyclonedds.xml: |
    <?xml version="1.0" encoding="UTF-8"?>
    <CycloneDDS xmlns="https://cdds.io/config"
                xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
                xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
      <Domain Id="any">
        <General>
          <Interfaces>
            <NetworkInterface name="eth0" multicast="false"/>
          </Interfaces>
          <AllowMulticast>false</AllowMulticast>
        </General>
        <Discovery>
          <ParticipantIndex>auto</ParticipantIndex>
          <MaxAutoParticipantIndex>4</MaxAutoParticipantIndex>
          <Peers>
            <Peer Address="vertiplan-dds-0.vertiplan-dds-peers.vertiplan.svc.cluster.local"/>
            <Peer Address="vertiplan-dds-1.vertiplan-dds-peers.vertiplan.svc.cluster.local"/>
            <Peer Address="vertiplan-dds-2.vertiplan-dds-peers.vertiplan.svc.cluster.local"/>
          </Peers>
        </Discovery>
      </Domain>
    </CycloneDDS>
---
# Static shard map: StatefulSet pod name -> comma-separated sites it owns
# (DDS partitions vp/<site>). Every ordinal needs an entry; no site twice.
apiVersion: v1
kind: ConfigMap
metadata:
  name: vertiplan-dds-shards
  namespace: vertiplan
  labels:
    app.kubernetes.io/name: vertiplan-dds
data:
  vertiplan-dds-0: "VP-MUC,VP-FRA"
  vertiplan-dds-1: "VP-BER,VP-HAM"
  vertiplan-dds-2: "VP-CGN,VP-STR"
