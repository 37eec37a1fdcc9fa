#!/usr/bin/env python3
"""Many workers on one PostgreSQL job store, one of them killed mid-run (issue 15).

A throwaway cluster (tests/pg_cluster.sh), one API process (`scole serve --db URL --workers 0`)
and three `scole worker --db URL` processes; a study of 500 cheap selftest cases is submitted
through the API; once some cases are done, the worker holding the study itself is killed with
SIGKILL. Its lease expires, another worker claims the study again and finds its cases linked in
the store. Checked: the study succeeds with 500 rows, every case finished exactly once (500 case
jobs, 500 stored results, none failed, no spec twice, one link per case), and progress was
answered by the API process, which runs no job; then a long job running in a worker shows its
progress through the API process and stops when cancelled there. Exit 77 (skipped) without PostgreSQL.
Usage: pg_workers_kill_test.py SCOLE_BINARY PG_CLUSTER_SCRIPT
"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request

CASES_BLOCK = list(range(100))  # params.block_ms: 0..99 ms
CASES_STEPS = [1, 2, 3, 4, 5]   # params.steps
N_CASES = len(CASES_BLOCK) * len(CASES_STEPS)
LEASE_S = 3
IDLE_POLL_S = 30


def main():
    scole, cluster = sys.argv[1], sys.argv[2]
    tmp = tempfile.mkdtemp(prefix="scole-pg-kill-")
    os.chmod(tmp, 0o711)  # the cluster belongs to "nobody" when this runs as root
    pgdir = os.path.join(tmp, "pg")
    r = subprocess.run(["bash", cluster, "start", pgdir], capture_output=True, text=True)
    if r.returncode == 77:
        print("SKIP: " + r.stderr.strip())
        return 77
    if r.returncode != 0:
        print("cannot start PostgreSQL:\n" + r.stdout + r.stderr)
        return 1
    url = r.stdout.strip()
    procs = []
    try:
        return run(scole, url, tmp, procs)
    finally:
        for p in procs:
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
        subprocess.run(["bash", cluster, "stop", pgdir])
        subprocess.run(["rm", "-rf", tmp])


def sql(url, query):
    out = subprocess.run(["psql", url, "-At", "-v", "ON_ERROR_STOP=1", "-c", query], capture_output=True, text=True, check=True)
    return out.stdout.strip()


def http(base, method, path, body=None):
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(base + path, data=data, method=method, headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=30) as resp:
        return json.loads(resp.read().decode())


def wait_until(what, deadline_s, probe, every=0.1):
    end = time.monotonic() + deadline_s
    while time.monotonic() < end:
        v = probe()
        if v:
            return v
        time.sleep(every)
    raise AssertionError("timed out after %g s waiting for %s" % (deadline_s, what))


def run(scole, url, tmp, procs):
    log = open(os.path.join(tmp, "processes.log"), "w")
    api = subprocess.Popen([scole, "serve", "--db", url, "--workers", "0", "--port", "0", "--log-level", "warn"],
                           stdout=subprocess.PIPE, stderr=log, text=True)
    procs.append(api)
    line = api.stdout.readline()
    m = re.search(r"http://[^:]+:(\d+)", line)
    if not m:
        print("the API process did not start: " + line)
        return 1
    base = "http://127.0.0.1:" + m.group(1)
    workers = []
    for i in range(3):
        # Idle slots look for work only every 30 s: jobs start sooner only on the store's word
        # (LISTEN/NOTIFY), which the last check below relies on.
        w = subprocess.Popen([scole, "worker", "--db", url, "--workers", "2", "--lease-s", str(LEASE_S),
                              "--claim-poll-s", str(IDLE_POLL_S), "--job-runner", "thread", "--log-level", "warn"],
                             stdout=subprocess.DEVNULL, stderr=log)
        procs.append(w)
        workers.append(w)

    health = http(base, "GET", "/api/health")
    assert health["workers"] == 0, health
    spec = {"kind": "study",
            "params": {"base": {"kind": "selftest", "params": {"step_ms": 1}},
                       "grid": {"params.block_ms": CASES_BLOCK, "params.steps": CASES_STEPS},
                       "outputs": ["steps"]}}
    study = http(base, "POST", "/api/jobs?cache=false", spec)["id"]
    t0 = time.monotonic()

    # Mid-run: some cases done, the study held by a worker. Kill that worker (the hardest case:
    # the study itself must be claimed again and continue with the cases it had linked).
    def some_done():
        n = int(sql(url, "SELECT COUNT(*) FROM jobs WHERE kind = 'selftest' AND status = 'succeeded'"))
        holder = sql(url, "SELECT worker FROM jobs WHERE id = '%s' AND status = 'running'" % study)
        return (n, holder) if n >= 60 and holder else None
    done_before, holder = wait_until("60 finished cases", 120, some_done)
    pid = int(holder.split(":")[1])
    victim = [w for w in workers if w.pid == pid]
    assert victim, "the study's holder %s is not one of the workers %s" % (holder, [w.pid for w in workers])
    running_then = int(sql(url, "SELECT COUNT(*) FROM jobs WHERE status = 'running' AND worker = '%s'" % holder))
    os.kill(pid, signal.SIGKILL)
    victim[0].wait(timeout=10)
    print("killed worker %d (holding the study and %d running job(s)) after %d of %d cases, %.1f s in"
          % (pid, running_then, done_before, N_CASES, time.monotonic() - t0))

    # The API process (no workers) answers progress from the store meanwhile.
    progress = http(base, "GET", "/api/jobs/" + study)
    assert progress["status"] in ("running", "queued"), progress
    assert 0.0 <= progress["progress"] <= 1.0, progress

    job = wait_until("the study to finish", 300,
                     lambda: (lambda j: j if j["status"] not in ("queued", "running") else None)(http(base, "GET", "/api/jobs/" + study)),
                     every=0.25)
    elapsed = time.monotonic() - t0
    assert job["status"] == "succeeded", job
    assert job["attempts"] >= 2, "the study was not claimed again after the kill: %s" % job
    result = http(base, "GET", "/api/jobs/%s/result" % study)
    rows = result["rows"]
    assert len(rows) == N_CASES, len(rows)
    assert all(r["status"] == "succeeded" for r in rows), [r for r in rows if r["status"] != "succeeded"][:3]
    assert all(r["outputs"]["steps"] == r["inputs"]["params.steps"] for r in rows)
    assert len({r["job"] for r in rows}) == N_CASES, "two cases share a job"

    # Exactly once, from the store: one job per case, one stored result each, no spec twice.
    n_jobs = int(sql(url, "SELECT COUNT(*) FROM jobs WHERE kind = 'selftest'"))
    n_ok = int(sql(url, "SELECT COUNT(*) FROM jobs WHERE kind = 'selftest' AND status = 'succeeded'"))
    n_specs = int(sql(url, "SELECT COUNT(DISTINCT spec) FROM jobs WHERE kind = 'selftest'"))
    n_results = int(sql(url, "SELECT COUNT(*) FROM results r JOIN jobs j ON j.id = r.job_id WHERE j.kind = 'selftest'"))
    n_links = int(sql(url, "SELECT COUNT(DISTINCT child_id) FROM study_cases WHERE study_id = '%s'" % study))
    retried = int(sql(url, "SELECT COUNT(*) FROM jobs WHERE kind = 'selftest' AND attempts > 1"))
    by_worker = sql(url, "SELECT worker, COUNT(*) FROM jobs WHERE kind = 'selftest' GROUP BY worker ORDER BY 1")
    print("study: %s after %.1f s; case jobs %d, succeeded %d, distinct specs %d, stored results %d, links %d; "
          "cases started twice (their worker killed) %d" % (job["status"], elapsed, n_jobs, n_ok, n_specs, n_results, n_links, retried))
    print("cases per worker:\n" + by_worker)
    for name, got in (("case jobs", n_jobs), ("succeeded", n_ok), ("distinct specs", n_specs),
                      ("stored results", n_results), ("links", n_links)):
        assert got == N_CASES, "%s: %d, expected %d" % (name, got, N_CASES)
    assert int(sql(url, "SELECT COUNT(*) FROM jobs WHERE status IN ('queued', 'running')")) == 0
    print("ok: %d cases, each finished exactly once, with a worker killed mid-run" % N_CASES)

    # Progress and cancellation of a job running in a worker, through the API process.
    # Every slot is idle now and polls only every 30 s: a job that starts within 10 s was
    # started on the store's word that it was queued.
    long = http(base, "POST", "/api/jobs?cache=false", {"kind": "selftest", "params": {"steps": 600, "step_ms": 50}})["id"]
    t_submit = time.monotonic()
    wait_until("a job submitted to idle workers to start on the store's word (they poll every %d s)" % IDLE_POLL_S, 10,
               lambda: http(base, "GET", "/api/jobs/" + long)["status"] == "running", every=0.05)
    print("ok: started %.2f s after its submission, on the store's word (idle poll every %d s)" % (time.monotonic() - t_submit, IDLE_POLL_S))
    j = wait_until("progress of a running job, read by the API process", 60,
                   lambda: (lambda j: j if j["status"] == "running" and j["progress"] > 0 else None)(http(base, "GET", "/api/jobs/" + long)))
    print("running elsewhere, seen by the API: progress %.3f (%s)" % (j["progress"], j["stage"]))
    c = http(base, "DELETE", "/api/jobs/" + long)
    assert c.get("cancel_requested") is True, c
    j = wait_until("the cancelled job to stop", 60,
                   lambda: (lambda j: j if j["status"] != "running" else None)(http(base, "GET", "/api/jobs/" + long)))
    assert j["status"] == "cancelled", j
    print("ok: cancelled through the API process, stopped by its worker")
    return 0


if __name__ == "__main__":
    sys.exit(main())
