%YAML:1.0
---
# Point Grey BumbleBee2 (BB2-03S2C), downsampled to 320x240: the paper's resolution.
# From the camera's Triclops .cal: FocalLength 0.800247 (normalised by image width),
# ImageCenter 0.5257 0.5234, BaseLine 0.120022 m. Rectified pinhole model, no distortion.
image_width: 320
image_height: 240
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 256.07904, 0., 168.224, 0., 256.07904, 125.616, 0., 0., 1. ]
baseline: 0.120022
