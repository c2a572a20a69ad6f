# 16 boxes whose faces are shared in a controlled structure
# (written by sim/tools/make_many_assets.cc with K_PX K_PY K_MX K_MY K_TOP = 4 4 1 1 1):
# face f has K_f textures and the models are every combination, so each texture of
# face f is on N / K_f models and only the faces with K_f > 1 seen together name a
# model (name: m + each such face's texture index, in the order +x +y -x -y top).
# 0.32 x 0.32 x 0.36 m. Frame O: centre of the bottom face, z up.
models:
  - name: m00
    mesh: m00.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m01
    mesh: m01.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m02
    mesh: m02.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m03
    mesh: m03.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m10
    mesh: m10.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m11
    mesh: m11.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m12
    mesh: m12.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m13
    mesh: m13.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m20
    mesh: m20.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m21
    mesh: m21.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m22
    mesh: m22.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m23
    mesh: m23.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m30
    mesh: m30.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m31
    mesh: m31.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m32
    mesh: m32.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
  - name: m33
    mesh: m33.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.0625
