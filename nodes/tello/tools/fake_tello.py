#!/usr/bin/env python3
"""A scripted Tello on loopback for trying graphs without a drone.

Answers every non-rc command with "ok", sends a state datagram (SDK 2.0 layout) at 10 Hz to the
state port, runs for the given seconds and prints what it received. With --video FILE (an H.264
Annex-B stream, e.g. from ffmpeg -f h264) it also streams that file, looped, to the video port
after `streamon`, the way a Tello does: one frame per 1/fps s, each in 1460-byte datagrams (the
last one shorter). Frames are found at access unit delimiters (ffmpeg's libx264: -x264-params
aud=1) or, without them, at the start of each picture's first slice.

  python3 nodes/tello/tools/fake_tello.py 6 &
  dfg run graphs/tello_teleop.yaml --set tello.drone_ip=127.0.0.1 --set tello.bind_ip=127.0.0.1 \
      --set tello.command_port=38889 --set tello.state_port=38890 --duration 5

  ffmpeg -f lavfi -i testsrc2=size=960x720:rate=30 -t 4 -c:v libx264 -g 30 -bf 0 \
      -x264-params aud=1 -f h264 /tmp/clip.h264
  python3 nodes/tello/tools/fake_tello.py 8 --video /tmp/clip.h264 --video-port 31111 &
  dfg run graphs/tello_assisted.yaml --set tello.drone_ip=127.0.0.1 --set tello.bind_ip=127.0.0.1 \
      --set tello.command_port=38889 --set tello.state_port=38890 --set tello.video_port=31111 \
      --set teleop.input_fd=0 --duration 6 < /dev/null
"""
import argparse
import collections
import socket
import time

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("seconds", nargs="?", type=float, default=10.0)
ap.add_argument("cmd_port", nargs="?", type=int, default=38889)
ap.add_argument("state_port", nargs="?", type=int, default=38890)
ap.add_argument("battery", nargs="?", type=int, default=80)
ap.add_argument("--video", help="H.264 Annex-B file streamed after streamon")
ap.add_argument("--video-port", type=int, default=11111)
ap.add_argument("--fps", type=float, default=30.0)
args = ap.parse_args()


def access_units(data):
    """Split an Annex-B stream into frames: at AUDs if it has them, else at first slices."""
    starts = []  # (offset of the start code, NAL type, first byte after the header)
    i = data.find(b"\x00\x00\x01")
    while i >= 0 and i + 4 < len(data):
        begin = i - 1 if i > 0 and data[i - 1] == 0 else i
        starts.append((begin, data[i + 3] & 0x1F, data[i + 4]))
        i = data.find(b"\x00\x00\x01", i + 3)
    if any(t == 9 for _, t, _ in starts):
        cuts = [b for b, t, _ in starts if t == 9]
    else:
        # a new picture: SPS/PPS/SEI before a slice, or a slice with first_mb_in_slice = 0
        # (its exp-Golomb code is a single 1 bit: the first payload byte's top bit is set)
        cuts, pending = [], None
        for b, t, first in starts:
            if t in (6, 7, 8) and pending is None:
                pending = b
            elif t in (1, 5) and first & 0x80:
                cuts.append(pending if pending is not None else b)
                pending = None
            elif t in (1, 5):
                pending = None
    cuts = sorted(set(cuts))
    return [data[a:b] for a, b in zip(cuts, cuts[1:] + [len(data)])]


frames = []
if args.video:
    with open(args.video, "rb") as f:
        frames = access_units(f.read())
    print("video: %d frames from %s" % (len(frames), args.video))

cmd = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
cmd.bind(("127.0.0.1", args.cmd_port))
cmd.settimeout(0.002)
st = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
state = ("pitch:0;roll:0;yaw:0;vgx:0;vgy:0;vgz:0;templ:60;temph:62;tof:10;h:0;bat:%d;"
         "baro:1.00;time:0;agx:0.00;agy:0.00;agz:-1000.00;\r\n" % args.battery).encode()
t0 = time.time()
next_state = t0
next_frame = None  # set by streamon
frame_index = 0
sent_frames = 0
got = []
while time.time() - t0 < args.seconds:
    try:
        data, addr = cmd.recvfrom(2048)
        text = data.decode(errors="replace")
        got.append((round(time.time() - t0, 2), text))
        if not text.startswith("rc "):
            cmd.sendto(b"ok", addr)
        if text == "streamon" and frames and next_frame is None:
            next_frame = time.time()
    except socket.timeout:
        pass
    now = time.time()
    if now >= next_state:
        st.sendto(state, ("127.0.0.1", args.state_port))
        next_state += 0.1
    if next_frame is not None and now >= next_frame:
        au = frames[frame_index % len(frames)]
        for k in range(0, len(au), 1460):
            st.sendto(au[k:k + 1460], ("127.0.0.1", args.video_port))
        frame_index += 1
        sent_frames += 1
        next_frame += 1.0 / args.fps
print("commands:", [g for g in got if not g[1].startswith("rc ")])
print("rc (most common):", collections.Counter(t for _, t in got if t.startswith("rc ")).most_common(6))
if frames:
    print("video frames sent:", sent_frames)
