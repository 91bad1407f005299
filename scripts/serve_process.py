"""A `panda-planner serve` process on an ephemeral loopback port, for the scripts that drive
a real service (soak.py, plan-latency-under-experiment.py)."""

import re
import subprocess
import threading


def start_service(binary, flags):
    """Starts `binary serve --addr 127.0.0.1:0 FLAGS...` and returns the process and its
    (host, port) once it logs where it listens; its stderr is drained from then on."""
    proc = subprocess.Popen([binary, "serve", "--addr", "127.0.0.1:0", *flags],
                            stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    for line in proc.stderr:
        m = re.search(r"listening on (\S+)", line)
        if m:
            host, port = m.group(1).rsplit(":", 1)
            threading.Thread(target=lambda: [None for _ in proc.stderr], daemon=True).start()
            return proc, (host, int(port))
    raise SystemExit("the service exited before listening")
