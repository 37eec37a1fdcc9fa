#!/usr/bin/env python3
"""Static checks of deploy/ (no container engine or cluster runs in CI).

- deploy/compose.yaml and every deploy/k8s/*.yaml parse as YAML; kustomization.yaml lists every
  manifest of the folder and nothing else
- every `scole` command line in them (compose entrypoint + command, k8s command + args) names a
  subcommand of the built binary and only flags that `scole <subcommand> --help` lists
- the API runs `serve --workers 0` (HTTP only) and the workers `worker`, both on one PostgreSQL
  URL (compose: the same string; k8s: the same secret key), and the image's path of scole is the
  Dockerfile's
Usage: check-deploy.py REPO_ROOT SCOLE_BINARY
"""
import re
import subprocess
import sys
from pathlib import Path

try:
    import yaml
except ImportError:
    print("SKIP: python3-yaml is not installed (scripts/test-packages.txt installs it)")
    sys.exit(77)

root, binary = Path(sys.argv[1]), sys.argv[2]
fails, passes = [], 0


def check(what, cond):
    global passes
    if cond:
        passes += 1
        print("ok:", what)
    else:
        fails.append(what)
        print("FAIL:", what)


dockerfile = (root / "Dockerfile").read_text()
m = re.search(r"COPY --from=build /out/bin/scole (\S+)", dockerfile)
scole_path = m.group(1) if m else None
check("the Dockerfile installs scole at a fixed path", scole_path is not None)

_help = {}


def flags_of(sub):
    if sub not in _help:
        out = subprocess.run([binary, sub, "--help"], capture_output=True, text=True)
        # An unknown subcommand gets the top-level help (exit 0): require the subcommand's usage.
        ours = out.returncode == 0 and re.search(rf"(?m)^Usage: \S*scole {re.escape(sub)}\b", out.stdout)
        _help[sub] = set(re.findall(r"(?m)^\s+(--[a-z][a-z0-9-]*)", out.stdout)) if ours else None
    return _help[sub]


def check_command(where, argv):
    """argv: the scole command line after the binary."""
    check(f"{where}: a scole subcommand is given", bool(argv))
    if not argv:
        return
    sub, rest = argv[0], argv[1:]
    known = flags_of(sub)
    check(f"{where}: `scole {sub}` exists", known is not None)
    if known is None:
        return
    for a in rest:
        if isinstance(a, str) and a.startswith("--"):
            check(f"{where}: `scole {sub} {a}` is a flag of {sub}", a.split("=")[0] in known)


def flag_value(argv, flag):
    for i, a in enumerate(argv):
        if a == flag and i + 1 < len(argv):
            return argv[i + 1]
    return None


# ---- compose -----------------------------------------------------------------------------
compose = yaml.safe_load((root / "deploy/compose.yaml").read_text())
services = compose.get("services", {})
check("compose: services postgres, api and worker", {"postgres", "api", "worker"} <= set(services))
urls = {}
for name in ("api", "worker"):
    s = services.get(name, {})
    check(f"compose {name}: runs {scole_path}", s.get("entrypoint") == [scole_path])
    argv = [str(a) for a in s.get("command", [])]
    check_command(f"compose {name}", argv)
    urls[name] = flag_value(argv, "--db")
    check(f"compose {name}: waits for a healthy postgres",
          s.get("depends_on", {}).get("postgres", {}).get("condition") == "service_healthy")
check("compose: api is `serve --workers 0`", (services.get("api", {}).get("command") or [None])[0] == "serve"
      and flag_value([str(a) for a in services["api"]["command"]], "--workers") == "0")
check("compose: worker is `worker`", (services.get("worker", {}).get("command") or [None])[0] == "worker")
check("compose: api and workers share one postgresql:// URL",
      urls.get("api") is not None and urls.get("api") == urls.get("worker") and urls["api"].startswith("postgresql://"))
check("compose: the URL names the postgres service and its database",
      bool(urls.get("api")) and "@postgres:5432/" + services["postgres"]["environment"]["POSTGRES_DB"] in urls["api"])
check("compose: api builds the repository's Dockerfile",
      services.get("api", {}).get("build", {}).get("dockerfile") == "Dockerfile"
      and (root / "deploy" / services["api"]["build"]["context"] / "Dockerfile").resolve() == (root / "Dockerfile").resolve())

# ---- Kubernetes --------------------------------------------------------------------------
k8s = root / "deploy/k8s"
kust = yaml.safe_load((k8s / "kustomization.yaml").read_text())
manifests = sorted(p.name for p in k8s.glob("*.yaml") if p.name != "kustomization.yaml")
check("k8s: kustomization lists every manifest", sorted(kust.get("resources", [])) == manifests)
docs = []
for name in manifests:
    docs += [d for d in yaml.safe_load_all((k8s / name).read_text()) if d]
by_kind = {}
for d in docs:
    by_kind.setdefault((d["kind"], d["metadata"]["name"]), d)
secret_keys = {}
for (kind, name), d in by_kind.items():
    if kind == "Secret":
        secret_keys[name] = set(d.get("stringData", {})) | set(d.get("data", {}))
for want in ("scole-api", "scole-worker"):
    d = by_kind.get(("Deployment", want))
    check(f"k8s: Deployment {want}", d is not None)
    if not d:
        continue
    spec = d["spec"]
    check(f"k8s {want}: selector matches the pod labels",
          spec["selector"]["matchLabels"].items() <= spec["template"]["metadata"]["labels"].items())
    c = spec["template"]["spec"]["containers"][0]
    check(f"k8s {want}: runs {scole_path}", c.get("command") == [scole_path])
    argv = [str(a) for a in c.get("args", [])]
    check_command(f"k8s {want}", argv)
    env = {e["name"]: e for e in c.get("env", [])}
    url = flag_value(argv, "--db") or ""
    m = re.fullmatch(r"\$\((\w+)\)", url)
    ref = env.get(m.group(1), {}).get("valueFrom", {}).get("secretKeyRef", {}) if m else {}
    check(f"k8s {want}: --db comes from a key of an existing secret",
          ref.get("key") in secret_keys.get(ref.get("name"), set()))
    if want == "scole-api":
        check("k8s scole-api: `serve --workers 0`", argv[:1] == ["serve"] and flag_value(argv, "--workers") == "0")
        port = int(flag_value(argv, "--port") or 0)
        check("k8s scole-api: the container port is the served port",
              any(p.get("containerPort") == port for p in c.get("ports", [])))
    else:
        check("k8s scole-worker: `worker`", argv[:1] == ["worker"])
svc = by_kind.get(("Service", "scole-api"))
check("k8s: Service scole-api selects the API pods",
      svc is not None and svc["spec"]["selector"].items() <= by_kind[("Deployment", "scole-api")]["spec"]["template"]["metadata"]["labels"].items())
for s in secret_keys.get("scole-db", set()) and [by_kind[("Secret", "scole-db")]]:
    url = s.get("stringData", {}).get("url", "")
    check("k8s: the secret's url is postgresql:// on the StatefulSet's Service",
          url.startswith("postgresql://") and "@scole-postgres:5432/" in url and ("Service", "scole-postgres") in by_kind)

print(f"{passes} passed, {len(fails)} failed")
sys.exit(1 if fails else 0)
