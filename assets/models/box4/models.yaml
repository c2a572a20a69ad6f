# The paper's four box models (written by sim/tools/make_box4_assets.cc).
# Faces -x, +y, -y and the top are identical across the models; the +x face
# (distinguishing_normal) differs. Frame O: centre of the bottom face, z up.
models:
  - name: box1
    mesh: box1.obj
    size: [0.3, 0.3, 0.4]
    prior: 0.25
    distinguishing_normal: [1, 0, 0]
  - name: box2
    mesh: box2.obj
    size: [0.3, 0.3, 0.4]
    prior: 0.25
    distinguishing_normal: [1, 0, 0]
  - name: box3
    mesh: box3.obj
    size: [0.3, 0.3, 0.4]
    prior: 0.25
    distinguishing_normal: [1, 0, 0]
  - name: box4
    mesh: box4.obj
    size: [0.3, 0.3, 0.4]
    prior: 0.25
    distinguishing_normal: [1, 0, 0]
