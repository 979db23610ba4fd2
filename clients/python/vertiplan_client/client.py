"""HTTP client for the vertiplan daemon: submit, poll with backoff, cancel."""

import json
import os
import time
import urllib.error
import urllib.parse
import urllib.request
from typing import Any, Callable, Dict, List, Optional

DEFAULT_URL = "http://127.0.0.1:8080"
TERMINAL_STATES = frozenset({"succeeded", "failed", "cancelled", "expired"})


def default_url() -> str:
    """$VERTIPLAN_URL when set and non-empty, else http://127.0.0.1:8080."""
    return os.environ.get("VERTIPLAN_URL") or DEFAULT_URL


class VertiplanError(Exception):
    """A call failed.

    status > 0: the daemon answered with an RFC 9457 problem; code, detail,
    request_id and errors ([{pointer, code, detail}]) come from it.
    status == 0: no usable answer; code is "transport", "bad_response" or
    "client_timeout".
    """

    def __init__(self, code: str, detail: str, status: int = 0,
                 request_id: str = "", errors: Optional[List[dict]] = None,
                 retry_after: Optional[float] = None,
                 problem: Optional[dict] = None):
        self.code = code
        self.detail = detail
        self.status = status
        self.request_id = request_id
        self.errors = errors or []
        self.retry_after = retry_after
        self.problem = problem
        super().__init__(str(self))

    def __str__(self) -> str:
        text = self.code
        if self.status:
            text += " (HTTP %d)" % self.status
        if self.detail:
            text += ": " + self.detail
        for e in self.errors:
            text += "\n  %s: %s - %s" % (e.get("pointer", "/"), e.get("code", ""),
                                          e.get("detail", ""))
        return text

    @classmethod
    def from_response(cls, status: int, body: bytes,
                      retry_after: Optional[str]) -> "VertiplanError":
        after = None
        if retry_after is not None:
            try:
                after = float(retry_after)
            except ValueError:
                after = None
        try:
            problem = json.loads(body.decode("utf-8"))
        except (ValueError, UnicodeDecodeError):
            problem = None
        if isinstance(problem, dict) and "code" in problem:
            errors = problem.get("errors")
            return cls(str(problem.get("code")), str(problem.get("detail", "")),
                       status, str(problem.get("request_id", "")),
                       errors if isinstance(errors, list) else [], after,
                       problem)
        return cls("http_%d" % status, body[:200].decode("utf-8", "replace"),
                   status, retry_after=after)


