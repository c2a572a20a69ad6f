# 64 boxes whose faces are shared in a controlled structure
# (written by sim/tools/make_many_assets.cc with K_PX K_PY K_MX K_MY K_TOP = 4 4 4 1 1):
# face f has K_f textures and the models are every combination, so each texture of
# face f is on N / K_f models and only the faces with K_f > 1 seen together name a
# model (name: m + each such face's texture index, in the order +x +y -x -y top).
# 0.32 x 0.32 x 0.36 m. Frame O: centre of the bottom face, z up.
models:
  - name: m000
    mesh: m000.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m001
    mesh: m001.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m002
    mesh: m002.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m003
    mesh: m003.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m010
    mesh: m010.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m011
    mesh: m011.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m012
    mesh: m012.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m013
    mesh: m013.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m020
    mesh: m020.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m021
    mesh: m021.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m022
    mesh: m022.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m023
    mesh: m023.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m030
    mesh: m030.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m031
    mesh: m031.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m032
    mesh: m032.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m033
    mesh: m033.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m100
    mesh: m100.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m101
    mesh: m101.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m102
    mesh: m102.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m103
    mesh: m103.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m110
    mesh: m110.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m111
    mesh: m111.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m112
    mesh: m112.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m113
    mesh: m113.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m120
    mesh: m120.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m121
    mesh: m121.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m122
    mesh: m122.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m123
    mesh: m123.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m130
    mesh: m130.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m131
    mesh: m131.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m132
    mesh: m132.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m133
    mesh: m133.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m200
    mesh: m200.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m201
    mesh: m201.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m202
    mesh: m202.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m203
    mesh: m203.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m210
    mesh: m210.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m211
    mesh: m211.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m212
    mesh: m212.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m213
    mesh: m213.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m220
    mesh: m220.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m221
    mesh: m221.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m222
    mesh: m222.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m223
    mesh: m223.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m230
    mesh: m230.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m231
    mesh: m231.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m232
    mesh: m232.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m233
    mesh: m233.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m300
    mesh: m300.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m301
    mesh: m301.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m302
    mesh: m302.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m303
    mesh: m303.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m310
    mesh: m310.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m311
    mesh: m311.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m312
    mesh: m312.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m313
    mesh: m313.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m320
    mesh: m320.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m321
    mesh: m321.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m322
    mesh: m322.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m323
    mesh: m323.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m330
    mesh: m330.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m331
    mesh: m331.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m332
    mesh: m332.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
  - name: m333
    mesh: m333.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.015625
