"""vertiplan_client against the real daemon on 127.0.0.1 (ephemeral port).

VERTIPLAN_DAEMON names the built `vertiplan` executable (ctest sets it)."""

import os
import subprocess
import sys
import time
import unittest
import uuid

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "clients", "python"))

from live_daemon import LiveDaemon  # noqa: E402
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


if __name__ == "__main__":
    unittest.main()
