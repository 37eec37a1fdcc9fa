#!/usr/bin/env python3
"""Health latency while slow clients hold connections open (issue 12, item 7), and the
keep-alive round trip (item 9). Standard library only.

    python3 bench/slow_clients.py --port 8080 [--slow 1000] [--probes 200]

Opens --slow sockets to the server; half send a partial request line and then one byte every
4 s (a slowloris trickle), half send nothing. Meanwhile it probes GET /api/health on a fresh
connection --probes times and prints p50/p99/max, then the latency of requests 2..N on one
keep-alive connection.
"""
import argparse
import socket
import statistics
import threading
import time


def percentile(xs, p):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(round(p / 100.0 * (len(xs) - 1))))]


def trickle(socks, stop):
    payload = b"X-Slow: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\r\n"
    i = 0
    while not stop.is_set():
        for s in socks:
            try:
                s.send(payload[i % len(payload):i % len(payload) + 1])
            except OSError:
                pass
        i += 1
        stop.wait(4.0)


def get(sock, host, port, path="/api/health"):
    sock.sendall(f"GET {path} HTTP/1.1\r\nHost: {host}:{port}\r\n\r\n".encode())
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = sock.recv(65536)
        if not chunk:
            raise ConnectionError("closed")
        data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    length = 0
    for line in head.split(b"\r\n"):
        if line.lower().startswith(b"content-length:"):
            length = int(line.split(b":")[1])
    while len(body) < length:
        body += sock.recv(65536)
    return int(head.split(b" ")[1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--host", default="127.0.0.1")
    ap.add_argument("--port", type=int, default=8080)
    ap.add_argument("--slow", type=int, default=1000)
    ap.add_argument("--probes", type=int, default=200)
    a = ap.parse_args()

    slow = []
    for i in range(a.slow):
        s = socket.create_connection((a.host, a.port))
        if i % 2 == 0:
            s.send(b"GET /api/health HTTP/1.1\r\nHost: x\r\n")
            slow.append(s)
        else:
            slow.append(s)
    stop = threading.Event()
    t = threading.Thread(target=trickle, args=([s for i, s in enumerate(slow) if i % 2 == 0], stop), daemon=True)
    t.start()
    time.sleep(0.5)

    lat, failures = [], 0
    for _ in range(a.probes):
        t0 = time.perf_counter()
        try:
            with socket.create_connection((a.host, a.port), timeout=10) as s:
                s.settimeout(10)
                if get(s, a.host, a.port) != 200:
                    failures += 1
        except OSError:
            failures += 1
        lat.append((time.perf_counter() - t0) * 1000)
    print(f"health with {a.slow} slow sockets: p50 {statistics.median(lat):.2f} ms, "
          f"p99 {percentile(lat, 99):.2f} ms, max {max(lat):.2f} ms, failures {failures}/{a.probes}")

    with socket.create_connection((a.host, a.port), timeout=10) as s:
        s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        get(s, a.host, a.port)
        ka = []
        for _ in range(200):
            t0 = time.perf_counter()
            get(s, a.host, a.port)
            ka.append((time.perf_counter() - t0) * 1000)
    print(f"keep-alive requests 2..201: p50 {statistics.median(ka):.3f} ms, p99 {percentile(ka, 99):.3f} ms")
    stop.set()
    for s in slow:
        s.close()


if __name__ == "__main__":
    main()
