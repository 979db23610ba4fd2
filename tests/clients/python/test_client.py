"""Unit tests of vertiplan_client against a scripted HTTP server on
127.0.0.1 (ephemeral port). The live-daemon tests are in test_live_daemon.py."""

import contextlib
import io
import json
import os
import socket
import sys
import tempfile
import threading
import unittest
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "..",
                                "clients", "python"))

from vertiplan_client import Client, VertiplanError, default_url  # noqa: E402
from vertiplan_client import cli  # noqa: E402


def problem(status, code, detail, errors=()):
    return {"type": "/problems/" + code, "title": code, "status": status,
            "code": code, "detail": detail, "request_id": "rq-1",
            "errors": list(errors)}


RESULT = {
    "request_id": "rq-1", "status": "ok", "message": "converged",
    "trajectory": {"phases": [
        {"name": "cruise", "t": [0, 500, 1000], "x": [0, 1e4, 2e4], "z": [500, 500, 500]},
        {"name": "descent", "t": [1000, 1500], "x": [2e4, 2e4], "z": [500, 0]}]},
    "report": {"iterations": 7, "objective": 1234.5, "energy_j": 5e6},
    "certificate": {"passed": True}, "warm_start": None,
}


class Scripted:
    """routes: {(method, path-prefix): fn(handler) -> (status, headers, body)}"""

    def __init__(self):
        self.routes = {}
        self.log = []
        outer = self

        class H(BaseHTTPRequestHandler):
            def _go(self):
                n = int(self.headers.get("Content-Length") or 0)
                body = self.rfile.read(n) if n else b""
                outer.log.append((self.command, self.path,
                                  self.headers.get("Prefer"), body))
                for (m, prefix), fn in outer.routes.items():
                    if m == self.command and self.path.startswith(prefix):
                        status, headers, payload = fn(self.path, body)
                        break
                else:
                    status, headers, payload = 404, {}, problem(404, "not_found", "no route")
                data = json.dumps(payload).encode()
                self.send_response(status)
                ctype = "application/problem+json" if status >= 400 else "application/json"
                self.send_header("Content-Type", ctype)
                self.send_header("Content-Length", str(len(data)))
                for k, v in headers.items():
                    self.send_header(k, v)
                self.end_headers()
                self.wfile.write(data)

            do_GET = do_POST = do_DELETE = _go

            def log_message(self, *a):
                pass

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), H)
        self.thread = threading.Thread(target=self.server.serve_forever, kwargs={"poll_interval": 0.02},
                                       daemon=True)
        self.thread.start()
        self.url = "http://127.0.0.1:%d" % self.server.server_address[1]

    def close(self):
        self.server.shutdown()
        self.server.server_close()


