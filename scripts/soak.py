#!/usr/bin/env python3
"""A bounded soak of the release service under mixed traffic (issue #16 item 6).

Runs `panda-planner serve` for --duration seconds while threads send, side by side:
good plans (map3, each must be answered 200), bad requests (each must be a 4xx problem
document), slow clients (half-sent heads and stalled bodies, which the service must close
within its bounds, given short here so they recycle many times), and cancelled plans
(endless plans whose client hangs up). Every --sample seconds it records the service's RSS,
its open file descriptors, its open connections and the good plans' latency.

It fails (exit 1) when a good request is lost or refused, a bad one is not refused, a slow
client is not closed in its bound, or RSS or file descriptors grow without bound: the last
third's median RSS over the first third's (after warm-up) by more than --rss-growth, or the
file descriptors after the traffic stops above those before it by more than 8.

    python3 scripts/soak.py [--binary target/release/panda-planner] [--duration 180]
    bash scripts/bench-record.sh soak python3 scripts/soak.py --duration 180
"""

import argparse
import http.client
import json
import os
import re
import socket
import statistics
import sys
import threading
import time

from serve_process import start_service

MAP3 = {"map": "map3", "start": [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
        "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707], "planner": "apf"}
ENDLESS = {"map": "emptyMap", "start": MAP3["start"], "goal": MAP3["goal"], "timeout_ms": 3000,
           "planner": "apf",
           "params": {"tolerance": 1e-9, "minimum_progress": 0.0, "max_iterations": 1000000000}}
BAD = [
    ("application/json", b"{not json"),
    ("application/json", json.dumps({**MAP3, "start": [0.0] * 6}).encode()),
    ("application/json", json.dumps({**MAP3, "map": "noSuchMap"}).encode()),
    ("application/json", json.dumps({**MAP3, "colour": "red"}).encode()),
    ("text/plain", json.dumps(MAP3).encode()),
]
HEAD_MS, BODY_MS, IDLE_MS = 1500, 1500, 3000


class Tally:
    def __init__(self):
        self.lock = threading.Lock()
        self.counts = {}
        self.latencies = []  # (time, seconds) of good plans
        self.failures = []

    def count(self, key, n=1):
        with self.lock:
            self.counts[key] = self.counts.get(key, 0) + n

    def fail(self, what):
        with self.lock:
            if len(self.failures) < 20:
                self.failures.append(what)
            self.counts["failures"] = self.counts.get("failures", 0) + 1


def start(binary, workers):
    return start_service(binary, [
        "--log", "info", "--workers", str(workers), "--head-timeout-ms", str(HEAD_MS),
        "--body-timeout-ms", str(BODY_MS), "--idle-timeout-ms", str(IDLE_MS)])


def good(addr, stop, tally):
    body = json.dumps(MAP3).encode()
    conn = http.client.HTTPConnection(*addr, timeout=30)
    while not stop.is_set():
        t0 = time.monotonic()
        try:
            conn.request("POST", "/v1/plan", body, {"content-type": "application/json"})
            response = conn.getresponse()
            data = response.read()
        except (OSError, http.client.HTTPException) as e:
            # The client never idles, so no bound of the service applies to it: any failure
            # is a lost request.
            tally.fail(f"good plan lost: {e!r}")
            conn.close()
            conn = http.client.HTTPConnection(*addr, timeout=30)
            continue
        elapsed = time.monotonic() - t0
        if response.status == 200 and json.loads(data)["status"] == "reached":
            tally.count("good_answered")
            with tally.lock:
                tally.latencies.append((time.monotonic(), elapsed))
        else:
            tally.fail(f"good plan answered {response.status}: {data[:200]!r}")


def bad(addr, stop, tally):
    conn = http.client.HTTPConnection(*addr, timeout=30)
    i = 0
    while not stop.is_set():
        content_type, body = BAD[i % len(BAD)]
        i += 1
        try:
            conn.request("POST", "/v1/plan", body, {"content-type": content_type})
            response = conn.getresponse()
            data = response.read()
        except (OSError, http.client.HTTPException):
            conn.close()
            conn = http.client.HTTPConnection(*addr, timeout=30)
            continue
        problem = response.getheader("content-type") == "application/problem+json"
        if 400 <= response.status < 500 and problem and json.loads(data)["detail"]:
            tally.count("bad_refused")
        else:
            tally.fail(f"bad request answered {response.status}: {data[:200]!r}")
        time.sleep(0.02)


def slow(addr, stop, tally, kind):
    """Half-sent heads (closed without an answer) or stalled bodies (answered 408)."""
    while not stop.is_set():
        s = socket.create_connection(addr, timeout=10)
        t0 = time.monotonic()
        if kind == "head":
            s.sendall(b"POST /v1/plan HTTP/1.1\r\nHost: soak\r\nContent-Length: 100000\r\n")
            bound = HEAD_MS / 1000
        else:
            s.sendall(b"POST /v1/plan HTTP/1.1\r\nHost: soak\r\ncontent-type: application/json"
                      b"\r\nContent-Length: 1000\r\n\r\n{\"map\": ")
            bound = BODY_MS / 1000
        answer = b""
        try:
            while True:
                chunk = s.recv(4096)
                if not chunk:
                    break
                answer += chunk
        except OSError:
            pass
        after = time.monotonic() - t0
        s.close()
        if after > bound + 2.0:
            tally.fail(f"slow {kind} closed after {after:.1f} s (bound {bound} s)")
        elif kind == "body" and not answer.startswith(b"HTTP/1.1 408 "):
            tally.fail(f"stalled body answered {answer[:60]!r}")
        else:
            tally.count(f"slow_{kind}_closed")


def cancelled(addr, stop, tally):
    body = json.dumps(ENDLESS).encode()
    while not stop.is_set():
        s = socket.create_connection(addr, timeout=10)
        s.sendall(b"POST /v1/plan HTTP/1.1\r\nHost: soak\r\ncontent-type: application/json\r\n"
                  b"Content-Length: %d\r\n\r\n" % len(body) + body)
        time.sleep(0.2)
        s.close()
        tally.count("cancelled")
        time.sleep(0.5)


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1))


