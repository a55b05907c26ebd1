%YAML:1.0
---
# An EXAMPLE calibration of a DJI/Ryze Tello's video stream (960x720): the camera_info published
# with the tello_ros project (github.com/clydemcqueen/tello_ros, tello_driver/cfg/camera_info.yaml,
# "plumb_bob" = OpenCV's k1 k2 p1 p2 k3), written here in the format of OpenCV's calibration
# sample and dfg-calibrate. It is ONE drone's calibration, not yours: lenses and their mounting
# differ between units, and five-point, triangulation and the map are only as good as these
# numbers. Calibrate your own drone (nodes/tello/README.md, "Fly it on a Tello") and point
# tello.calibration at the file dfg-calibrate writes. No avg_reprojection_error: unknown.
image_width: 960
image_height: 720
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 921.170702, 0., 459.904354, 0., 919.018377, 351.238301, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.033458, 0.105152, 0.001256, -0.006647, 0. ]
