"""A real Prometheus (Debian package `prometheus`) scrapes a running daemon
on loopback; the test reads vertiplan_requests_total back through
Prometheus' HTTP API and compares it with what it sent.

Both processes bind 127.0.0.1 only; Prometheus uses a free port, a
temporary storage directory and a 1 s scrape interval; every wait is
bounded. VERTIPLAN_DAEMON names the daemon executable."""

import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import unittest
import urllib.parse
import urllib.request
import uuid

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "clients", "python"))
sys.path.insert(0, os.path.join(ROOT, "clients", "python"))
from live_daemon import LiveDaemon  # noqa: E402
from vertiplan_client import Client, VertiplanError  # noqa: E402

QUERY = 'vertiplan_requests_total{job="vertiplan",transport="http",outcome="invalid"}'


def free_port() -> int:
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Prometheus:
    def __init__(self, target: str, tmp: str):
        binary = shutil.which("prometheus")
        if binary is None:
            raise RuntimeError("prometheus not installed (scripts/install-deps.sh)")
        cfg = os.path.join(tmp, "prometheus.yml")
        with open(cfg, "w") as f:
            f.write("global:\n  scrape_interval: 1s\n  scrape_timeout: 1s\n"
                    "scrape_configs:\n  - job_name: vertiplan\n"
                    "    static_configs:\n      - targets: ['%s']\n" % target)
        self.log = open(os.path.join(tmp, "prometheus.log"), "w+")
        for _ in range(3):  # the free port may be taken in between
            self.port = free_port()
            self.proc = subprocess.Popen(
                [binary, "--config.file=" + cfg,
                 "--storage.tsdb.path=" + os.path.join(tmp, "data"),
                 "--web.listen-address=127.0.0.1:%d" % self.port,
                 "--log.level=warn"],
                stdout=self.log, stderr=subprocess.STDOUT)
            if self._wait_ready(20.0):
                return
            self.stop()
        raise RuntimeError("prometheus did not become ready:\n" + self.log_text())

    def _wait_ready(self, limit: float) -> bool:
        until = time.monotonic() + limit
        while time.monotonic() < until:
            if self.proc.poll() is not None:
                return False
            try:
                with urllib.request.urlopen("http://127.0.0.1:%d/-/ready" % self.port,
                                            timeout=1) as r:
                    if r.status == 200:
                        return True
            except OSError:
                pass
            time.sleep(0.1)
        return False

    def query(self, promql: str):
        url = "http://127.0.0.1:%d/api/v1/query?%s" % (
            self.port, urllib.parse.urlencode({"query": promql}))
        with urllib.request.urlopen(url, timeout=5) as r:
            body = json.load(r)
        assert body["status"] == "success", body
        return body["data"]["result"]

    def wait_for_value(self, promql: str, want: float, limit: float = 30.0):
        """The query's single sample once it equals want (bounded)."""
        until = time.monotonic() + limit
        last = None
        while time.monotonic() < until:
            last = self.query(promql)
            if len(last) == 1 and float(last[0]["value"][1]) == want:
                return last[0]
            time.sleep(0.25)
        raise AssertionError("%s never reached %g; last %r" % (promql, want, last))

    def log_text(self) -> str:
        self.log.flush()
        self.log.seek(0)
        return self.log.read()[-3000:]

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


def send_invalid(c: Client, n: int) -> None:
    for _ in range(n):
        try:
            c.submit({"request_id": str(uuid.uuid4()), "site_id": "VP-A",
                      "vehicle": "ehang184", "mission": {"kind": "no_such_kind"}})
        except VertiplanError as e:
            assert e.status in (400, 422), e
        else:
            raise AssertionError("an unknown mission kind was accepted")


class PrometheusScrape(unittest.TestCase):
    def test_requests_total_read_back_through_prometheus(self):
        with tempfile.TemporaryDirectory() as tmp, LiveDaemon("--workers", "1") as d:
            c = Client(d.url, timeout=10)
            send_invalid(c, 3)
            prom = Prometheus("127.0.0.1:%d" % d.port, tmp)
            try:
                up = prom.wait_for_value('up{job="vertiplan"}', 1.0)
                self.assertEqual(up["metric"]["instance"], "127.0.0.1:%d" % d.port)
                sample = prom.wait_for_value(QUERY, 3.0)
                self.assertEqual(sample["metric"]["__name__"], "vertiplan_requests_total")
                # Later scrapes follow the live counter.
                send_invalid(c, 2)
                prom.wait_for_value(QUERY, 5.0)
                # And agree with the daemon's own exposition.
                text = c.metrics()
                line = [l for l in text.splitlines()
                        if l.startswith("vertiplan_requests_total{")
                        and 'outcome="invalid"' in l and 'transport="http"' in l]
                self.assertEqual(len(line), 1, line)
                self.assertEqual(float(line[0].rsplit(" ", 1)[1]), 5.0)
                # A real solve shows up as a succeeded request and one
                # observation of the solve-time histogram.
                with open(os.path.join(ROOT, "proto", "json", "v1", "examples",
                                       "cruise_descent_scenario1.json")) as f:
                    req = json.load(f)
                req["request_id"] = "prom-" + str(uuid.uuid4())
                job = c.wait(c.submit(req, wait=5)["id"], timeout=120)
                self.assertEqual(job["state"], "succeeded")
                prom.wait_for_value('vertiplan_requests_total{job="vertiplan",'
                                    'transport="http",outcome="succeeded"}', 1.0)
                prom.wait_for_value('vertiplan_solve_duration_seconds_count{'
                                    'job="vertiplan",mission="cruise_descent"}', 1.0)
                rejected = prom.query('sum(vertiplan_rejected_total{job="vertiplan"})')
                self.assertEqual(len(rejected), 1)
                self.assertGreaterEqual(float(rejected[0]["value"][1]), 3.0)
            finally:
                prom.stop()
            self.assertEqual(prom.proc.returncode, 0, prom.log_text())
            prom.log.close()


if __name__ == "__main__":
    unittest.main()