class ClientTest(unittest.TestCase):
    def setUp(self):
        self.srv = Scripted()
        self.c = Client(self.srv.url, timeout=5)

    def tearDown(self):
        self.srv.close()

    def test_default_url_follows_environment(self):
        old = os.environ.pop("VERTIPLAN_URL", None)
        try:
            self.assertEqual(default_url(), "http://127.0.0.1:8080")
            os.environ["VERTIPLAN_URL"] = "http://127.0.0.1:9"
            self.assertEqual(default_url(), "http://127.0.0.1:9")
            self.assertEqual(Client().url, "http://127.0.0.1:9")
        finally:
            os.environ.pop("VERTIPLAN_URL", None)
            if old is not None:
                os.environ["VERTIPLAN_URL"] = old
        with self.assertRaises(ValueError):
            Client("127.0.0.1:8080")
        with self.assertRaises(ValueError):
            Client("http://127.0.0.1:8080/v1")

    def test_submit_with_wait_sends_prefer(self):
        self.srv.routes[("POST", "/v1/plans")] = lambda p, b: (
            200, {}, {"id": json.loads(b)["request_id"], "state": "succeeded",
                      "result": RESULT})
        job = self.c.submit({"request_id": "rq-1"}, wait=4)
        self.assertEqual(job["state"], "succeeded")
        self.assertEqual(job["result"]["status"], "ok")
        self.assertEqual(self.srv.log[0][2], "wait=4")

    def test_submit_202_keeps_location(self):
        self.srv.routes[("POST", "/v1/plans")] = lambda p, b: (
            202, {"Location": "/v1/plans/a1"}, {"id": "a1", "state": "queued"})
        job = self.c.submit({})
        self.assertEqual(job["_location"], "/v1/plans/a1")
        self.assertIsNone(self.srv.log[0][2])

    def test_problem_surfaces_code_detail_and_pointers(self):
        self.srv.routes[("POST", "/v1/plans")] = lambda p, b: (
            422, {}, problem(422, "infeasible_input", "arrival too early",
                             [{"pointer": "/mission/rta_s", "code": "infeasible_input",
                               "detail": "needs 720 s"}]))
        with self.assertRaises(VertiplanError) as cm:
            self.c.submit({})
        e = cm.exception
        self.assertEqual((e.status, e.code, e.detail), (422, "infeasible_input",
                                                         "arrival too early"))
        self.assertEqual(e.errors[0]["pointer"], "/mission/rta_s")
        self.assertEqual(e.request_id, "rq-1")
        self.assertIn("/mission/rta_s", str(e))

    def test_wait_backs_off_until_terminal(self):
        polls = []

        def get(path, body):
            polls.append(path)
            n = len(polls)
            if n < 4:
                return 200, {}, {"id": "j", "state": "running",
                                 "progress": {"iteration": n, "objective": 10.0 / n}}
            return 200, {}, {"id": "j", "state": "succeeded", "result": RESULT}

        self.srv.routes[("GET", "/v1/plans/")] = get
        seen = []
        job = self.c.wait("j", initial_interval=0.01, max_interval=0.02,
                          on_update=seen.append)
        self.assertEqual(job["state"], "succeeded")
        self.assertEqual(len(polls), 4)
        self.assertEqual([s["state"] for s in seen],
                         ["running"] * 3 + ["succeeded"])
        self.assertEqual(seen[2]["progress"]["iteration"], 3)

    def test_wait_retries_503_then_times_out(self):
        calls = []

        def get(path, body):
            calls.append(path)
            if len(calls) == 1:
                return 503, {"Retry-After": "0"}, problem(503, "draining", "draining")
            return 200, {}, {"id": "j", "state": "queued"}

        self.srv.routes[("GET", "/v1/plans/")] = get
        with self.assertRaises(VertiplanError) as cm:
            self.c.wait("j", timeout=0.3, initial_interval=0.01, max_interval=0.05)
        self.assertEqual(cm.exception.code, "client_timeout")
        self.assertGreaterEqual(len(calls), 3)

    def test_cancel_status_result_and_list(self):
        self.srv.routes[("DELETE", "/v1/plans/")] = lambda p, b: (
            202, {}, {"id": p.rsplit("/", 1)[1], "state": "cancelled"})
        self.srv.routes[("GET", "/v1/plans/")] = lambda p, b: (
            200, {}, {"id": "x", "state": "succeeded", "result": RESULT})
        self.srv.routes[("GET", "/v1/plans?")] = lambda p, b: (
            200, {}, {"jobs": [{"id": "a", "state": "queued"}]})
        self.assertEqual(self.c.cancel("x")["state"], "cancelled")
        self.assertEqual(self.c.result("x")["report"]["iterations"], 7)
        self.assertEqual(self.c.list(site="VP-A")[0]["id"], "a")
        self.assertIn(("GET", "/v1/plans?site=VP-A"),
                      [(m, p) for m, p, _, _ in self.srv.log])

    def test_bad_job_is_bad_response(self):
        self.srv.routes[("GET", "/v1/plans/")] = lambda p, b: (
            200, {}, {"id": "x", "state": "sleeping"})
        with self.assertRaises(VertiplanError) as cm:
            self.c.status("x")
        self.assertEqual((cm.exception.code, cm.exception.status), ("bad_response", 0))

    def test_unreachable_is_transport(self):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
        s.close()
        with self.assertRaises(VertiplanError) as cm:
            Client("http://127.0.0.1:%d" % port, timeout=2).status("x")
        self.assertEqual((cm.exception.code, cm.exception.status), ("transport", 0))


class CliTest(unittest.TestCase):
    def setUp(self):
        self.srv = Scripted()
        self.tmp = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.srv.close()
        self.tmp.cleanup()

    def run_cli(self, *argv):
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = cli.main(["--url", self.srv.url] + list(argv))
        return rc, out.getvalue(), err.getvalue()

    def test_submit_wait_prints_summary(self):
        self.srv.routes[("POST", "/v1/plans")] = lambda p, b: (
            202, {"Location": "/v1/plans/p1"}, {"id": "p1", "state": "queued"})
        self.srv.routes[("GET", "/v1/plans/")] = lambda p, b: (
            200, {}, {"id": "p1", "state": "succeeded", "result": RESULT})
        path = os.path.join(self.tmp.name, "req.json")
        with open(path, "w") as f:
            json.dump({"site_id": "VP-A"}, f)
        rc, out, err = self.run_cli("submit", path, "--wait")
        self.assertEqual(rc, 0, err)
        self.assertIn("certificate passed", out)
        self.assertIn("duration    1500 s", out)
        self.assertIn("energy      5000 kJ", out)

    def test_status_json_and_daemon_error_exit_codes(self):
        self.srv.routes[("GET", "/v1/plans/")] = lambda p, b: (
            404, {}, problem(404, "not_found", "no plan"))
        rc, out, err = self.run_cli("status", "nope")
        self.assertEqual(rc, cli.EXIT_DAEMON)
        self.assertIn("not_found (HTTP 404): no plan", err)
        rc, _, _ = self.run_cli("submit", os.path.join(self.tmp.name, "absent"))
        self.assertEqual(rc, cli.EXIT_USAGE)

    def test_result_writes_out_file(self):
        self.srv.routes[("GET", "/v1/plans/")] = lambda p, b: (
            200, {}, {"id": "p1", "state": "succeeded", "result": RESULT})
        out_path = os.path.join(self.tmp.name, "r.json")
        rc, out, _ = self.run_cli("--json", "result", "p1", "--out", out_path)
        self.assertEqual(rc, 0)
        with open(out_path) as f:
            self.assertEqual(json.load(f)["status"], "ok")
        self.assertEqual(json.loads(out)["request_id"], "rq-1")


if __name__ == "__main__":
    unittest.main()
