"""The deployment files parse, validate against their formats' schemas, and agree with
each other and with the Dockerfile: ports, selectors, users, resources, grace periods."""

import re
import subprocess

import yaml
from conftest import DEPLOY, JOB_FILE, K8S_FILES, ROOT, port_of


def run(*command):
    result = subprocess.run(command, cwd=DEPLOY, capture_output=True, text=True)
    assert result.returncode == 0, f"{' '.join(command)} failed:\n{result.stdout}{result.stderr}"
    return result.stdout + result.stderr


def duration_seconds(text: str) -> float:
    """Seconds in a compose duration such as '1m30s' or '40s'."""
    units = {"h": 3600, "m": 60, "s": 1, "ms": 0.001}
    parts = re.findall(r"(\d+(?:\.\d+)?)(ms|h|m|s)", text)
    assert parts and "".join(n + u for n, u in parts) == text, f"not a duration: {text!r}"
    return sum(float(n) * units[u] for n, u in parts)


def test_kubernetes_manifests_validate_against_the_api_schemas():
    paths = [f"k8s/{name}" for name in [*K8S_FILES, JOB_FILE]]
    out = run("kubernetes-validate", "--strict", "--kubernetes-version", "1.30", *paths)
    # The Job's file holds its results claim too.
    assert out.count("passed") == len(paths) + 1, out


def test_kustomization_applies_every_manifest_but_the_experiment_job():
    kustomization = yaml.safe_load((DEPLOY / "k8s" / "kustomization.yaml").read_text())
    assert sorted(kustomization["resources"]) == sorted(K8S_FILES)
    on_disk = {p.name for p in (DEPLOY / "k8s").glob("*.yaml")} - {"kustomization.yaml"}
    assert on_disk == {*K8S_FILES, JOB_FILE}


def test_compose_file_validates_against_the_compose_spec():
    run("check-jsonschema", "--builtin-schema", "vendor.compose-spec", "compose.yaml")


def test_prometheus_config_is_valid():
    run("promtool", "check", "config", "prometheus/prometheus.yml")


def test_grafana_provisioning_files_parse():
    for path in (DEPLOY / "grafana" / "provisioning").rglob("*.yaml"):
        assert yaml.safe_load(path.read_text())["apiVersion"] == 1, path


def test_every_setting_is_a_variable_the_service_reads(dockerfile, compose, container, service_env_names):
    assert "PANDA_PLANNER_ADDR" in service_env_names
    used = {
        "Dockerfile": set(dockerfile.env),
        "compose.yaml": set(compose["services"]["planner"]["environment"]),
        "k8s/deployment.yaml": {e["name"] for e in container["env"]},
    }
    for where, names in used.items():
        settings = {n for n in names if n.startswith("PANDA_PLANNER_")}
        assert settings, f"{where} sets no PANDA_PLANNER_* variable"
        unknown = settings - service_env_names
        assert not unknown, f"{where} sets variables the service does not read: {sorted(unknown)}"


def test_ports_agree_with_the_address_the_service_listens_on(dockerfile, compose, container, k8s, prometheus_config):
    image_port = port_of(dockerfile.env["PANDA_PLANNER_ADDR"])
    assert dockerfile.env["PANDA_PLANNER_ADDR"].startswith("0.0.0.0:"), "must listen on all interfaces"
    assert dockerfile.expose == [image_port]

    env = {e["name"]: e["value"] for e in container["env"]}
    (named,) = container["ports"]
    assert named["containerPort"] == port_of(env["PANDA_PLANNER_ADDR"]) == image_port
    annotations = k8s["Deployment"]["spec"]["template"]["metadata"]["annotations"]
    assert int(annotations["prometheus.io/port"]) == image_port
    for probe in ("readinessProbe", "livenessProbe"):
        assert container[probe]["httpGet"]["port"] == named["name"]
    assert k8s["Service"]["spec"]["ports"][0]["targetPort"] == named["name"]

    planner = compose["services"]["planner"]
    compose_port = port_of(planner["environment"]["PANDA_PLANNER_ADDR"])
    assert compose_port == image_port
    assert [int(p.rsplit(":", 1)[1]) for p in planner["ports"]] == [compose_port]
    (job,) = prometheus_config["scrape_configs"]
    (target,) = job["static_configs"][0]["targets"]
    assert target == f"planner:{compose_port}", "Prometheus must scrape the compose service"


def test_selectors_match_the_pod_labels(k8s):
    labels = k8s["Deployment"]["spec"]["template"]["metadata"]["labels"]
    for selector in (
        k8s["Deployment"]["spec"]["selector"]["matchLabels"],
        k8s["PodDisruptionBudget"]["spec"]["selector"]["matchLabels"],
        k8s["Service"]["spec"]["selector"],
    ):
        assert selector.items() <= labels.items()
    target = k8s["HorizontalPodAutoscaler"]["spec"]["scaleTargetRef"]
    assert (target["kind"], target["name"]) == ("Deployment", k8s["Deployment"]["metadata"]["name"])
    assert k8s["PodDisruptionBudget"]["spec"]["minAvailable"] < k8s["HorizontalPodAutoscaler"]["spec"]["minReplicas"]


