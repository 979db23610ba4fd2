"""argparse command line; exit codes match vertiplan-cli:
0 plan ok, 1 finished but not ok, 2 usage, 3 daemon error, 4 unreachable or
timed out."""

import argparse
import json
import sys
from typing import List, Optional

from .client import TERMINAL_STATES, Client, VertiplanError, default_url

EXIT_OK, EXIT_NOT_OK, EXIT_USAGE, EXIT_DAEMON, EXIT_TRANSPORT = 0, 1, 2, 3, 4
MAX_INLINE_WAIT_S = 10


def summary(job: dict) -> str:
    """Two aligned columns: the figures an operator looks at first."""
    result = job.get("result") if isinstance(job.get("result"), dict) else {}
    report = result.get("report") or {}
    cert = result.get("certificate") or {}
    progress = job.get("progress") or {}

    def pick(*keys):
        for src in (report, cert):
            for k in keys:
                if isinstance(src.get(k), (int, float)) and not isinstance(src.get(k), bool):
                    return src[k]
        return None

    iterations = report.get("iterations")
    if isinstance(iterations, list):
        iterations = len(iterations)
    if iterations is None:
        iterations = progress.get("iteration")
    objective = pick("objective", "final_objective", "cost")
    if objective is None:
        objective = progress.get("objective")
    energy = pick("energy_j", "energy")
    duration = pick("duration_s", "total_time_s")
    phases = (result.get("trajectory") or {}).get("phases") or []
    if duration is None and phases and phases[0].get("t") and phases[-1].get("t"):
        duration = phases[-1]["t"][-1] - phases[0]["t"][0]
    passed = cert.get("passed")
    rows = [
        ("id", job.get("id", "-")),
        ("state", job.get("state", "-")),
        ("status", result.get("status", "-")),
        ("objective", "-" if objective is None else "%.6g" % objective),
        ("energy", "-" if energy is None else "%.6g kJ" % (energy / 1000.0)),
        ("duration", "-" if duration is None else "%.6g s" % duration),
        ("iterations", "-" if iterations is None else str(iterations)),
        ("certificate", "-" if passed is None else ("passed" if passed else "FAILED")),
    ]
    if isinstance(result.get("error"), dict):
        rows.append(("error", str(result["error"].get("code", ""))))
    if result.get("message"):
        rows.append(("message", result["message"]))
    return "".join("%-12s%s\n" % r for r in rows)


def exit_for(job: dict) -> int:
    if job.get("state") not in TERMINAL_STATES:
        return EXIT_OK
    result = job.get("result") or {}
    ok = job.get("state") == "succeeded" and result.get("status") == "ok"
    return EXIT_OK if ok else EXIT_NOT_OK


def _print(args, job: dict) -> None:
    if args.json:
        print(json.dumps(job, indent=2))
    else:
        sys.stdout.write(summary(job))


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python3 -m vertiplan_client",
        description="vertiplan daemon client (HTTP API v1). Exit codes: 0 plan "
        "ok, 1 finished but not ok, 2 usage, 3 daemon error, 4 unreachable or "
        "timed out.")
    p.add_argument("--url", default=default_url(),
                   help="daemon URL (default: $VERTIPLAN_URL, else "
                   "http://127.0.0.1:8080; now %(default)s)")
    p.add_argument("--json", action="store_true",
                   help="print the daemon's JSON instead of a table")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("submit", help="submit a plan request (JSON file, - for stdin)")
    s.add_argument("file")
    s.add_argument("--wait", action="store_true", help="wait until it finishes")
    s.add_argument("--timeout", type=float, default=600.0,
                   help="seconds to wait with --wait (default 600)")
    for name, text in (("status", "show a plan's state"),
                       ("cancel", "cancel a plan"),
                       ("result", "print a finished plan's response")):
        c = sub.add_parser(name, help=text)
        c.add_argument("id")
        if name == "result":
            c.add_argument("--out", help="also write the response JSON here")
    ls = sub.add_parser("list", help="list recent plans")
    ls.add_argument("--site", default="")
    ls.add_argument("--state", default="")
    return p


def main(argv: Optional[List[str]] = None) -> int:
    args = _parser().parse_args(argv)
    try:
        client = Client(args.url)
    except ValueError as e:
        print("vertiplan_client: %s" % e, file=sys.stderr)
        return EXIT_USAGE
    try:
        if args.command == "submit":
            try:
                text = sys.stdin.read() if args.file == "-" else open(args.file).read()
                request = json.loads(text)
            except (OSError, ValueError) as e:
                print("vertiplan_client: cannot read %s: %s" % (args.file, e),
                      file=sys.stderr)
                return EXIT_USAGE
            inline = max(1, min(MAX_INLINE_WAIT_S, int(args.timeout))) if args.wait else 0
            job = client.submit(request, wait=inline)
            if args.wait and job["state"] not in TERMINAL_STATES:
                job = client.wait(job["id"], timeout=max(1.0, args.timeout - inline))
            if not args.json and job["state"] not in TERMINAL_STATES:
                print("accepted %s (%s)" % (job["id"], job["state"]))
                return EXIT_OK
            _print(args, job)
            return exit_for(job)
        if args.command == "status":
            job = client.status(args.id)
            _print(args, job)
            return exit_for(job)
        if args.command == "cancel":
            job = client.cancel(args.id)
            if args.json:
                print(json.dumps(job, indent=2))
            else:
                print("cancel requested for %s: now %s" % (job["id"], job["state"]))
            return EXIT_OK
        if args.command == "result":
            job = client.status(args.id)
            if not isinstance(job.get("result"), dict):
                print("vertiplan_client: plan %s has no result yet (state %s)"
                      % (args.id, job["state"]), file=sys.stderr)
                return EXIT_NOT_OK
            if args.out:
                with open(args.out, "w") as f:
                    json.dump(job["result"], f, indent=2)
            if args.json:
                print(json.dumps(job["result"], indent=2))
            else:
                sys.stdout.write(summary(job))
            return exit_for(job)
        if args.command == "list":
            jobs = client.list(args.site, args.state)
            if args.json:
                print(json.dumps(jobs, indent=2))
            else:
                for j in jobs:
                    print("%s  %s  %s" % (j["id"], j["state"],
                                          (j.get("result") or {}).get("status", "-")))
            return EXIT_OK
    except VertiplanError as e:
        print("vertiplan_client: %s" % e, file=sys.stderr)
        return EXIT_DAEMON if e.status else EXIT_TRANSPORT
    return EXIT_USAGE
