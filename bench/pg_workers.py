#!/usr/bin/env python3
"""Study throughput on a PostgreSQL job store with 1, 2 and 4 `scole worker` processes.

A throwaway cluster (tests/pg_cluster.sh), one API process (`scole serve --workers 0`), N worker
processes with one slot each, and a study of CASES selftest cases of 0 ms steps (steps = 1..CASES, so the
figure is the per-case overhead: claim, lease, run, store, the study's bookkeeping), from the
POST to the study's result. Prints cases/s (wall) and the CPU seconds of the workers (with their
job processes) and of PostgreSQL per case. Each configuration runs in a fresh database.
Usage: bench/pg_workers.py [--scole build/server/scole] [--cases 500] [--workers 1,2,4]
                           [--runner process|thread] [--repeat 1] [--sqlite] [--result-kb 0]
--sqlite adds the embedded baseline (one `scole serve --workers N` on an SQLite file) after each
PostgreSQL run.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
CLUSTER = os.path.join(HERE, "..", "tests", "pg_cluster.sh")
TICK = os.sysconf("SC_CLK_TCK")


def cpu_s(pid):
    """utime + stime + reaped children's, seconds; 0 if gone."""
    try:
        f = open("/proc/%d/stat" % pid).read().rsplit(")", 1)[1].split()
        return sum(int(x) for x in f[11:15]) / TICK
    except OSError:
        return 0.0


def postgres_cpu_s(datadir):
    pm = int(open(os.path.join(datadir, "postmaster.pid")).readline())
    total = cpu_s(pm)
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                ppid = int(open("/proc/%s/stat" % d).read().rsplit(")", 1)[1].split()[1])
            except OSError:
                continue
            if ppid == pm:
                total += cpu_s(int(d))
    return total


def http(base, method, path, body=None):
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(base + path, data=data, method=method, headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=60) as r:
        return json.loads(r.read().decode())


def psql(url, q):
    return subprocess.run(["psql", url, "-At", "-c", q], capture_output=True, text=True, check=True).stdout.strip()


def sqlite_run(scole, tmp, n_workers, cases, runner, tag):
    """The embedded baseline: one `scole serve --workers N` on an SQLite file."""
    path = os.path.join(tmp, "bench_%s.db" % tag)
    api = subprocess.Popen([scole, "serve", "--db", path, "--workers", str(n_workers), "--port", "0", "--job-runner", runner,
                            "--log-level", "warn"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        port = re.search(r":(\d+)", api.stdout.readline().split("//")[1]).group(1)
        base = "http://127.0.0.1:" + port
        t0 = time.monotonic()
        sid = http(base, "POST", "/api/jobs?cache=false", study_spec(cases))["id"]
        j = wait_done(base, sid)
        wall = time.monotonic() - t0
        assert j["status"] == "succeeded", j
        return wall, cpu_s(api.pid), 0.0
    finally:
        api.terminate()
        api.wait()


RESULT_KB = 0


def study_spec(cases):
    return {"kind": "study", "params": {"base": {"kind": "selftest", "params": {"step_ms": 0, "result_kb": RESULT_KB}},
                                        "grid": {"params.steps": list(range(1, cases + 1))}, "outputs": ["steps"]}}


def wait_done(base, sid):
    while True:
        j = http(base, "GET", "/api/jobs/" + sid)
        if j["status"] not in ("queued", "running"):
            return j
        time.sleep(0.05)


def one_run(scole, base_url, datadir, n_workers, cases, runner, tag):
    db = "bench_%s" % tag
    psql(base_url, "CREATE DATABASE %s" % db)
    url = base_url.replace("/postgres?", "/%s?" % db)
    procs = []
    try:
        api = subprocess.Popen([scole, "serve", "--db", url, "--workers", "0", "--port", "0", "--log-level", "warn"],
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        procs.append(api)
        port = re.search(r":(\d+)", api.stdout.readline().split("//")[1]).group(1)
        base = "http://127.0.0.1:" + port
        workers = [subprocess.Popen([scole, "worker", "--db", url, "--workers", "1", "--job-runner", runner,
                                     "--log-level", "warn"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                   for _ in range(n_workers)]
        procs += workers
        time.sleep(0.5)  # let the workers connect before the clock starts
        pg0 = postgres_cpu_s(datadir)
        t0 = time.monotonic()
        sid = http(base, "POST", "/api/jobs?cache=false", study_spec(cases))["id"]
        j = wait_done(base, sid)
        wall = time.monotonic() - t0
        assert j["status"] == "succeeded", j
        wcpu = sum(cpu_s(w.pid) for w in workers)
        pgcpu = postgres_cpu_s(datadir) - pg0
        n = int(psql(url, "SELECT COUNT(*) FROM jobs WHERE kind = 'selftest' AND status = 'succeeded'"))
        assert n == cases, n
        return wall, wcpu, pgcpu
    finally:
        for p in procs:
            p.terminate()
        for p in procs:
            p.wait()
        psql(base_url, "DROP DATABASE %s WITH (FORCE)" % db)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scole", default=os.path.join(HERE, "..", "build", "server", "scole"))
    ap.add_argument("--cases", type=int, default=500)
    ap.add_argument("--workers", default="1,2,4")
    ap.add_argument("--runner", default="process")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--sqlite", action="store_true", help="also the SQLite baseline (one serve with N worker threads), alternating")
    ap.add_argument("--result-kb", type=int, default=0, help="each case's result padded to this many KiB")
    a = ap.parse_args()
    global RESULT_KB
    RESULT_KB = a.result_kb
    tmp = tempfile.mkdtemp(prefix="scole-pg-bench-")
    os.chmod(tmp, 0o711)  # the cluster belongs to "nobody" when this runs as root
    r = subprocess.run(["bash", CLUSTER, "start", tmp + "/pg"], capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stdout + r.stderr)
        return 1
    url = r.stdout.strip()
    try:
        print("%d selftest cases (steps of 0 ms, results of %d KiB), --job-runner %s, load average %s" % (
            a.cases, a.result_kb, a.runner, open("/proc/loadavg").read().split()[0]))
        print("| store | workers | wall s | cases/s | worker CPU ms/case | PostgreSQL CPU ms/case |")
        print("| --- | --- | --- | --- | --- | --- |")
        k = 0
        for rep in range(a.repeat):
            for n in [int(x) for x in a.workers.split(",")]:
                k += 1
                wall, wcpu, pgcpu = one_run(a.scole, url, tmp + "/pg/data", n, a.cases, a.runner, "%d_%d" % (n, k))
                print("| PostgreSQL | %d processes | %.2f | %.1f | %.2f | %.2f |" % (n, wall, a.cases / wall, 1000 * wcpu / a.cases, 1000 * pgcpu / a.cases))
                sys.stdout.flush()
                if a.sqlite:
                    wall, wcpu, _ = sqlite_run(a.scole, tmp, n, a.cases, a.runner, "%d_%d" % (n, k))
                    print("| SQLite | %d threads | %.2f | %.1f | %.2f | - |" % (n, wall, a.cases / wall, 1000 * wcpu / a.cases))
                    sys.stdout.flush()
    finally:
        subprocess.run(["bash", CLUSTER, "stop", tmp + "/pg"])
        subprocess.run(["rm", "-rf", tmp])
    return 0


if __name__ == "__main__":
    sys.exit(main())
