#!/usr/bin/env bash
# Resident memory of the drone-side process of a split graph with a real-drone node
# (split_ardrone2.yaml: ar_drone2, pose_integrator, key_image_gate, controller and the DDS link on
# host `drone`; the vision chain, map and query server on host `ground`), against the scripted
# AR.Drone of nodes/ar_drone2/tools/fake_ardrone2.py on loopback, swaying so that the gate sends
# key images over DDS. Prints the drone process's maximum resident set size (GNU time) and both
# hosts' node tables. The fake drone's clip is a test pattern that does not move with the
# navdata, so the ground's chain finds few points: the load here is the drone side's.
#
#   tools/drone_memory/run.sh [SECONDS]        # default 20 s; needs build/bin/dfg, ffmpeg
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
dfg=${DFG_BIN:-$repo/build/bin/dfg}
secs=${1:-20}
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT
for tool in ffmpeg /usr/bin/time; do
  command -v "$tool" >/dev/null || { echo "drone_memory: $tool not found" >&2; exit 2; }
done
# A 3 s test clip (the fake loops it) and a calibration for its 640x360 frames.
ffmpeg -hide_banner -loglevel error -y -f lavfi -i testsrc=size=640x360:rate=10 -t 3 \
  -pix_fmt yuv420p -c:v libx264 -profile:v baseline -bf 0 -g 10 -f h264 "$work/clip.h264"
mkdir -p "$work/calibration"
cp "$here/split_ardrone2.yaml" "$work/"
cat > "$work/calibration/ardrone2_front.yaml" <<'YAML'
%YAML:1.0
---
image_width: 640
image_height: 360
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 565.0, 0., 319.5, 0., 565.0, 179.5, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.25, 0.06, 0.0005, -0.0003, 0. ]
avg_reprojection_error: 0.3
YAML
link=(--set source.drone_ip=127.0.0.1 --set source.bind_ip=127.0.0.1
      --set source.navdata_port=35554 --set source.at_port=35556 --set source.video_port=35555)
python3 "$repo/nodes/ar_drone2/tools/fake_ardrone2.py" --seconds "$((secs + 4))" \
  --video "$work/clip.h264" --sway 400 > "$work/fake.log" 2>&1 &
sleep 0.5
"$dfg" run "$work/split_ardrone2.yaml" --host ground --duration "$((secs + 2))" \
  > "$work/ground.log" 2>&1 &
ground=$!
/usr/bin/time -v "$dfg" run "$work/split_ardrone2.yaml" --host drone "${link[@]}" \
  --duration "$secs" > "$work/drone.out" 2> "$work/drone.err"
wait "$ground" || true
echo "== drone host =="
sed -n '/^collision_avoidance_split_ardrone2 host drone/,$p' "$work/drone.err" | grep -v "^\s*[A-Z][a-z].*: " || true
grep -E "Maximum resident set size|Elapsed \(wall" "$work/drone.err"
echo "== ground host =="
sed -n '/^collision_avoidance_split_ardrone2 host ground/,$p' "$work/ground.log"
