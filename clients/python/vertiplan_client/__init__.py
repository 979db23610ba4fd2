"""Python client for the vertiplan planning daemon (HTTP API v1).

Standard library only, Python >= 3.9. Results are plain dicts, exactly as
the daemon sends them.

    from vertiplan_client import Client
    c = Client()                      # $VERTIPLAN_URL or http://127.0.0.1:8080
    job = c.submit(request, wait=5)   # Prefer: wait=5
    job = c.wait(job["id"])           # polls with exponential backoff
    print(job["state"], job["result"]["status"])
"""

from .client import (
    DEFAULT_URL,
    TERMINAL_STATES,
    Client,
    VertiplanError,
    default_url,
)

__all__ = [
    "DEFAULT_URL",
    "TERMINAL_STATES",
    "Client",
    "VertiplanError",
    "default_url",
]
