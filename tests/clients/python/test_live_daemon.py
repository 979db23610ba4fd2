"""vertiplan_client against the real daemon on 127.0.0.1 (ephemeral port).

VERTIPLAN_DAEMON names the built `vertiplan` executable (ctest sets it)."""

import json
import os
import subprocess
import sys
import time
import unittest
import uuid

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "clients", "python"))

from live_daemon import ROOT, LiveDaemon  # noqa: E402
from vertiplan_client import Client, VertiplanError  # noqa: E402


def wait_ready(c: Client, limit=10.0) -> bool:
    until = time.monotonic() + limit
    while time.monotonic() < until:
        if c.health("ready"):
            return True
        time.sleep(0.05)
    return False


class LiveDaemonTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.daemon = LiveDaemon("--workers", "1")
        cls.c = Client(cls.daemon.url, timeout=10)

    @classmethod
    def tearDownClass(cls):
        cls.exit_code = cls.daemon.stop()

    def test_health_version_and_missions(self):
        self.assertTrue(self.c.health("live"))
        self.assertTrue(wait_ready(self.c))
        self.assertIsInstance(self.c.version(), dict)
        self.assertIsNotNone(self.c.missions())

    def test_unknown_mission_kind_is_a_problem_with_pointer(self):
        rid = str(uuid.uuid4())
        with self.assertRaises(VertiplanError) as cm:
            self.c.submit({"request_id": rid, "site_id": "VP-A",
                           "vehicle": "ehang184",
                           "mission": {"kind": "no_such_kind"}}, wait=2)
        e = cm.exception
        self.assertIn(e.status, (400, 422))
        self.assertEqual(e.code, "unknown_mission_kind")
        self.assertEqual(e.request_id, rid)
        self.assertIn("/mission/kind", [x.get("pointer") for x in e.errors])

    def test_missing_fields_list_every_pointer(self):
        with self.assertRaises(VertiplanError) as cm:
            self.c.submit({"mission": {}})
        e = cm.exception
        self.assertEqual(e.status, 400)
        pointers = {x.get("pointer") for x in e.errors}
        self.assertTrue({"/site_id", "/vehicle"} <= pointers, pointers)

    def test_unknown_id_is_404_for_status_and_cancel(self):
        for call in (self.c.status, self.c.cancel):
            with self.assertRaises(VertiplanError) as cm:
                call("no-such-plan")
            self.assertEqual((cm.exception.status, cm.exception.code),
                             (404, "not_found"))

    def invalid_count(self) -> float:
        for line in self.c.metrics().splitlines():
            if (line.startswith("vertiplan_requests_total{") and
                    'outcome="invalid"' in line and 'transport="http"' in line):
                return float(line.rsplit(" ", 1)[1])
        return 0.0

    def test_list_and_metrics(self):
        self.assertIsInstance(self.c.list(state="succeeded"), list)
        before = self.invalid_count()
        with self.assertRaises(VertiplanError):
            self.c.submit({"site_id": "VP-A"})
        self.assertEqual(self.invalid_count(), before + 1)
        self.assertIn("# TYPE vertiplan_queue_depth gauge", self.c.metrics())

    def test_cli_exit_codes(self):
        env = dict(os.environ, PYTHONPATH=os.path.join(HERE, "..", "..", "..",
                                                       "clients", "python"))
        r = subprocess.run([sys.executable, "-m", "vertiplan_client", "--url",
                            self.daemon.url, "status", "no-such-plan"],
                           capture_output=True, text=True, env=env, timeout=30)
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertIn("not_found (HTTP 404)", r.stderr)
        env["VERTIPLAN_URL"] = self.daemon.url  # the default --url
        r = subprocess.run([sys.executable, "-m", "vertiplan_client", "--json",
                            "list"], capture_output=True, text=True, env=env,
                           timeout=30)
        self.assertEqual(r.returncode, 0, r.stderr)


def scenario1(request_id: str) -> dict:
    """The shipped cruise_descent example (proto/json/v1/examples)."""
    path = os.path.join(ROOT, "proto", "json", "v1", "examples",
                        "cruise_descent_scenario1.json")
    with open(path) as f:
        req = json.load(f)
    req["request_id"] = request_id
    return req


