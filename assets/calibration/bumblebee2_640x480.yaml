%YAML:1.0
---
# Point Grey BumbleBee2 at full 640x480 (same Triclops values as bumblebee2_320x240.yaml).
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 512.15808, 0., 336.448, 0., 512.15808, 251.232, 0., 0., 1. ]
baseline: 0.120022
