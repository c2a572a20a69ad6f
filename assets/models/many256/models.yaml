# 256 boxes whose faces are shared in a controlled structure
# (written by sim/tools/make_many_assets.cc with K_PX K_PY K_MX K_MY K_TOP = 4 4 4 4 1):
# face f has K_f textures and the models are every combination, so each texture of
# face f is on N / K_f models and only the faces with K_f > 1 seen together name a
# model (name: m + each such face's texture index, in the order +x +y -x -y top).
# 0.32 x 0.32 x 0.36 m. Frame O: centre of the bottom face, z up.
models:
  - name: m0000
    mesh: m0000.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0001
    mesh: m0001.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0002
    mesh: m0002.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0003
    mesh: m0003.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0010
    mesh: m0010.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0011
    mesh: m0011.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0012
    mesh: m0012.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0013
    mesh: m0013.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0020
    mesh: m0020.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0021
    mesh: m0021.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0022
    mesh: m0022.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0023
    mesh: m0023.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0030
    mesh: m0030.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0031
    mesh: m0031.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0032
    mesh: m0032.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0033
    mesh: m0033.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0100
    mesh: m0100.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0101
    mesh: m0101.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0102
    mesh: m0102.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0103
    mesh: m0103.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0110
    mesh: m0110.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0111
    mesh: m0111.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0112
    mesh: m0112.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0113
    mesh: m0113.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0120
    mesh: m0120.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0121
    mesh: m0121.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0122
    mesh: m0122.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0123
    mesh: m0123.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0130
    mesh: m0130.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0131
    mesh: m0131.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0132
    mesh: m0132.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0133
    mesh: m0133.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0200
    mesh: m0200.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0201
    mesh: m0201.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0202
    mesh: m0202.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0203
    mesh: m0203.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0210
    mesh: m0210.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0211
    mesh: m0211.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0212
    mesh: m0212.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0213
    mesh: m0213.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0220
    mesh: m0220.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0221
    mesh: m0221.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0222
    mesh: m0222.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0223
    mesh: m0223.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0230
    mesh: m0230.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0231
    mesh: m0231.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0232
    mesh: m0232.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0233
    mesh: m0233.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0300
    mesh: m0300.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0301
    mesh: m0301.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0302
    mesh: m0302.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0303
    mesh: m0303.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0310
    mesh: m0310.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0311
    mesh: m0311.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0312
    mesh: m0312.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0313
    mesh: m0313.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0320
    mesh: m0320.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0321
    mesh: m0321.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0322
    mesh: m0322.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0323
    mesh: m0323.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0330
    mesh: m0330.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0331
    mesh: m0331.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0332
    mesh: m0332.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m0333
    mesh: m0333.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1000
    mesh: m1000.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1001
    mesh: m1001.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1002
    mesh: m1002.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1003
    mesh: m1003.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1010
    mesh: m1010.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1011
    mesh: m1011.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1012
    mesh: m1012.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1013
    mesh: m1013.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1020
    mesh: m1020.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1021
    mesh: m1021.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1022
    mesh: m1022.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1023
    mesh: m1023.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1030
    mesh: m1030.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1031
    mesh: m1031.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1032
    mesh: m1032.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1033
    mesh: m1033.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1100
    mesh: m1100.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1101
    mesh: m1101.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1102
    mesh: m1102.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1103
    mesh: m1103.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1110
    mesh: m1110.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1111
    mesh: m1111.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1112
    mesh: m1112.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1113
    mesh: m1113.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1120
    mesh: m1120.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1121
    mesh: m1121.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1122
    mesh: m1122.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1123
    mesh: m1123.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1130
    mesh: m1130.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1131
    mesh: m1131.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1132
    mesh: m1132.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1133
    mesh: m1133.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1200
    mesh: m1200.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1201
    mesh: m1201.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1202
    mesh: m1202.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1203
    mesh: m1203.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1210
    mesh: m1210.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1211
    mesh: m1211.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1212
    mesh: m1212.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1213
    mesh: m1213.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1220
    mesh: m1220.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1221
    mesh: m1221.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1222
    mesh: m1222.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1223
    mesh: m1223.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1230
    mesh: m1230.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1231
    mesh: m1231.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1232
    mesh: m1232.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1233
    mesh: m1233.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1300
    mesh: m1300.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1301
    mesh: m1301.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1302
    mesh: m1302.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1303
    mesh: m1303.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1310
    mesh: m1310.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1311
    mesh: m1311.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1312
    mesh: m1312.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1313
    mesh: m1313.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1320
    mesh: m1320.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1321
    mesh: m1321.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1322
    mesh: m1322.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1323
    mesh: m1323.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1330
    mesh: m1330.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1331
    mesh: m1331.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1332
    mesh: m1332.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m1333
    mesh: m1333.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2000
    mesh: m2000.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2001
    mesh: m2001.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2002
    mesh: m2002.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2003
    mesh: m2003.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2010
    mesh: m2010.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2011
    mesh: m2011.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2012
    mesh: m2012.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2013
    mesh: m2013.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2020
    mesh: m2020.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2021
    mesh: m2021.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2022
    mesh: m2022.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2023
    mesh: m2023.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2030
    mesh: m2030.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2031
    mesh: m2031.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2032
    mesh: m2032.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2033
    mesh: m2033.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2100
    mesh: m2100.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2101
    mesh: m2101.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2102
    mesh: m2102.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2103
    mesh: m2103.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2110
    mesh: m2110.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2111
    mesh: m2111.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2112
    mesh: m2112.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2113
    mesh: m2113.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2120
    mesh: m2120.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2121
    mesh: m2121.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2122
    mesh: m2122.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2123
    mesh: m2123.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2130
    mesh: m2130.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2131
    mesh: m2131.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2132
    mesh: m2132.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2133
    mesh: m2133.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2200
    mesh: m2200.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2201
    mesh: m2201.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2202
    mesh: m2202.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2203
    mesh: m2203.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2210
    mesh: m2210.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2211
    mesh: m2211.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2212
    mesh: m2212.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2213
    mesh: m2213.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2220
    mesh: m2220.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2221
    mesh: m2221.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2222
    mesh: m2222.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2223
    mesh: m2223.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2230
    mesh: m2230.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2231
    mesh: m2231.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2232
    mesh: m2232.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2233
    mesh: m2233.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2300
    mesh: m2300.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2301
    mesh: m2301.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2302
    mesh: m2302.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2303
    mesh: m2303.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2310
    mesh: m2310.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2311
    mesh: m2311.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2312
    mesh: m2312.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2313
    mesh: m2313.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2320
    mesh: m2320.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2321
    mesh: m2321.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2322
    mesh: m2322.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2323
    mesh: m2323.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2330
    mesh: m2330.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2331
    mesh: m2331.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2332
    mesh: m2332.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m2333
    mesh: m2333.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3000
    mesh: m3000.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3001
    mesh: m3001.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3002
    mesh: m3002.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3003
    mesh: m3003.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3010
    mesh: m3010.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3011
    mesh: m3011.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3012
    mesh: m3012.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3013
    mesh: m3013.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3020
    mesh: m3020.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3021
    mesh: m3021.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3022
    mesh: m3022.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3023
    mesh: m3023.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3030
    mesh: m3030.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3031
    mesh: m3031.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3032
    mesh: m3032.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3033
    mesh: m3033.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3100
    mesh: m3100.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3101
    mesh: m3101.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3102
    mesh: m3102.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3103
    mesh: m3103.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3110
    mesh: m3110.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3111
    mesh: m3111.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3112
    mesh: m3112.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3113
    mesh: m3113.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3120
    mesh: m3120.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3121
    mesh: m3121.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3122
    mesh: m3122.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3123
    mesh: m3123.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3130
    mesh: m3130.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3131
    mesh: m3131.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3132
    mesh: m3132.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3133
    mesh: m3133.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3200
    mesh: m3200.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3201
    mesh: m3201.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3202
    mesh: m3202.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3203
    mesh: m3203.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3210
    mesh: m3210.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3211
    mesh: m3211.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3212
    mesh: m3212.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3213
    mesh: m3213.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3220
    mesh: m3220.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3221
    mesh: m3221.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3222
    mesh: m3222.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3223
    mesh: m3223.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3230
    mesh: m3230.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3231
    mesh: m3231.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3232
    mesh: m3232.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3233
    mesh: m3233.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3300
    mesh: m3300.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3301
    mesh: m3301.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3302
    mesh: m3302.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3303
    mesh: m3303.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3310
    mesh: m3310.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3311
    mesh: m3311.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3312
    mesh: m3312.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3313
    mesh: m3313.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3320
    mesh: m3320.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3321
    mesh: m3321.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3322
    mesh: m3322.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3323
    mesh: m3323.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3330
    mesh: m3330.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3331
    mesh: m3331.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3332
    mesh: m3332.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
  - name: m3333
    mesh: m3333.obj
    size: [0.32, 0.32, 0.36]
    prior: 0.00390625
