"""The experiment Job (deploy/k8s/experiment-job.yaml): an Indexed Job whose pods each run
one shard of a document from a ConfigMap against the planner Service, writing to a shared
volume. Its command line names real flags and paths, and run as written (the Service's
address and the mounts swapped for a live local service and a scratch directory) its N
shards merge into the whole experiment."""

import json
import re
import subprocess

import pytest
import yaml
from conftest import DEPLOY, JOB_FILE, ROOT, binary

INDEX = "$(JOB_COMPLETION_INDEX)"


@pytest.fixture(scope="module")
def job_objects() -> dict:
    return {doc["kind"]: doc for doc in yaml.safe_load_all((DEPLOY / "k8s" / JOB_FILE).read_text())}


@pytest.fixture(scope="module")
def job(job_objects) -> dict:
    return job_objects["Job"]


@pytest.fixture(scope="module")
def shard_container(job) -> dict:
    (container,) = job["spec"]["template"]["spec"]["containers"]
    return container


def option(args: list, flag: str) -> str:
    return args[args.index(flag) + 1]


def mounted(container: dict, volumes: list, path: str) -> dict:
    """The volume whose mount holds `path`, and the path inside it."""
    for mount in container["volumeMounts"]:
        prefix = mount["mountPath"].rstrip("/") + "/"
        if path.startswith(prefix):
            (volume,) = [v for v in volumes if v["name"] == mount["name"]]
            return {"volume": volume, "inside": path[len(prefix):], "mount": mount}
    raise AssertionError(f"{path} is on no mounted volume")


def shard_count(job) -> int:
    spec = job["spec"]
    assert spec["completionMode"] == "Indexed"
    assert spec["completions"] == spec["parallelism"]
    return spec["completions"]


def test_every_pod_runs_its_own_shard_of_n(job, shard_container):
    args = shard_container["args"]
    assert args[0] == "experiment"
    assert option(args, "--shard") == f"{INDEX}/{shard_count(job)}"
    assert INDEX in option(args, "--out"), "each shard writes its own file"
    env = {e["name"]: e for e in shard_container["env"]}
    field = env["JOB_COMPLETION_INDEX"]["valueFrom"]["fieldRef"]["fieldPath"]
    assert field == "metadata.annotations['batch.kubernetes.io/job-completion-index']"


def test_the_command_line_names_flags_the_binary_has(shard_container):
    out = subprocess.run([binary(), "experiment", "--help"], capture_output=True, text=True, check=True).stdout
    known = set(re.findall(r"(--[a-z][a-z-]*)", out))
    used = {a for a in shard_container["args"] if a.startswith("--")}
    assert used and used <= known, f"flags `experiment --help` does not list: {sorted(used - known)}"


def test_the_document_comes_from_the_configmap_and_the_cells_go_to_the_claim(job, job_objects, shard_container):
    args = shard_container["args"]
    volumes = job["spec"]["template"]["spec"]["volumes"]
    document = mounted(shard_container, volumes, args[1])
    assert document["mount"]["readOnly"]
    config_map = document["volume"]["configMap"]
    (item,) = config_map["items"]
    assert item["path"] == document["inside"]
    # The header's `kubectl create configmap` makes that map with that key from a real file.
    header = (DEPLOY / "k8s" / JOB_FILE).read_text()
    created = re.search(r"kubectl create configmap (\S+) \\\n#\s+--from-file=([^=]+)=(\S+)", header)
    assert created, "the header shows how to make the ConfigMap"
    assert created.group(1) == config_map["name"] and created.group(2) == item["key"]
    assert (ROOT / created.group(3)).is_file()

    results = mounted(shard_container, volumes, option(args, "--out"))
    assert results["inside"].endswith(".jsonl"), "merge reads JSON Lines"
    claim = results["volume"]["persistentVolumeClaim"]["claimName"]
    assert claim == job_objects["PersistentVolumeClaim"]["metadata"]["name"]
    assert "ReadWriteMany" in job_objects["PersistentVolumeClaim"]["spec"]["accessModes"]


def test_the_pods_stream_to_the_planner_service(k8s, shard_container):
    server = option(shard_container["args"], "--server")
    service = k8s["Service"]
    assert server == f"http://{service['metadata']['name']}:{service['spec']['ports'][0]['port']}"


def test_the_pods_run_as_the_image_user_that_owns_the_volume(dockerfile, job):
    security = job["spec"]["template"]["spec"]["securityContext"]
    uid, gid = dockerfile.user.split(":")
    assert (security["runAsUser"], security["runAsGroup"], security["fsGroup"]) == (int(uid), int(gid), int(gid))


def test_the_shards_as_the_job_runs_them_merge_into_the_whole_experiment(job, shard_container, k8s_service, tmp_path):
    """Every pod's command line, with the Service's URL, the ConfigMap file and the volume
    swapped for local ones, against the real service; then the merge."""
    document = tmp_path / "experiment.json"
    document.write_text(json.dumps({
        "problems": [{"course_pair": "map1-demo"}, {"course_pair": "map3-demo"}],
        "grid": {"step_size": [0.02, 0.03]},
        "seeds": 2,
        "timeout_ms": 20000,
    }))
    args = shard_container["args"]
    volumes = job["spec"]["template"]["spec"]["volumes"]
    results_mount = mounted(shard_container, volumes, option(args, "--out"))["mount"]["mountPath"]
    count = shard_count(job)
    for index in range(count):
        local = [
            a.replace(args[1], str(document))
            .replace(option(args, "--server"), k8s_service.url)
            .replace(results_mount, str(tmp_path))
            .replace(INDEX, str(index))
            for a in args
        ]
        run = subprocess.run([binary(), *local], capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr
    shards = sorted(tmp_path.glob("shard-*.jsonl"))
    assert len(shards) == count
    merged = tmp_path / "merged.jsonl"
    run = subprocess.run(
        [binary(), "experiment", "merge", "--document", document, "--out", merged, *shards],
        capture_output=True, text=True, timeout=60,
    )
    assert run.returncode == 0, run.stderr
    cells = [json.loads(line) for line in merged.read_text().splitlines()]
    assert [c["index"] for c in cells] == list(range(8))
    assert run.stdout.splitlines()[0].startswith("setting  step_size  cells")
