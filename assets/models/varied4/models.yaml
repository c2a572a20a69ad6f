# Four boxes unlike box4 (written by sim/tools/make_varied4_assets.cc):
# procedural photographic-looking textures, 0.36 x 0.24 x 0.30 m. Faces +x, +y,
# -x and the top are identical across the models; the -y face
# (distinguishing_normal) differs. Frame O: centre of the bottom face, z up.
models:
  - name: moss
    mesh: moss.obj
    size: [0.36, 0.24, 0.3]
    prior: 0.25
    distinguishing_normal: [0, -1, 0]
  - name: rust
    mesh: rust.obj
    size: [0.36, 0.24, 0.3]
    prior: 0.25
    distinguishing_normal: [0, -1, 0]
  - name: marble
    mesh: marble.obj
    size: [0.36, 0.24, 0.3]
    prior: 0.25
    distinguishing_normal: [0, -1, 0]
  - name: plum
    mesh: plum.obj
    size: [0.36, 0.24, 0.3]
    prior: 0.25
    distinguishing_normal: [0, -1, 0]