def test_resources_match_the_worker_pool(container, compose):
    env = {e["name"]: e["value"] for e in container["env"]}
    workers = int(env["PANDA_PLANNER_WORKERS"])
    resources = container["resources"]
    assert int(resources["requests"]["cpu"]) == int(resources["limits"]["cpu"]) == workers
    planner = compose["services"]["planner"]
    assert int(planner["environment"]["PANDA_PLANNER_WORKERS"]) == planner["cpus"]


def test_grace_periods_outlast_the_longest_plan(k8s, container, compose):
    env = {e["name"]: e["value"] for e in container["env"]}
    longest = int(env["PANDA_PLANNER_MAX_TIMEOUT_MS"]) / 1000
    pause = int(container["lifecycle"]["preStop"]["exec"]["command"][1])
    assert k8s["Deployment"]["spec"]["template"]["spec"]["terminationGracePeriodSeconds"] > longest + pause
    planner = compose["services"]["planner"]
    assert planner["stop_signal"] == "SIGTERM"
    assert duration_seconds(planner["stop_grace_period"]) > int(planner["environment"]["PANDA_PLANNER_MAX_TIMEOUT_MS"]) / 1000


def test_pods_run_as_the_image_user(dockerfile, k8s):
    security = k8s["Deployment"]["spec"]["template"]["spec"]["securityContext"]
    uid, gid = dockerfile.user.split(":")
    assert (security["runAsUser"], security["runAsGroup"]) == (int(uid), int(gid))
    assert int(uid) != 0


def test_compose_healthcheck_is_the_image_healthcheck(dockerfile, compose):
    test = compose["services"]["planner"]["healthcheck"]["test"]
    assert test[0] == "CMD" and test[1:] == dockerfile.healthcheck
    assert dockerfile.healthcheck[0] == dockerfile.entrypoint[0]


def test_compose_mounts_files_that_exist(compose):
    for name, service in compose["services"].items():
        for volume in service.get("volumes", []):
            source = volume.split(":")[0]
            if source.startswith("."):
                assert (DEPLOY / source).exists(), f"{name} mounts missing {source}"
    provider = yaml.safe_load((DEPLOY / "grafana/provisioning/dashboards/panda-planner.yaml").read_text())
    mounts = dict(v.split(":")[:2] for v in compose["services"]["grafana"]["volumes"])
    assert mounts["./grafana/dashboards"] == provider["providers"][0]["options"]["path"]


def test_dashboard_panels_query_the_chosen_prometheus(dashboard):
    ids = [p["id"] for p in dashboard["panels"]]
    assert len(ids) == len(set(ids))
    variables = {v["name"] for v in dashboard["templating"]["list"]}
    for panel in dashboard["panels"]:
        assert panel["datasource"]["uid"] == "${datasource}", panel["title"]
        assert panel["targets"], panel["title"]
        for target in panel["targets"]:
            for used in re.findall(r"\$(\w+)", target["expr"]):
                assert used.startswith("__") or used in variables, f"{panel['title']}: ${used}"


def test_dockerignore_keeps_what_the_build_copies():
    ignore = (ROOT / ".dockerignore").read_text().split()
    copied = re.findall(r"^COPY (?!--from)(.+) \S+$", (ROOT / "Dockerfile").read_text(), re.M)
    kept = {i[1:].rstrip("/") for i in ignore if i.startswith("!")}
    for sources in copied:
        for source in sources.split():
            # kept when the path itself or a folder holding it is re-included
            parts = source.rstrip("/").split("/")
            prefixes = {"/".join(parts[: n + 1]) for n in range(len(parts))}
            assert prefixes & kept, source


def test_the_image_build_copies_every_file_the_crate_compiles_in():
    """The builder stage copies only some directories: a new include_str! target outside
    them would break `docker build` long after the change that added it."""
    dockerfile = (ROOT / "Dockerfile").read_text()
    copied = {source.rstrip("/") for line in re.findall(r"^COPY (?!--from)(.+) \S+$", dockerfile, re.M)
              for source in line.split()}
    assert not (ROOT / "build.rs").exists() or "build.rs" in copied
    included = []
    for source in [*(ROOT / "src").rglob("*.rs"), *(ROOT / "crates").rglob("*.rs")]:
        for target in re.findall(r'include_(?:str|bytes)!\("([^"]+)"\)', source.read_text()):
            included.append((source.parent / target).resolve().relative_to(ROOT))
    assert included, "found no include_str!: has the pattern changed?"
    for path in included:
        assert path.parts[0] in copied, f"{path} is compiled in but the Dockerfile does not copy {path.parts[0]}/"
