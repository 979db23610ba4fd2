"""Runs the real `vertiplan serve` on 127.0.0.1 with an ephemeral port.

The daemon logs one JSON object per line; the "listening" line carries the
port. The DDS config is always the loopback-only file of the repository.
"""

import json
import os
import queue
import signal
import subprocess
import threading
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
LOOPBACK_XML = os.path.join(ROOT, "deploy", "config", "cyclonedds-loopback.xml")


def daemon_binary() -> str:
    path = os.environ.get("VERTIPLAN_DAEMON", "")
    if not path or not os.access(path, os.X_OK):
        raise RuntimeError("VERTIPLAN_DAEMON must name the built `vertiplan` "
                           "executable (got %r)" % path)
    return path


class LiveDaemon:
    def __init__(self, *extra, env=None, start_timeout=20.0):
        self.lines = []
        self._q = queue.Queue()
        full_env = dict(os.environ)
        full_env["CYCLONEDDS_URI"] = "file://" + LOOPBACK_XML
        full_env.update(env or {})
        args = [daemon_binary(), "serve", "--listen", "127.0.0.1:0",
                "--log-format", "json", "--log-output", "stdout"] + list(extra)
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, env=full_env)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        self.port = None
        deadline = time.monotonic() + start_timeout
        while self.port is None and time.monotonic() < deadline:
            try:
                line = self._q.get(timeout=0.1)
            except queue.Empty:
                if self.proc.poll() is not None:
                    break
                continue
            try:
                j = json.loads(line)
            except ValueError:
                continue
            if isinstance(j, dict) and j.get("msg") == "listening":
                self.port = int(j["port"])
        if self.port is None:
            self.stop()
            raise RuntimeError("daemon did not report a port; log:\n" +
                               "\n".join(self.lines[-20:]))
        self.url = "http://127.0.0.1:%d" % self.port

    def _read(self):
        for raw in self.proc.stdout:
            line = raw.decode("utf-8", "replace").rstrip("\n")
            self.lines.append(line)
            self._q.put(line)

    def stop(self, timeout=20.0) -> int:
        """SIGTERM, then the exit code (SIGKILL after timeout: returns -9)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._reader.join(timeout=2)
        if self.proc.stdout is not None:
            self.proc.stdout.close()
        return self.proc.returncode

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()
