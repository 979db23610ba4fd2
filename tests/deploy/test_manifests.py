"""Checks the deployment files against each other and against the daemon.

No Docker engine or cluster is available, so this parses and cross-checks
what can be checked: YAML, Kubernetes object references, probe paths and
ports (asked of a live daemon on 127.0.0.1), grace period vs drain timeout,
the daemon configs (`vertiplan serve --check-config`), the Cyclone DDS XML,
Prometheus files (promtool), the systemd unit (systemd-analyze verify) and
the Dockerfile's runtime-package step. VERTIPLAN_DAEMON names the daemon.
"""

import glob
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest
import urllib.error
import urllib.request
import xml.etree.ElementTree as ET

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
DEPLOY = os.path.join(ROOT, "deploy")
sys.path.insert(0, os.path.join(ROOT, "tests", "clients", "python"))
from live_daemon import LiveDaemon, daemon_binary  # noqa: E402

CDDS = "{https://cdds.io/config}"


def load_all(path):
    with open(path) as f:
        return [d for d in yaml.safe_load_all(f) if d is not None]


def k8s_objects():
    objs = []
    for path in sorted(glob.glob(os.path.join(DEPLOY, "k8s", "*.yaml"))):
        if os.path.basename(path) == "kustomization.yaml":
            continue
        for d in load_all(path):
            d["_file"] = os.path.basename(path)
            objs.append(d)
    return objs


def read(path):
    with open(path) as f:
        return f.read()


def cpu_cores(q):
    q = str(q)
    return float(q[:-1]) / 1000.0 if q.endswith("m") else float(q)


def matches(selector, labels):
    return all(labels.get(k) == v for k, v in selector.items())


def http_get(url, timeout=5):
    try:
        with urllib.request.urlopen(url, timeout=timeout) as r:
            return r.status, r.read().decode()
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode()


def check_config_file(path):
    r = subprocess.run([daemon_binary(), "serve", "--config", path,
                        "--check-config"], capture_output=True, text=True,
                       timeout=30)
    return r.returncode, r.stdout + r.stderr


