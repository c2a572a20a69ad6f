# Four boxes no single face names (written by sim/tools/make_pairs4_assets.cc):
# +x is texture A or B, +y is C or D, the models are pair_ac, pair_ad, pair_bc,
# pair_bd; -x, -y and the top are identical across the models. Both +x and +y
# must be seen to tell a model, so there is no distinguishing_normal.
# 0.32 x 0.28 x 0.34 m. Frame O: centre of the bottom face, z up.
models:
  - name: pair_ac
    mesh: pair_ac.obj
    size: [0.32, 0.28, 0.34]
    prior: 0.25
  - name: pair_ad
    mesh: pair_ad.obj
    size: [0.32, 0.28, 0.34]
    prior: 0.25
  - name: pair_bc
    mesh: pair_bc.obj
    size: [0.32, 0.28, 0.34]
    prior: 0.25
  - name: pair_bd
    mesh: pair_bd.obj
    size: [0.32, 0.28, 0.34]
    prior: 0.25
