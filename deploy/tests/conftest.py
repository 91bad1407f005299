"""Shared fixtures for the deployment checks: the parsed deployment files, and the real
service binary started on a loopback port with the settings those files give it."""

import json
import os
import re
import shlex
import signal
import subprocess
import time
import urllib.error
import urllib.request
from dataclasses import dataclass
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
DEPLOY = ROOT / "deploy"
K8S_FILES = ["deployment.yaml", "service.yaml", "hpa.yaml", "pdb.yaml"]
# Applied on its own, per experiment (not by the kustomization).
JOB_FILE = "experiment-job.yaml"

# The course's map-3 demo pair on the built-in map3.
PLAN = {
    "map": "map3",
    "start": [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
    "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707],
}


def binary() -> Path:
    """The service binary: $PANDA_PLANNER_BIN, else the debug build (built if missing)."""
    if "PANDA_PLANNER_BIN" in os.environ:
        return Path(os.environ["PANDA_PLANNER_BIN"])
    path = ROOT / "target" / "debug" / "panda-planner"
    if not path.exists():
        subprocess.run(["cargo", "build", "--quiet", "--bin", "panda-planner"], cwd=ROOT, check=True)
    return path


@dataclass
class Dockerfile:
    """The instructions of the runtime stage that a deployment depends on."""

    env: dict
    expose: list
    healthcheck: list
    user: str
    entrypoint: list
    cmd: list


def parse_dockerfile(text: str) -> Dockerfile:
    logical, current = [], ""
    for line in text.splitlines():
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        if stripped.endswith("\\"):
            current += stripped[:-1] + " "
            continue
        logical.append(current + stripped)
        current = ""
    stages = [[]]
    for line in logical:
        if line.upper().startswith("FROM "):
            stages.append([])
        stages[-1].append(line)
    env, expose, healthcheck, user, entrypoint, cmd = {}, [], [], "", [], []
    for line in stages[-1]:
        word, _, rest = line.partition(" ")
        word = word.upper()
        if word == "ENV":
            for pair in shlex.split(rest):
                key, _, value = pair.partition("=")
                env[key] = value
        elif word == "EXPOSE":
            expose += [int(p.split("/")[0]) for p in rest.split()]
        elif word == "HEALTHCHECK":
            healthcheck = json.loads(rest[rest.index("CMD") + 3 :])
        elif word == "USER":
            user = rest.strip()
        elif word == "ENTRYPOINT":
            entrypoint = json.loads(rest)
        elif word == "CMD":
            cmd = json.loads(rest)
    return Dockerfile(env, expose, healthcheck, user, entrypoint, cmd)


@pytest.fixture(scope="session")
def dockerfile() -> Dockerfile:
    return parse_dockerfile((ROOT / "Dockerfile").read_text())


@pytest.fixture(scope="session")
def compose() -> dict:
    return yaml.safe_load((DEPLOY / "compose.yaml").read_text())


@pytest.fixture(scope="session")
def k8s() -> dict:
    """The Kubernetes objects by kind."""
    objects = {}
    for name in K8S_FILES:
        for doc in yaml.safe_load_all((DEPLOY / "k8s" / name).read_text()):
            objects[doc["kind"]] = doc
    return objects


@pytest.fixture(scope="session")
def container(k8s) -> dict:
    return k8s["Deployment"]["spec"]["template"]["spec"]["containers"][0]


@pytest.fixture(scope="session")
def prometheus_config() -> dict:
    return yaml.safe_load((DEPLOY / "prometheus" / "prometheus.yml").read_text())


@pytest.fixture(scope="session")
def dashboard() -> dict:
    return json.loads((DEPLOY / "grafana" / "dashboards" / "panda-planner.json").read_text())


@pytest.fixture(scope="session")
def dashboard_exprs(dashboard) -> list:
    return [t["expr"] for p in dashboard["panels"] for t in p.get("targets", [])]


@pytest.fixture(scope="session")
def service_env_names() -> set:
    """Every PANDA_PLANNER_* variable the binary reads, from its own `--help`."""
    names = set()
    for command in (["serve", "--help"], ["health", "--help"]):
        out = subprocess.run([binary(), *command], capture_output=True, text=True, check=True).stdout
        names |= set(re.findall(r"\[env: (PANDA_PLANNER_\w+)=", out))
    return names


def port_of(addr: str) -> int:
    return int(addr.rsplit(":", 1)[1])


def http(method: str, url: str, body=None, timeout=30):
    """(status, headers, body text) of one request; HTTP errors are answers too."""
    data = json.dumps(body).encode() if body is not None else None
    request = urllib.request.Request(url, data=data, method=method)
    if data is not None:
        request.add_header("content-type", "application/json")
    try:
        with urllib.request.urlopen(request, timeout=timeout) as response:
            return response.status, dict(response.headers), response.read().decode()
    except urllib.error.HTTPError as err:
        return err.code, dict(err.headers), err.read().decode()


class Service:
    """The real binary serving on an ephemeral loopback port with the given environment."""

    def __init__(self, env: dict, args: list):
        self.env = {k: v for k, v in os.environ.items() if not k.startswith("PANDA_PLANNER_")}
        self.env.update(env)
        self.env["PANDA_PLANNER_ADDR"] = "127.0.0.1:0"
        self.process = subprocess.Popen(
            [binary(), *args], env=self.env, stderr=subprocess.PIPE, text=True
        )
        self.log = []
        self.addr = self._wait_for_listening()
        self.url = f"http://{self.addr}"

    def _wait_for_listening(self) -> str:
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            line = self.process.stderr.readline()
            if not line:
                break
            self.log.append(line)
            found = re.search(r"listening on (127\.0\.0\.1:\d+)", line)
            if found:
                return found.group(1)
        self.process.kill()
        raise AssertionError(f"the service did not start; it wrote:\n{''.join(self.log)}")

    def stop(self) -> int:
        """SIGTERM, as Docker and the kubelet send; the exit code."""
        self.process.send_signal(signal.SIGTERM)
        try:
            code = self.process.wait(timeout=30)
        finally:
            self.process.kill()
        self.process.stderr.close()
        return code


@pytest.fixture(scope="module")
def k8s_service(container):
    """The service with the Deployment's environment and arguments."""
    env = {e["name"]: e["value"] for e in container["env"]}
    service = Service(env, container.get("args", []))
    yield service
    service.stop()


OUTCOMES = {"reached", "collision", "local_minimum", "max_iterations", "timeout"}


def assert_planned(status: int, body: str):
    """Planning ran: 200, one of the documented outcomes, a path from the start."""
    assert status == 200, body
    answer = json.loads(body)
    assert answer["status"] in OUTCOMES, answer["status"]
    assert answer["path"][0] == PLAN["start"]
