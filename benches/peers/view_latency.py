#!/usr/bin/env python3
"""Latency of `blobtree view`, timed as a page sees it.

For each scene (a copy in a temporary folder, so that it can be saved):
start `blobtree view --port 0`, listen on its event stream as the page
does, then save the file again and again and time, from the moment the
file is written:

- the coarse picture (the page's first pass, 1/8 of an 800x600 view in
  each direction) received: the scene read again, traced and sent;
- the full 800x600 picture received after it (the page's second pass);

then orbit: coarse pictures one after another, each from a new camera, as
fast as they come back (frames per second); then idle: the server's CPU
time over 10 s with a page listening and nothing changing.

The client here plays the page's part over HTTP (the same requests the
page makes, in the same order); the browser's own decoding of a 100x75
PNG is not in the figures.

    python3 benches/peers/view_latency.py [--blobtree target/release/blobtree] [--saves 15] [SCENE...]

Default scenes: data/scenes/blobs_N1000.ron and the built-in default
scene's file (crates/scene/src/builtin/default.ron). 2 threads
(RAYON_NUM_THREADS=2) unless the environment says otherwise.
"""

import argparse
import json
import math
import os
import queue
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
W, H, COARSE = 800, 600, 8


def request(port, path):
    """GET path; returns (status, headers, body)."""
    s = socket.create_connection(("127.0.0.1", port))
    s.sendall(f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nConnection: close\r\n\r\n".encode())
    data = b""
    while True:
        chunk = s.recv(1 << 16)
        if not chunk:
            break
        data += chunk
    s.close()
    head, _, body = data.partition(b"\r\n\r\n")
    lines = head.decode().split("\r\n")
    status = int(lines[0].split()[1])
    headers = {k.lower(): v.strip() for k, _, v in (l.partition(":") for l in lines[1:])}
    return status, headers, body


def listen(port, token, events):
    """Puts (arrival time, data) of each `scene` event on `events`."""
    s = socket.create_connection(("127.0.0.1", port))
    s.sendall(f"GET /api/events?token={token} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n\r\n".encode())
    f = s.makefile("rb")
    for raw in f:
        line = raw.decode().rstrip("\n")
        if line.startswith("data: "):
            events.put((time.perf_counter(), json.loads(line[6:])))


def camera_param(cam, angle):
    p, l = cam["position"], cam["look_at"]
    off = [p[i] - l[i] for i in range(3)]
    c, s = math.cos(angle), math.sin(angle)
    off = [c * off[0] + s * off[2], off[1], -s * off[0] + c * off[2]]
    pos = [l[i] + off[i] for i in range(3)]
    return ",".join(str(v) for v in pos + l + cam["up"] + [cam["fov"]])


def measure(blobtree, scene, saves):
    tmp = tempfile.mkdtemp(prefix="blobtree-view-latency-")
    copy = os.path.join(tmp, os.path.basename(scene))
    shutil.copyfile(scene, copy)
    text = open(copy).read()
    env = dict(os.environ)
    env.setdefault("RAYON_NUM_THREADS", "2")
    proc = subprocess.Popen([blobtree, "view", copy, "--port", "0"], stdout=subprocess.PIPE, env=env, text=True)
    try:
        url = next(w for w in proc.stdout.readline().split() if w.startswith("http://"))
        u = urllib.parse.urlparse(url)
        port, token = u.port, urllib.parse.parse_qs(u.query)["token"][0]
        events = queue.Queue()
        threading.Thread(target=listen, args=(port, token, events), daemon=True).start()
        _, first = events.get(timeout=30)
        cam = first["scene"]["camera"]

        def frame(scale, cam_param=None, page="bench"):
            q = {"token": token, "page": page, "w": W, "h": H, "scale": scale}
            if cam_param:
                q["cam"] = cam_param
            status, headers, body = request(port, "/api/frame?" + urllib.parse.urlencode(q))
            assert status == 200, (status, body[:200])
            return headers

        frame(COARSE)
        frame(1)
        coarse, full = [], []
        for i in range(saves):
            time.sleep(0.3)
            t0 = time.perf_counter()
            with open(copy, "w") as f:
                f.write(text + f"\n// save {i}\n")
            _, e = events.get(timeout=30)
            assert e["error"] is None, e["error"]
            frame(COARSE)
            t1 = time.perf_counter()
            frame(1)
            t2 = time.perf_counter()
            coarse.append((t1 - t0) * 1e3)
            full.append((t2 - t0) * 1e3)
        n, start = 40, time.perf_counter()
        for k in range(n):
            frame(COARSE, camera_param(cam, 0.05 * (k + 1)))
        fps = n / (time.perf_counter() - start)
        time.sleep(1.0)
        tick = os.sysconf("SC_CLK_TCK")

        def cpu():
            f = open(f"/proc/{proc.pid}/stat").read().rsplit(")", 1)[1].split()
            return (int(f[11]) + int(f[12])) / tick

        c0, w0 = cpu(), time.perf_counter()
        time.sleep(10.0)
        idle = 100.0 * (cpu() - c0) / (time.perf_counter() - w0)
        return coarse, full, fps, idle
    finally:
        proc.terminate()
        proc.wait()
        shutil.rmtree(tmp, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--blobtree", default=os.path.join(ROOT, "target/release/blobtree"))
    ap.add_argument("--saves", type=int, default=15)
    ap.add_argument("scenes", nargs="*")
    a = ap.parse_args()
    scenes = a.scenes or [
        os.path.join(ROOT, "data/scenes/blobs_N1000.ron"),
        os.path.join(ROOT, "crates/scene/src/builtin/default.ron"),
    ]
    print(f"blobtree view latency, {W}x{H} view, coarse 1/{COARSE}, RAYON_NUM_THREADS={os.environ.get('RAYON_NUM_THREADS', '2')}")
    for s in scenes:
        coarse, full, fps, idle = measure(a.blobtree, s, a.saves)
        name = os.path.relpath(s, ROOT)
        med = statistics.median
        print(f"{name}:")
        print(f"  save -> coarse picture: median {med(coarse):.0f} ms, max {max(coarse):.0f} ms over {len(coarse)} saves (target <= 150 ms)")
        print(f"  save -> full {W}x{H} picture: median {med(full):.0f} ms, max {max(full):.0f} ms (target <= 1500 ms)")
        print(f"  orbit: {fps:.1f} coarse frames per second (target >= 10)")
        print(f"  idle: {idle:.2f} % CPU over 10 s with a page listening (target 0 %)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
