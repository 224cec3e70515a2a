#!/usr/bin/env python3
"""A flooder that reconnects: for SECONDS, a fresh TCP connection per request to a running
cdp-server (GET /healthz), counting the
answers by status. It shows what one address gets from the server when it does not take no for
an answer: before the per-address bucket, a fresh burst on every connection.

    python3 server/bench/reconnect_flood.py http://127.0.0.1:8080/ [--seconds 10]
"""
import argparse
import collections
import socket
import time
import urllib.parse


def one_http(host, port):
    with socket.create_connection((host, port), timeout=5) as s:
        s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
        data = b""
        while True:
            chunk = s.recv(4096)
            if not chunk:
                break
            data += chunk
    return data.split(b" ", 2)[1].decode() if data.startswith(b"HTTP/1.1 ") else "closed"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("url")
    ap.add_argument("--seconds", type=float, default=10)
    args = ap.parse_args()
    u = urllib.parse.urlparse(args.url)
    counts = collections.Counter()
    connections = 0
    end = time.time() + args.seconds
    while time.time() < end:
        connections += 1
        try:
            counts[one_http(u.hostname, u.port)] += 1
        except OSError as e:
            counts[type(e).__name__] += 1
    print(f"| connections | answers by status |")
    print(f"| --- | --- |")
    print(f"| {connections} in {args.seconds:g} s | " +
          ", ".join(f"{k}: {v}" for k, v in sorted(counts.items())) + " |")


if __name__ == "__main__":
    main()
