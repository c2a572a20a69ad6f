# Four hexagonal prisms, a shape that is not a box (written by
# sim/tools/make_prisms4_assets.cc): circumradius 0.18 m, 0.34 m tall, sides
# 0.18 m wide. Five sides and the top are identical across the models; the
# side facing +x (distinguishing_normal) differs. `size` is the bounding box.
# Frame O: centre of the bottom face, z up.
models:
  - name: hex_amber
    mesh: hex_amber.obj
    size: [0.311769, 0.36, 0.34]
    prior: 0.25
    distinguishing_normal: [1, 0, 0]
  - name: hex_blue
    mesh: hex_blue.obj
    size: [0.311769, 0.36, 0.34]
    prior: 0.25
    distinguishing_normal: [1, 0, 0]
  - name: hex_green
    mesh: hex_green.obj
    size: [0.311769, 0.36, 0.34]
    prior: 0.25
    distinguishing_normal: [1, 0, 0]
  - name: hex_violet
    mesh: hex_violet.obj
    size: [0.311769, 0.36, 0.34]
    prior: 0.25
    distinguishing_normal: [1, 0, 0]