class LiveSolveTest(unittest.TestCase):
    """A real cruise_descent solve through the daemon."""

    @classmethod
    def setUpClass(cls):
        cls.daemon = LiveDaemon("--workers", "1")
        cls.c = Client(cls.daemon.url, timeout=30)
        assert wait_ready(cls.c)

    @classmethod
    def tearDownClass(cls):
        cls.daemon.stop()

    def test_submit_wait_result_and_idempotent_repeat(self):
        rid = "py-live-" + str(uuid.uuid4())
        req = scenario1(rid)
        job = self.c.submit(req, wait=5)
        updates = []
        job = self.c.wait(job["id"], timeout=300, on_update=updates.append)
        self.assertEqual(job["id"], rid)
        self.assertEqual(job["state"], "succeeded", job.get("error"))
        result = self.c.result(rid)
        self.assertEqual(result["request_id"], rid)
        self.assertEqual(result["status"], "ok", result["message"])
        self.assertTrue(result["certificate"]["passed"])
        # Independent of the solver: the request's boundary conditions and
        # arrival time hold on the returned samples.
        phases = result["trajectory"]["phases"]
        self.assertEqual([p["name"] for p in phases], ["cruise", "descent"])
        fin = req["mission"]["final_state"]
        self.assertAlmostEqual(phases[-1]["t"][-1] - phases[0]["t"][0],
                               req["mission"]["rta_s"], delta=1e-6)
        self.assertAlmostEqual(phases[-1]["x"][-1], fin["x_m"], delta=1.0)
        self.assertAlmostEqual(phases[-1]["z"][-1], fin["z_m"], delta=1.0)
        self.assertAlmostEqual(phases[0]["z"][0], req["mission"]["initial_state"]["z_m"],
                               delta=1.0)
        # The same id and body give the same job, already finished.
        again = self.c.submit(req)
        self.assertEqual((again["id"], again["state"]), (rid, "succeeded"))
        # A changed body under the same id is a conflict.
        req2 = json.loads(json.dumps(req))
        req2["mission"]["rta_s"] = 1600
        with self.assertRaises(VertiplanError) as cm:
            self.c.submit(req2)
        self.assertEqual((cm.exception.status, cm.exception.code), (409, "conflict"))
        self.assertIn(rid, [j["id"] for j in self.c.list(state="succeeded")])

    def test_cancel_while_running(self):
        # A site of its own: no warm start can shorten this solve; the paper
        # mode's two-cycle never converges, so the solve outlasts the cancel
        # (the robust one takes tens of milliseconds).
        req = scenario1("py-cancel-" + str(uuid.uuid4()))
        req["site_id"] = "cancel-site-" + req["request_id"][-8:]
        req["solver"] = {"method": "scp", "mode": "paper",
                         "max_iterations": 10000}
        job = self.c.submit(req)
        self.assertIn(job["state"], ("queued", "running"))
        until = time.monotonic() + 30
        while job["state"] == "queued" and time.monotonic() < until:
            time.sleep(0.02)
            job = self.c.status(job["id"])
        self.assertEqual(job["state"], "running")
        self.c.cancel(job["id"])
        job = self.c.wait(job["id"], timeout=60)
        self.assertEqual(job["state"], "cancelled")

    def test_cli_submit_wait_prints_certified_summary(self):
        env = dict(os.environ, PYTHONPATH=os.path.join(HERE, "..", "..", "..",
                                                       "clients", "python"))
        path = os.path.join(ROOT, "proto", "json", "v1", "examples",
                            "cruise_descent_scenario1.json")
        with open(path) as f:
            req = json.load(f)
        req["request_id"] = "py-cli-" + str(uuid.uuid4())
        r = subprocess.run([sys.executable, "-m", "vertiplan_client", "--url",
                            self.daemon.url, "submit", "-", "--wait",
                            "--timeout", "300"], input=json.dumps(req),
                           capture_output=True, text=True, env=env, timeout=320)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertIn("state       succeeded", r.stdout)
        self.assertIn("certificate passed", r.stdout)
        self.assertIn("duration    1500 s", r.stdout)
        r = subprocess.run([sys.executable, "-m", "vertiplan_client", "--url",
                            self.daemon.url, "--json", "result", req["request_id"]],
                           capture_output=True, text=True, env=env, timeout=30)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(json.loads(r.stdout)["status"], "ok")


if __name__ == "__main__":
    unittest.main()
