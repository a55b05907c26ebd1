#!/usr/bin/env python3
"""A scripted AR.Drone 2.0 on loopback for trying graphs without a drone.

Navdata (UDP): waits for the wake-up, sends one bootstrap packet, acknowledges every AT*CONFIG
(command-ACK state bit until AT*CTRL=..,5,0), then sends navdata demo packets (SDK 2.0 layout,
checksum) at the given rate; the flying bit follows AT*REF's take-off bit, the watchdog bit is set
when no AT command came for 0.25 s. AT (UDP): counts commands, checks that sequence numbers
increase (1 restarts), and measures the gaps between datagrams. Video (TCP, optional): serves an
H.264 Annex-B file in PaVE frames at the given fps, in a loop.

  python3 nodes/ar_drone2/tools/fake_ardrone2.py --seconds 6 [--video clip.h264] &
  dfg run graphs/ar_drone2_teleop.yaml --set drone.drone_ip=127.0.0.1 --set drone.bind_ip=127.0.0.1 \
      --set drone.navdata_port=35554 --set drone.at_port=35556 --set drone.video_port=35555 --duration 5
"""
import argparse
import collections
import select
import socket
import struct
import time

ap = argparse.ArgumentParser()
ap.add_argument("--seconds", type=float, default=10.0)
ap.add_argument("--navdata-port", type=int, default=35554)
ap.add_argument("--at-port", type=int, default=35556)
ap.add_argument("--video-port", type=int, default=35555)
ap.add_argument("--rate", type=float, default=15.0, help="navdata packets per second (demo: 15)")
ap.add_argument("--battery", type=int, default=80)
ap.add_argument("--video", default="", help="H.264 Annex-B file to serve (empty: no video)")
ap.add_argument("--fps", type=float, default=10.0)
ap.add_argument("--sway", type=float, default=0.0,
                help="sideways velocity (mm/s) reported in the navdata, its sign flipped every "
                     "2 s: a drone that sways, so that a key-image gate selects key images")
a = ap.parse_args()

ACK, FLY, DEMO, BOOT, WDG = 1 << 6, 1 << 0, 1 << 10, 1 << 11, 1 << 30


def navdata(state, seq, demo):
    p = struct.pack("<IIII", 0x55667788, state, seq, 0)
    if demo:
        vy = a.sway * (1.0 if int(seq / (2 * a.rate)) % 2 == 0 else -1.0)
        p += struct.pack("<HHII3fi3fI", 0, 148, 0x20000, a.battery, 0.0, 0.0, 0.0, 800, 0.0, vy, 0.0, 0)
        p += struct.pack("<9f3fII9f3f", *([1, 0, 0, 0, 1, 0, 0, 0, 1] + [0] * 3 + [0, 0] + [1, 0, 0, 0, 1, 0, 0, 0, 1] + [0] * 3))
    return p + struct.pack("<HHI", 0xFFFF, 8, sum(p) & 0xFFFFFFFF)


def access_units(data):
    """Annex-B stream -> access units (new unit at AUD/SPS/SEI or a slice with first_mb 0)."""
    starts, i = [], 0
    while True:
        i = data.find(b"\x00\x00\x01", i)
        if i < 0:
            break
        starts.append(i - 1 if i > 0 and data[i - 1] == 0 else i)
        i += 3
    units, cur, has_slice = [], b"", False
    for k, b in enumerate(starts):
        e = starts[k + 1] if k + 1 < len(starts) else len(data)
        h = b + 3 if data[b + 2] == 1 else b + 4
        t = data[h] & 0x1F
        sl = t in (1, 5)
        if has_slice and (t in (9, 7, 6) or (sl and data[h + 1] & 0x80)):
            units.append(cur)
            cur, has_slice = b"", False
        cur += data[b:e]
        has_slice = has_slice or sl
    if cur:
        units.append(cur)
    return units


def pave(n, payload):
    h = struct.pack("<4sBBHIHHHHIIBBBBIIHBBBBHI12s", b"PaVE", 3, 4, 64, len(payload), 640, 368, 640, 360,
                    n, int(n * 1000 / a.fps), 1, 0, 1 if n == 0 else 3, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, b"\0" * 12)
    assert len(h) == 64
    return h + payload


nav = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
nav.bind(("127.0.0.1", a.navdata_port))
at = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
at.bind(("127.0.0.1", a.at_port))
vid = None
units = []
if a.video:
    units = access_units(open(a.video, "rb").read())
    vid = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    vid.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    vid.bind(("127.0.0.1", a.video_port))
    vid.listen(1)
client, vclient = None, None
state, seq, acking, flying = BOOT, 0, False, False
last_at_seq, bad_seq, gaps, last_at, names = 0, 0, [], None, collections.Counter()
refs = collections.Counter()
wakeups, frames_sent = 0, 0
t0 = time.time()
next_nav, next_frame = t0, t0
while time.time() - t0 < a.seconds:
    socks = [nav, at] + ([vid] if vid and not vclient else [])
    r, _, _ = select.select(socks, [], [], 0.002)
    now = time.time()
    if nav in r:
        _, client = nav.recvfrom(64)
        wakeups += 1
        if state & BOOT:
            seq += 1
            nav.sendto(navdata(state, seq, False), client)
    if at in r:
        d = at.recv(2048).decode(errors="replace")
        if last_at is not None:
            gaps.append(now - last_at)
        last_at = now
        for line in d.split("\r"):
            if not line:
                continue
            name, _, args = line.partition("=")
            names[name] += 1
            parts = args.split(",")
            s = int(parts[0])
            if s != 1 and s <= last_at_seq:
                bad_seq += 1
            last_at_seq = s
            if name == "AT*CONFIG":
                state |= ACK
                if "navdata_demo" in args and "TRUE" in args:
                    state = (state & ~BOOT) | DEMO
            elif name == "AT*CTRL" and parts[1] == "5":
                state &= ~ACK
            elif name == "AT*REF":
                bits = int(parts[1])
                refs["takeoff" if bits & 0x200 else "emergency" if bits & 0x100 else "land"] += 1
                flying = bool(bits & 0x200)
            elif name == "AT*COMWDG":
                state &= ~WDG
    if last_at is not None and now - last_at > 0.25:
        state |= WDG
    state = (state | FLY) if flying else (state & ~FLY)
    if client and not (state & BOOT) and now >= next_nav:
        seq += 1
        nav.sendto(navdata(state, seq, True), client)
        next_nav += 1.0 / a.rate
    if vid and vid in r:
        vclient, _ = vid.accept()
    if vclient and units and now >= next_frame:
        try:
            vclient.sendall(pave(frames_sent, units[frames_sent % len(units)]))
        except OSError:
            vclient = None
        frames_sent += 1
        next_frame += 1.0 / a.fps
print("wake-ups:", wakeups, "navdata sent:", seq, "video frames sent:", frames_sent)
print("AT commands:", dict(names), "REF:", dict(refs), "sequence violations:", bad_seq)
if gaps:
    gaps.sort()
    print("AT datagram gaps (ms): median %.1f, p99 %.1f, max %.1f over %d" % (
        1000 * gaps[len(gaps) // 2], 1000 * gaps[int(len(gaps) * 0.99)], 1000 * gaps[-1], len(gaps)))
