#!/usr/bin/env python3
"""A scripted Tello on loopback for trying graphs without a drone.

Answers every non-rc command with "ok", sends a state datagram (SDK 2.0 layout) at 10 Hz to the
state port, runs for the given seconds and prints what it received.

  python3 nodes/tello/tools/fake_tello.py 6 &
  dfg run graphs/tello_assisted.yaml --set tello.drone_ip=127.0.0.1 --set tello.bind_ip=127.0.0.1 \
      --set tello.command_port=38889 --set tello.state_port=38890 --duration 5
"""
import collections
import socket
import sys
import time

seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 10.0
cmd_port = int(sys.argv[2]) if len(sys.argv) > 2 else 38889
state_port = int(sys.argv[3]) if len(sys.argv) > 3 else 38890
bat = int(sys.argv[4]) if len(sys.argv) > 4 else 80

cmd = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
cmd.bind(("127.0.0.1", cmd_port))
cmd.settimeout(0.01)
st = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
state = ("pitch:0;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;templ:60;temph:62;tof:10;h:0;bat:%d;"
         "baro:1.00;time:0;agx:0.00;agy:0.00;agz:-1000.00;\r\n" % bat).encode()
t0 = time.time()
next_state = t0
got = []
while time.time() - t0 < seconds:
    try:
        data, addr = cmd.recvfrom(2048)
        text = data.decode(errors="replace")
        got.append((round(time.time() - t0, 2), text))
        if not text.startswith("rc "):
            cmd.sendto(b"ok", addr)
    except socket.timeout:
        pass
    if time.time() >= next_state:
        st.sendto(state, ("127.0.0.1", state_port))
        next_state += 0.1
print("commands:", [g for g in got if not g[1].startswith("rc ")])
print("rc (most common):", collections.Counter(t for _, t in got if t.startswith("rc ")).most_common(6))
