#!/usr/bin/env python3
"""Plan latency on an idle service and while a large experiment streams (issue #15 item 2).

Starts `panda-planner serve` (--workers, default 2: experiments then hold one worker, plans
the other), then times --plans sequential `POST /v1/plan` requests (the map3 course pair,
the default planner, one kept-alive connection) in two phases:

- idle: nothing else runs;
- under experiment: a `POST /v1/experiments` of --cells cells (random pairs on map1 with
  `apf` and its defaults, one cell after another on the experiments' share of the workers)
  streams on another connection;
  the phase starts once its first cell event arrived and the experiment must still be running
  when the last plan is answered (else the run is refused as not measuring what it says).

The phases alternate over --rounds rounds, since this machine's speed drifts. Printed per
phase: the plans' median, p95 and max round trip (client side), their median
`Server-Timing` planning stage, the count of non-200 answers, and the experiment cells
finished during the loaded phases. Exit 1 when a plan was not answered 200 `reached`.

    python3 scripts/plan-latency-under-experiment.py [--binary target/release/panda-planner]
    bash scripts/bench-record.sh plan-latency-under-experiment \\
        python3 scripts/plan-latency-under-experiment.py
"""

import argparse
import http.client
import json
import re
import socket
import statistics
import sys
import threading
import time

from serve_process import start_service

MAP3 = {"map": "map3", "start": [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
        "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707]}


def experiment_document(cells):
    """`cells` random pairs on map1, planned by the report's potential field."""
    return {"problems": [{"random_pairs": cells, "map": "map1"}], "grid": {"planner": ["apf"]},
            "seeds": 1, "timeout_ms": 10000, "link_model": "segments"}


class Experiment:
    """One experiment streaming on its own connection; counts its cell events."""

    def __init__(self, addr, cells):
        self.cells = 0
        self.ended = False
        self.first_cell = threading.Event()
        self.conn = http.client.HTTPConnection(*addr, timeout=60)
        body = json.dumps(experiment_document(cells)).encode()
        self.conn.request("POST", "/v1/experiments", body, {"content-type": "application/json"})
        self.response = self.conn.getresponse()
        if self.response.status != 200:
            raise SystemExit(f"experiment refused: {self.response.status} {self.response.read()!r}")
        self.thread = threading.Thread(target=self.read, daemon=True)
        self.thread.start()

    def read(self):
        try:
            for raw in self.response:
                line = raw.decode().strip()
                if line == "event: cell":
                    self.cells += 1
                    self.first_cell.set()
                elif line == "event: end":
                    break
        except Exception:  # noqa: BLE001 - http.client fails in several ways on a hang-up
            pass  # closed by stop()
        self.ended = True

    def stop(self):
        """Hangs up, which stops the experiment on the service (shutdown first: the reading
        thread's file keeps the socket open past a plain close)."""
        self.conn.sock.shutdown(socket.SHUT_RDWR)
        self.conn.close()


def plan_once(conn, body):
    t0 = time.monotonic()
    conn.request("POST", "/v1/plan", body, {"content-type": "application/json"})
    response = conn.getresponse()
    data = response.read()
    elapsed = time.monotonic() - t0
    timing = response.getheader("server-timing") or ""
    m = re.search(r"planning;dur=([0-9.]+)", timing)
    planning = float(m.group(1)) if m else None
    status = response.status
    reached = status == 200 and json.loads(data)["status"] == "reached"
    return elapsed, planning, status, reached


def phase(addr, plans):
    conn = http.client.HTTPConnection(*addr, timeout=60)
    body = json.dumps(MAP3).encode()
    results = [plan_once(conn, body) for _ in range(plans)]
    conn.close()
    return results


def percentile(values, p):
    ordered = sorted(values)
    rank = max(0, min(len(ordered) - 1, round(p / 100 * len(ordered) + 0.5) - 1))
    return ordered[rank]


def report(name, results, extra=""):
    ms = [r[0] * 1e3 for r in results]
    planning = [r[1] for r in results if r[1] is not None]
    not_ok = sum(1 for r in results if r[2] != 200)
    print(f"{name}: {len(ms)} plans, round trip median {statistics.median(ms):.2f} ms, "
          f"p95 {percentile(ms, 95):.2f} ms, max {max(ms):.2f} ms; "
          f"Server-Timing planning median {statistics.median(planning):.2f} ms; "
          f"non-200 answers {not_ok}{extra}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--binary", default="target/release/panda-planner")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--plans", type=int, default=200, help="plans per phase and round")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--cells", type=int, default=1000, help="cells of each experiment")
    parser.add_argument("--warmup", type=int, default=20)
    args = parser.parse_args()

    proc, addr = start_service(
        args.binary, ["--log", "info", "--workers", str(args.workers)])
    idle, loaded, cells_during = [], [], 0
    try:
        phase(addr, args.warmup)
        for round_ in range(args.rounds):
            idle += phase(addr, args.plans)
            experiment = Experiment(addr, args.cells)
            if not experiment.first_cell.wait(60):
                raise SystemExit("the experiment sent no cell within 60 s")
            before = experiment.cells
            loaded += phase(addr, args.plans)
            cells = experiment.cells - before
            if experiment.ended:
                raise SystemExit(f"round {round_}: the experiment ended before the plans did; "
                                 "raise --cells")
            experiment.stop()
            cells_during += cells
            # Let the hung-up experiment's cells see their cancel flag before the idle phase.
            time.sleep(0.5)
    finally:
        proc.terminate()
        proc.wait(10)

    print(f"service: {args.workers} workers (experiments hold at most "
          f"{max(1, args.workers // 2)}); {args.rounds} rounds of {args.plans} plans per phase; "
          f"experiment: {args.cells} random map1 pairs with apf")
    report("idle", idle)
    report("under experiment", loaded, f"; experiment cells finished meanwhile {cells_during}")
    failed = [r for r in idle + loaded if not r[3]]
    if failed:
        print(f"FAILED: {len(failed)} plans not answered 200 reached")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