class Client:
    """One daemon. Every method returns the daemon's JSON as dicts."""

    def __init__(self, url: Optional[str] = None, timeout: float = 30.0):
        url = (url or default_url()).rstrip("/")
        parts = urllib.parse.urlsplit(url)
        if parts.scheme not in ("http", "https") or not parts.netloc:
            raise ValueError("url: must be http(s)://host[:port], got %r" % url)
        if parts.path not in ("", "/"):
            raise ValueError("url: must not carry a path, got %r" % url)
        self.url = url
        self.timeout = timeout

    # -- transport -----------------------------------------------------------
    def _call(self, method: str, path: str, body: Optional[Any] = None,
              headers: Optional[Dict[str, str]] = None,
              timeout: Optional[float] = None):
        data = None
        hdrs = {"Accept": "application/json",
                "User-Agent": "vertiplan-client-python/1"}
        if body is not None:
            data = json.dumps(body).encode("utf-8")
            hdrs["Content-Type"] = "application/json"
        hdrs.update(headers or {})
        req = urllib.request.Request(self.url + path, data=data, method=method,
                                     headers=hdrs)
        try:
            with urllib.request.urlopen(req, timeout=timeout or self.timeout) as r:
                return r.status, dict(r.headers.items()), r.read()
        except urllib.error.HTTPError as e:
            raise VertiplanError.from_response(
                e.code, e.read(), e.headers.get("Retry-After")) from None
        except (urllib.error.URLError, OSError) as e:
            reason = getattr(e, "reason", e)
            raise VertiplanError("transport", "cannot reach %s: %s" %
                                 (self.url, reason)) from None

    def _json(self, method: str, path: str, **kw) -> Any:
        status, headers, raw = self._call(method, path, **kw)
        try:
            return json.loads(raw.decode("utf-8")) if raw else None
        except ValueError:
            raise VertiplanError("bad_response", "HTTP %d body is not JSON" %
                                 status) from None

    @staticmethod
    def _check_job(job: Any) -> dict:
        if not isinstance(job, dict) or not isinstance(job.get("id"), str):
            raise VertiplanError("bad_response", "job without a string id")
        state = job.get("state", job.get("status"))
        if state not in TERMINAL_STATES | {"queued", "running"}:
            raise VertiplanError("bad_response", "job %s has unknown state %r"
                                 % (job["id"], state))
        job.setdefault("state", state)
        return job

    # -- API -----------------------------------------------------------------
    def submit(self, request: dict, wait: int = 0) -> dict:
        """POST /v1/plans. wait > 0 sends Prefer: wait=N: the daemon answers
        with the finished job if it finishes in time, else the queued one."""
        if wait < 0:
            raise ValueError("wait: must be >= 0")
        headers = {"Prefer": "wait=%d" % wait} if wait else {}
        status, hdrs, raw = self._call("POST", "/v1/plans", body=request,
                                       headers=headers,
                                       timeout=self.timeout + wait)
        try:
            job = self._check_job(json.loads(raw.decode("utf-8")))
        except ValueError:
            raise VertiplanError("bad_response", "HTTP %d body is not JSON" %
                                 status) from None
        location = {k.lower(): v for k, v in hdrs.items()}.get("location")
        if location:
            job.setdefault("_location", location)
        return job

    def status(self, plan_id: str) -> dict:
        """GET /v1/plans/{id}."""
        return self._check_job(self._json(
            "GET", "/v1/plans/" + urllib.parse.quote(plan_id, safe="")))

    def cancel(self, plan_id: str) -> dict:
        """DELETE /v1/plans/{id}; the job as reported afterwards."""
        job = self._json("DELETE",
                         "/v1/plans/" + urllib.parse.quote(plan_id, safe=""))
        return self._check_job(job) if job else self.status(plan_id)

    def result(self, plan_id: str) -> dict:
        """The v1 plan response of a finished job (raises if not finished)."""
        job = self.status(plan_id)
        if not isinstance(job.get("result"), dict):
            raise VertiplanError("not_finished", "plan %s has no result yet "
                                 "(state %s)" % (plan_id, job["state"]))
        return job["result"]

    def list(self, site: str = "", state: str = "") -> List[dict]:
        """GET /v1/plans?site=&state=."""
        q = {k: v for k, v in (("site", site), ("state", state)) if v}
        path = "/v1/plans" + ("?" + urllib.parse.urlencode(q) if q else "")
        body = self._json("GET", path)
        if isinstance(body, dict):
            for key in ("jobs", "plans", "items"):
                if key in body:
                    body = body[key]
                    break
        if not isinstance(body, list):
            raise VertiplanError("bad_response", "plan list is not an array")
        return [self._check_job(j) for j in body]

    def missions(self) -> Any:
        return self._json("GET", "/v1/missions")

    def version(self) -> Any:
        return self._json("GET", "/v1/version")

    def health(self, which: str = "live") -> bool:
        """True when /health/<which> answers 2xx."""
        try:
            status, _, _ = self._call("GET", "/health/" + which)
            return 200 <= status < 300
        except VertiplanError as e:
            if e.status:
                return False
            raise

    def metrics(self) -> str:
        """The Prometheus text of /metrics."""
        return self._call("GET", "/metrics")[2].decode("utf-8")

    def wait(self, plan_id: str, timeout: float = 600.0,
             initial_interval: float = 0.05, backoff: float = 1.6,
             max_interval: float = 2.0,
             on_update: Optional[Callable[[dict], None]] = None) -> dict:
        """Polls until the job is terminal, sleeping initial_interval, then
        times backoff, capped at max_interval. A 503 is retried after its
        Retry-After. Raises VertiplanError("client_timeout") after timeout s."""
        if initial_interval <= 0 or backoff < 1 or max_interval < initial_interval:
            raise ValueError("need initial_interval > 0, backoff >= 1, "
                             "max_interval >= initial_interval")
        give_up = time.monotonic() + timeout
        pause = initial_interval
        last = None
        while True:
            nap = pause
            try:
                job = self.status(plan_id)
                key = (job["state"], json.dumps(job.get("progress"), sort_keys=True))
                if key != last and on_update:
                    on_update(job)
                last = key
                if job["state"] in TERMINAL_STATES:
                    return job
                pause = min(pause * backoff, max_interval)
            except VertiplanError as e:
                if e.status != 503:
                    raise
                nap = e.retry_after if e.retry_after is not None else max_interval
            if time.monotonic() + nap > give_up:
                raise VertiplanError("client_timeout", "plan %s not finished "
                                     "after %g s" % (plan_id, timeout))
            time.sleep(nap)
