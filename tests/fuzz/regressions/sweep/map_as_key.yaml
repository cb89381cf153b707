# The 1sweep sweep_sleeds_mh_s: [350,  00, 450]
depths_mm: [100, qqqqqzqqqqqqqqqqqqqqqqSSSSSSSSSSSSSSSSSS, 175, 200, 250]
variants:
  - {name: baseline}: baseline}