class Manifests(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.objs = k8s_objects()
        cls.by_kind = {}
        for o in cls.objs:
            cls.by_kind.setdefault(o["kind"], {})[o["metadata"]["name"]] = o
        cls.workloads = list(cls.by_kind.get("Deployment", {}).values()) + \
            list(cls.by_kind.get("StatefulSet", {}).values())
        cls.daemon = LiveDaemon("--workers", "1")

    @classmethod
    def tearDownClass(cls):
        cls.daemon.stop()

    # -- helpers -------------------------------------------------------------
    def configmap_key(self, name, key):
        cm = self.by_kind.get("ConfigMap", {}).get(name)
        self.assertIsNotNone(cm, "ConfigMap %s" % name)
        self.assertIn(key, cm["data"], "ConfigMap %s key %s" % (name, key))
        return cm["data"][key]

    def mounted_file(self, pod_spec, container, path):
        """The ConfigMap (name, key) a container sees at path, or None."""
        vols = {v["name"]: v for v in pod_spec.get("volumes", [])}
        for m in container.get("volumeMounts", []):
            mp = m["mountPath"].rstrip("/") + "/"
            if not path.startswith(mp):
                continue
            v = vols[m["name"]]
            if "configMap" not in v:
                continue
            rel = path[len(mp):]
            items = v["configMap"].get("items")
            if items is None:
                return v["configMap"]["name"], rel
            for it in items:
                if it["path"] == rel:
                    return v["configMap"]["name"], it["key"]
        return None

    def daemon_config_of(self, pod_spec, container):
        argv = container.get("command", []) + container.get("args", [])
        text = " ".join(argv)
        m = re.search(r"--config[ =](\S+)", text)
        self.assertIsNotNone(m, "%s passes --config" % container["name"])
        src = self.mounted_file(pod_spec, container, m.group(1))
        self.assertIsNotNone(src, "config %s is mounted" % m.group(1))
        return json.loads(self.configmap_key(*src))

    # -- tests ---------------------------------------------------------------
    def test_every_yaml_parses_and_kustomization_lists_all(self):
        kus = load_all(os.path.join(DEPLOY, "k8s", "kustomization.yaml"))[0]
        files = {os.path.basename(p) for p in
                 glob.glob(os.path.join(DEPLOY, "k8s", "*.yaml"))}
        self.assertEqual(set(kus["resources"]), files - {"kustomization.yaml"})
        for path in [os.path.join(DEPLOY, "compose.yaml")] + \
                glob.glob(os.path.join(DEPLOY, "prometheus", "*.yml")):
            self.assertTrue(load_all(path), path)
        for o in self.objs:
            if o["kind"] != "Namespace":
                self.assertEqual(o["metadata"].get("namespace", kus["namespace"]),
                                 kus["namespace"], o["metadata"]["name"])

    def test_workloads_probe_real_daemon_routes_on_their_port(self):
        self.assertEqual(len(self.workloads), 2)
        for w in self.workloads:
            spec = w["spec"]["template"]["spec"]
            labels = w["spec"]["template"]["metadata"]["labels"]
            self.assertTrue(matches(w["spec"]["selector"]["matchLabels"], labels))
            for c in spec["containers"]:
                cfg = self.daemon_config_of(spec, c)
                listen_port = int(cfg["listen"].rsplit(":", 1)[1])
                ports = {p["name"]: p["containerPort"] for p in c["ports"]}
                self.assertEqual(ports["http"], listen_port)
                want = {"startupProbe": "/health/live",
                        "livenessProbe": "/health/live",
                        "readinessProbe": "/health/ready"}
                for probe, path in want.items():
                    get = c[probe]["httpGet"]
                    self.assertEqual(get["path"], path, (w["metadata"]["name"], probe))
                    port = get["port"]
                    port = ports[port] if isinstance(port, str) else port
                    self.assertEqual(port, listen_port)
                    status, _ = http_get(self.daemon.url + get["path"])
                    self.assertEqual(status, 200, "daemon answers %s" % path)

    def test_grace_period_exceeds_drain_plus_prestop(self):
        for w in self.workloads:
            spec = w["spec"]["template"]["spec"]
            for c in spec["containers"]:
                drain = float(self.daemon_config_of(spec, c)["drain_timeout_s"])
                pre = c.get("lifecycle", {}).get("preStop", {}).get("exec", {})
                sleep = float(pre["command"][1]) if pre.get("command", [""])[0] == "sleep" else 0.0
                self.assertGreater(spec["terminationGracePeriodSeconds"], drain + sleep,
                                   w["metadata"]["name"])

    def test_resources_match_workers_and_pods_run_as_10001(self):
        for w in self.workloads:
            spec = w["spec"]["template"]["spec"]
            self.assertEqual(spec["securityContext"]["runAsUser"], 10001)
            self.assertTrue(spec["securityContext"]["runAsNonRoot"])
            for c in spec["containers"]:
                workers = self.daemon_config_of(spec, c)["workers"]
                self.assertGreater(workers, 0, "pin workers: cores are not the pod's")
                req = c["resources"]["requests"]
                self.assertEqual(cpu_cores(req["cpu"]), workers)
                self.assertGreaterEqual(cpu_cores(c["resources"]["limits"]["cpu"]), workers)

    def test_daemon_configs_pass_check_config(self):
        with tempfile.TemporaryDirectory() as tmp:
            for cm in self.by_kind["ConfigMap"].values():
                for key, text in cm["data"].items():
                    if not key.endswith(".json"):
                        continue
                    path = os.path.join(tmp, key)
                    with open(path, "w") as f:
                        f.write(text)
                    rc, out = check_config_file(path)
                    self.assertEqual(rc, 0, "%s: %s" % (key, out))
        for path in (os.path.join(DEPLOY, "docker", "vertiplan.json"),
                     os.path.join(DEPLOY, "systemd", "vertiplan.json")):
            rc, out = check_config_file(path)
            self.assertEqual(rc, 0, "%s: %s" % (path, out))
        # The check is real: a misspelt key fails.
        with tempfile.NamedTemporaryFile("w", suffix=".json") as f:
            f.write('{"queue_capacty": 3}')
            f.flush()
            self.assertNotEqual(check_config_file(f.name)[0], 0)

    def test_services_pdbs_and_hpa_reference_real_objects(self):
        pods = [(w, w["spec"]["template"]) for w in self.workloads]
        for s in self.by_kind["Service"].values():
            hits = [(w, t) for w, t in pods if matches(s["spec"]["selector"],
                                                       t["metadata"]["labels"])]
            self.assertEqual(len(hits), 1, s["metadata"]["name"])
            names = {p["name"] for c in hits[0][1]["spec"]["containers"]
                     for p in c["ports"]}
            for p in s["spec"]["ports"]:
                tp = p.get("targetPort", p["name"])
                if isinstance(tp, str):
                    self.assertIn(tp, names)
        sts = self.by_kind["StatefulSet"]["vertiplan-dds"]
        headless = self.by_kind["Service"][sts["spec"]["serviceName"]]
        self.assertEqual(headless["spec"]["clusterIP"], "None")
        self.assertTrue(headless["spec"].get("publishNotReadyAddresses"))
        for pdb in self.by_kind["PodDisruptionBudget"].values():
            self.assertEqual(pdb["spec"]["maxUnavailable"], 1)
            self.assertEqual(sum(matches(pdb["spec"]["selector"]["matchLabels"],
                                         t["metadata"]["labels"]) for _, t in pods), 1)
        hpa = self.by_kind["HorizontalPodAutoscaler"]["vertiplan-http"]
        ref = hpa["spec"]["scaleTargetRef"]
        self.assertIn(ref["name"], self.by_kind[ref["kind"]])
        kinds = set()
        for m in hpa["spec"]["metrics"]:
            if m["type"] == "Resource":
                kinds.add(("Resource", m["resource"]["name"]))
            elif m["type"] == "Pods":
                kinds.add(("Pods", m["pods"]["metric"]["name"]))
        self.assertIn(("Resource", "cpu"), kinds)
        self.assertIn(("Pods", "vertiplan_queue_depth"), kinds)
        status, text = http_get(self.daemon.url + "/metrics")
        self.assertEqual(status, 200)
        self.assertRegex(text, r"(?m)^vertiplan_queue_depth(\{[^}]*\})? ")

    def check_dds_xml(self, text, where):
        # Well-formed by xmllint (the 0.10 XSD is not available offline).
        r = subprocess.run(["xmllint", "--noout", "-"], input=text,
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, where + ": " + r.stderr)
        root = ET.fromstring(text.encode())
        self.assertEqual(root.tag, CDDS + "CycloneDDS", where)
        dom = root.find(CDDS + "Domain")
        self.assertIsNotNone(dom, where)
        self.assertEqual(dom.findtext(CDDS + "General/" + CDDS + "AllowMulticast").strip(),
                         "false", where)
        nics = dom.findall(CDDS + "General/" + CDDS + "Interfaces/" + CDDS + "NetworkInterface")
        self.assertEqual(len(nics), 1, where)
        self.assertEqual(nics[0].get("multicast"), "false", where)
        self.assertTrue(nics[0].get("name") or nics[0].get("address"), where)
        self.assertIsNone(root.find(".//" + CDDS + "NetworkInterfaceAddress"), where)
        self.assertIsNotNone(dom.find(CDDS + "Discovery/" + CDDS + "ParticipantIndex"), where)
        # The daemon's own guard (service/dds/loopback_config.cc) uses these.
        self.assertRegex(text, r"<AllowMulticast>\s*false\s*</AllowMulticast>")
        self.assertRegex(text, r"<NetworkInterface\s[^>]*(address|name)\s*=")
        return [p.get("Address") for p in dom.findall(
            CDDS + "Discovery/" + CDDS + "Peers/" + CDDS + "Peer")]

    def test_dds_xml_unicast_peer_per_shard_pod_multicast_off(self):
        sts = self.by_kind["StatefulSet"]["vertiplan-dds"]
        ns = sts["metadata"]["namespace"]
        svc = sts["spec"]["serviceName"]
        n = sts["spec"]["replicas"]
        peers = self.check_dds_xml(self.configmap_key("vertiplan-config", "cyclonedds.xml"),
                                   "configmap cyclonedds.xml")
        want = ["%s-%d.%s.%s.svc.cluster.local" % (sts["metadata"]["name"], i, svc, ns)
                for i in range(n)]
        self.assertEqual(peers, want)
        loop = read(os.path.join(DEPLOY, "config", "cyclonedds-loopback.xml"))
        self.assertEqual(self.check_dds_xml(loop, "cyclonedds-loopback.xml"), ["127.0.0.1"])
        for w in self.workloads:
            spec = w["spec"]["template"]["spec"]
            for c in spec["containers"]:
                env = {e["name"]: e.get("value") for e in c.get("env", [])}
                uri = env["CYCLONEDDS_URI"]
                self.assertTrue(uri.startswith("file://"))
                self.assertEqual(self.mounted_file(spec, c, uri[7:]),
                                 ("vertiplan-config", "cyclonedds.xml"))

    def test_shard_map_covers_every_ordinal_once(self):
        sts = self.by_kind["StatefulSet"]["vertiplan-dds"]
        shards = self.by_kind["ConfigMap"]["vertiplan-dds-shards"]["data"]
        names = {"%s-%d" % (sts["metadata"]["name"], i) for i in range(sts["spec"]["replicas"])}
        self.assertEqual(set(shards), names)
        seen = []
        for sites in shards.values():
            parts = sites.split(",")
            self.assertTrue(all(re.fullmatch(r"[A-Za-z0-9._:-]{1,64}", s) for s in parts), sites)
            seen += parts
        self.assertEqual(len(seen), len(set(seen)), "a site is on two shards")
        c = sts["spec"]["template"]["spec"]["containers"][0]
        script = " ".join(c["args"])
        self.assertIn("VERTIPLAN_DDS_SITES", script)
        self.assertIn("exec /usr/local/bin/vertiplan serve", script)
        mount = [m for m in c["volumeMounts"] if m["name"] == "shards"][0]["mountPath"]
        self.assertIn(mount + "/${POD_NAME}", script)
        env = {e["name"]: e for e in c["env"]}
        self.assertEqual(env["VERTIPLAN_DDS_ENABLED"]["value"], "true")
        self.assertEqual(env["VERTIPLAN_DDS_INSTANCE_ID"]["value"], "$(POD_NAME)")
        self.assertEqual(env["POD_NAME"]["valueFrom"]["fieldRef"]["fieldPath"], "metadata.name")
        # The shell step as the pod runs it, with a stand-in for the daemon.
        with tempfile.TemporaryDirectory() as tmp:
            os.makedirs(os.path.join(tmp, "shards"))
            for k, v in shards.items():
                with open(os.path.join(tmp, "shards", k), "w") as f:
                    f.write(v)
            step = script.replace(mount, os.path.join(tmp, "shards")).replace(
                "exec /usr/local/bin/vertiplan serve", "exec printenv VERTIPLAN_DDS_SITES #")
            pod = sts["metadata"]["name"] + "-1"
            r = subprocess.run(["/bin/sh", "-c", step], capture_output=True, text=True,
                               env={"POD_NAME": pod, "PATH": os.environ["PATH"]})
            self.assertEqual(r.stdout.strip(), shards[pod], r.stderr)

    def test_compose_publishes_loopback_only_and_scrapes_the_daemon(self):
        compose = load_all(os.path.join(DEPLOY, "compose.yaml"))[0]
        svcs = compose["services"]
        self.assertEqual(set(svcs), {"vertiplan", "prometheus"})
        for s in svcs.values():
            for p in s.get("ports", []):
                self.assertTrue(str(p).startswith("127.0.0.1:"), p)
        drain = json.loads(read(os.path.join(DEPLOY, "docker", "vertiplan.json")))["drain_timeout_s"]
        self.assertGreater(int(svcs["vertiplan"]["stop_grace_period"].rstrip("s")), drain)
        self.assertEqual(svcs["vertiplan"]["user"], "10001:10001")
        prom = load_all(os.path.join(DEPLOY, "prometheus", "prometheus.yml"))[0]
        targets = [t for sc in prom["scrape_configs"] for g in sc["static_configs"]
                   for t in g["targets"]]
        self.assertIn("vertiplan:8080", targets)
        self.assertEqual(int(svcs["vertiplan"]["ports"][0].rsplit(":", 1)[1]), 8080)

    def test_promtool_accepts_config_and_rules(self):
        for args in (["check", "config", "prometheus.yml"], ["check", "rules", "alerts.yml"]):
            r = subprocess.run(["promtool"] + args, cwd=os.path.join(DEPLOY, "prometheus"),
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        rules = load_all(os.path.join(DEPLOY, "prometheus", "alerts.yml"))[0]
        # Families without samples yet are not exposed, so take the names
        # the daemon registers (service/metrics.cc) plus what it serves.
        _, text = http_get(self.daemon.url + "/metrics")
        exposed = set(re.findall(r"(?m)^# TYPE (\S+)", text))
        with open(os.path.join(ROOT, "service", "metrics.cc")) as f:
            exposed |= set(re.findall(r'\.Name\("(vertiplan_[a-z_]+)"\)', f.read()))
        for g in rules["groups"]:
            for rule in g["rules"]:
                for name in re.findall(r"\b(vertiplan_[a-z_]+)", rule["expr"]):
                    base = re.sub(r"_(bucket|sum|count)$", "", name)
                    self.assertIn(base, exposed, rule["alert"])

    def test_dockerfile_shape_and_runtime_package_step(self):
        text = read(os.path.join(DEPLOY, "docker", "Dockerfile"))
        froms = re.findall(r"(?m)^FROM (\S+)(?: AS (\S+))?", text)
        self.assertEqual(froms, [("debian:bookworm", "build"),
                                 ("debian:bookworm-slim", "runtime")])
        self.assertIn("COPY scripts/install-deps.sh", text)
        self.assertRegex(text, r"RUN /src/scripts/install-deps.sh")
        self.assertRegex(text, r"(?m)^USER 10001:10001$")
        ep = re.search(r"(?m)^ENTRYPOINT (.+)$", text).group(1)
        self.assertEqual(json.loads(ep), ["/usr/local/bin/vertiplan"])  # exec form
        hc = re.search(r"(?ms)^HEALTHCHECK .*?CMD (\[.*?\])$", text).group(1)
        self.assertIn("http://127.0.0.1:8080/health/live", json.loads(hc))
        cfg = json.loads(read(os.path.join(DEPLOY, "docker", "vertiplan.json")))
        self.assertIn("EXPOSE %s" % cfg["listen"].rsplit(":", 1)[1], text)
        cmd = json.loads(re.search(r"(?m)^CMD (\[.+\])$", text).group(1))
        self.assertEqual(cmd[:3], ["serve", "--config", "/etc/vertiplan/vertiplan.json"])
        # The build stage configures exactly like scripts/run.sh.
        def cmake_flags(t):
            i = t.find("cmake -S .")
            self.assertGreaterEqual(i, 0, "cmake configure line")
            line = re.split(r"(?<!\\)\n", t[i:], maxsplit=1)[0]
            return sorted(re.findall(r"-D[A-Z_]+=\S+|-G \S+", line))
        run_sh = read(os.path.join(ROOT, "scripts", "run.sh"))
        self.assertEqual(cmake_flags(text), cmake_flags(run_sh))
        # The build stage's package step, run on the binary built here.
        r = subprocess.run([os.path.join(DEPLOY, "docker", "runtime-packages.sh"),
                            daemon_binary()], capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        pkgs = r.stdout.split()
        for p in ("libcpp-httplib0.11", "libprometheus-cpp-core1.0", "libstdc++6"):
            self.assertIn(p, pkgs)

    def test_systemd_unit_verifies_and_outlasts_drain(self):
        unit = read(os.path.join(DEPLOY, "systemd", "vertiplan.service"))
        drain = json.loads(read(os.path.join(DEPLOY, "systemd", "vertiplan.json")))["drain_timeout_s"]
        self.assertGreater(int(re.search(r"(?m)^TimeoutStopSec=(\d+)", unit).group(1)), drain)
        self.assertRegex(unit, r"(?m)^Environment=CYCLONEDDS_URI=file://")
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "vertiplan.service")
            with open(path, "w") as f:
                f.write(unit.replace("/usr/local/bin/vertiplan", daemon_binary()))
            r = subprocess.run(["systemd-analyze", "verify", path],
                               capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)


if __name__ == "__main__":
    unittest.main()