def fds(pid):
    return len(os.listdir(f"/proc/{pid}/fd"))


def connections_open(addr):
    conn = http.client.HTTPConnection(*addr, timeout=10)
    conn.request("GET", "/metrics")
    text = conn.getresponse().read().decode()
    conn.close()
    return int(re.search(r"^panda_planner_connections_open (\d+)", text, re.M).group(1))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default="target/release/panda-planner")
    parser.add_argument("--duration", type=float, default=180)
    parser.add_argument("--sample", type=float, default=10)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--slow-clients", type=int, default=40, help="of each kind, at once")
    parser.add_argument("--rss-growth", type=float, default=1.25)
    args = parser.parse_args()

    proc, addr = start(args.binary, args.workers)
    pid = proc.pid
    time.sleep(0.5)
    fds_before = fds(pid)
    stop = threading.Event()
    tally = Tally()
    threads = [threading.Thread(target=good, args=(addr, stop, tally)) for _ in range(2)]
    threads.append(threading.Thread(target=bad, args=(addr, stop, tally)))
    threads.append(threading.Thread(target=cancelled, args=(addr, stop, tally)))
    for kind in ("head", "body"):
        threads += [threading.Thread(target=slow, args=(addr, stop, tally, kind))
                    for _ in range(args.slow_clients)]
    for t in threads:
        t.daemon = True
        t.start()

    print(f"soak: {args.duration:.0f} s against {args.binary} (pid {pid}), {args.workers} workers,"
          f" 2 good clients, 1 bad, 1 cancelling, {args.slow_clients} half-sent heads and"
          f" {args.slow_clients} stalled bodies at once; bounds head {HEAD_MS} ms, body"
          f" {BODY_MS} ms, idle {IDLE_MS} ms")
    print("| t (s) | RSS (MiB) | open fds | connections | good plans | p50 (ms) | p99 (ms) |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    samples = []
    began = time.monotonic()
    last = began
    while time.monotonic() - began < args.duration:
        time.sleep(args.sample)
        now = time.monotonic()
        with tally.lock:
            window = [s for (t, s) in tally.latencies if last <= t < now]
        last = now
        p50 = statistics.median(window) * 1e3 if window else float("nan")
        p99 = (statistics.quantiles(window, n=100)[98] * 1e3 if len(window) >= 2
               else float("nan"))
        sample = (now - began, rss_kib(pid) / 1024, fds(pid), connections_open(addr), len(window),
                  p50, p99)
        samples.append(sample)
        print("| %.0f | %.1f | %d | %d | %d | %.2f | %.2f |" % sample, flush=True)

    stop.set()
    for t in threads:
        t.join(timeout=10)
    time.sleep(IDLE_MS / 1000 + 1.0)  # keep-alive connections of the clients idle out
    fds_after = fds(pid)
    proc.terminate()
    code = proc.wait(timeout=30)

    failures = list(tally.failures)
    third = max(1, len(samples) // 3)
    early = statistics.median(s[1] for s in samples[1:1 + third] or samples[:1])
    late = statistics.median(s[1] for s in samples[-third:])
    print()
    print("counts:", json.dumps(tally.counts, sort_keys=True))
    print(f"RSS median first third (after the first sample) {early:.1f} MiB, last third"
          f" {late:.1f} MiB: x{late / early:.3f}")
    print(f"open fds before traffic {fds_before}, after it stopped {fds_after}")
    print(f"service exit status after SIGTERM: {code}")
    if late > early * args.rss_growth:
        failures.append(f"RSS grew x{late / early:.2f} (> x{args.rss_growth})")
    if fds_after > fds_before + 8:
        failures.append(f"file descriptors grew from {fds_before} to {fds_after}")
    if tally.counts.get("good_answered", 0) == 0:
        failures.append("no good plan answered")
    if code != 0:
        failures.append(f"the service exited {code} on SIGTERM")
    for f in failures:
        print("FAIL:", f)
    print("soak:", "FAILED" if failures else "passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
