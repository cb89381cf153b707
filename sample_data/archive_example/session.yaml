# Example processed session for soilbin-archive (docs/soilbin-archive.md): 3 speeds x 5 depths
# x 3 replicates. Numbers shaped like Zeng, Sedara and Digman (2026) Tables 6-7; 200 mm interpolated.
schema_version: 1
session:
  id: 2025-06-12-bayer-shank
  date: 2025-06-12
  operator: A. Sedara
  location: soil bin, Bay 2
  soil:
    name: Bayer sandy loam
    texture: sandy loam
    moisture_pct: 4.0
    bulk_density_mg_m3: 1.34
  tool:
    id: injector-shank-A
    type: injector shank
    width_mm: 25
    rake_angle_deg: 90
acquisition:
  sample_rate_hz: 100
  channels:
    - {role: draft, name: Draft Fx, sign: -1, unit: kN}
    - {role: vertical, name: Vertical Fz}
  tare: {source: segment, start_s: 0.0, duration_s: 0.5}
  markers: {method: aruco, dictionary: DICT_4X4_50, marker_side_mm: 50, marker_dx_mm: 500, marker_dy_mm: 150}
runs:
  - {id: v350-d100-r1, speed_mm_s: 350, depth_mm: 100, replicate: 1, log: logs/v350-d100-r1.txt, frames: [frames/v350-d100-r1.jpg]}
  - {id: v350-d100-r2, speed_mm_s: 350, depth_mm: 100, replicate: 2, log: logs/v350-d100-r2.txt, frames: [frames/v350-d100-r2.jpg]}
  - {id: v350-d100-r3, speed_mm_s: 350, depth_mm: 100, replicate: 3, log: logs/v350-d100-r3.txt, frames: [frames/v350-d100-r3.jpg]}
  - {id: v350-d150-r1, speed_mm_s: 350, depth_mm: 150, replicate: 1, log: logs/v350-d150-r1.txt, frames: [frames/v350-d150-r1.jpg]}
  - {id: v350-d150-r2, speed_mm_s: 350, depth_mm: 150, replicate: 2, log: logs/v350-d150-r2.txt, frames: [frames/v350-d150-r2.jpg]}
  - {id: v350-d150-r3, speed_mm_s: 350, depth_mm: 150, replicate: 3, log: logs/v350-d150-r3.txt, frames: [frames/v350-d150-r3.jpg]}
  - {id: v350-d175-r1, speed_mm_s: 350, depth_mm: 175, replicate: 1, log: logs/v350-d175-r1.txt, frames: [frames/v350-d175-r1.jpg]}
  - {id: v350-d175-r2, speed_mm_s: 350, depth_mm: 175, replicate: 2, log: logs/v350-d175-r2.txt, frames: [frames/v350-d175-r2.jpg]}
  - {id: v350-d175-r3, speed_mm_s: 350, depth_mm: 175, replicate: 3, log: logs/v350-d175-r3.txt, frames: [frames/v350-d175-r3.jpg]}
  - {id: v350-d200-r1, speed_mm_s: 350, depth_mm: 200, replicate: 1, log: logs/v350-d200-r1.txt, frames: [frames/v350-d200-r1.jpg]}
  - {id: v350-d200-r2, speed_mm_s: 350, depth_mm: 200, replicate: 2, log: logs/v350-d200-r2.txt, frames: [frames/v350-d200-r2.jpg]}
  - {id: v350-d200-r3, speed_mm_s: 350, depth_mm: 200, replicate: 3, log: logs/v350-d200-r3.txt, frames: [frames/v350-d200-r3.jpg]}
  - {id: v350-d250-r1, speed_mm_s: 350, depth_mm: 250, replicate: 1, log: logs/v350-d250-r1.txt, frames: [frames/v350-d250-r1.jpg]}
  - {id: v350-d250-r2, speed_mm_s: 350, depth_mm: 250, replicate: 2, log: logs/v350-d250-r2.txt, frames: [frames/v350-d250-r2.jpg]}
  - {id: v350-d250-r3, speed_mm_s: 350, depth_mm: 250, replicate: 3, log: logs/v350-d250-r3.txt, frames: [frames/v350-d250-r3.jpg]}
  - {id: v400-d100-r1, speed_mm_s: 400, depth_mm: 100, replicate: 1, log: logs/v400-d100-r1.txt, frames: [frames/v400-d100-r1.jpg]}
  - {id: v400-d100-r2, speed_mm_s: 400, depth_mm: 100, replicate: 2, log: logs/v400-d100-r2.txt, frames: [frames/v400-d100-r2.jpg]}
  - {id: v400-d100-r3, speed_mm_s: 400, depth_mm: 100, replicate: 3, log: logs/v400-d100-r3.txt, frames: [frames/v400-d100-r3.jpg]}
  - {id: v400-d150-r1, speed_mm_s: 400, depth_mm: 150, replicate: 1, log: logs/v400-d150-r1.txt, frames: [frames/v400-d150-r1.jpg]}
  - {id: v400-d150-r2, speed_mm_s: 400, depth_mm: 150, replicate: 2, log: logs/v400-d150-r2.txt, frames: [frames/v400-d150-r2.jpg]}
  - {id: v400-d150-r3, speed_mm_s: 400, depth_mm: 150, replicate: 3, log: logs/v400-d150-r3.txt, frames: [frames/v400-d150-r3.jpg]}
  - {id: v400-d175-r1, speed_mm_s: 400, depth_mm: 175, replicate: 1, log: logs/v400-d175-r1.txt, frames: [frames/v400-d175-r1.jpg]}
  - {id: v400-d175-r2, speed_mm_s: 400, depth_mm: 175, replicate: 2, log: logs/v400-d175-r2.txt, frames: [frames/v400-d175-r2.jpg]}
  - {id: v400-d175-r3, speed_mm_s: 400, depth_mm: 175, replicate: 3, log: logs/v400-d175-r3.txt, frames: [frames/v400-d175-r3.jpg]}
  - {id: v400-d200-r1, speed_mm_s: 400, depth_mm: 200, replicate: 1, log: logs/v400-d200-r1.txt, frames: [frames/v400-d200-r1.jpg]}
  - {id: v400-d200-r2, speed_mm_s: 400, depth_mm: 200, replicate: 2, log: logs/v400-d200-r2.txt, frames: [frames/v400-d200-r2.jpg]}
  - {id: v400-d200-r3, speed_mm_s: 400, depth_mm: 200, replicate: 3, log: logs/v400-d200-r3.txt, frames: [frames/v400-d200-r3.jpg]}
  - {id: v400-d250-r1, speed_mm_s: 400, depth_mm: 250, replicate: 1, log: logs/v400-d250-r1.txt, frames: [frames/v400-d250-r1.jpg]}
  - {id: v400-d250-r2, speed_mm_s: 400, depth_mm: 250, replicate: 2, log: logs/v400-d250-r2.txt, frames: [frames/v400-d250-r2.jpg]}
  - {id: v400-d250-r3, speed_mm_s: 400, depth_mm: 250, replicate: 3, log: logs/v400-d250-r3.txt, frames: [frames/v400-d250-r3.jpg]}
  - {id: v450-d100-r1, speed_mm_s: 450, depth_mm: 100, replicate: 1, log: logs/v450-d100-r1.txt, frames: [frames/v450-d100-r1.jpg]}
  - {id: v450-d100-r2, speed_mm_s: 450, depth_mm: 100, replicate: 2, log: logs/v450-d100-r2.txt, frames: [frames/v450-d100-r2.jpg]}
  - {id: v450-d100-r3, speed_mm_s: 450, depth_mm: 100, replicate: 3, log: logs/v450-d100-r3.txt, frames: [frames/v450-d100-r3.jpg]}
  - {id: v450-d150-r1, speed_mm_s: 450, depth_mm: 150, replicate: 1, log: logs/v450-d150-r1.txt, frames: [frames/v450-d150-r1.jpg]}
  - {id: v450-d150-r2, speed_mm_s: 450, depth_mm: 150, replicate: 2, log: logs/v450-d150-r2.txt, frames: [frames/v450-d150-r2.jpg]}
  - {id: v450-d150-r3, speed_mm_s: 450, depth_mm: 150, replicate: 3, log: logs/v450-d150-r3.txt, frames: [frames/v450-d150-r3.jpg]}
  - {id: v450-d175-r1, speed_mm_s: 450, depth_mm: 175, replicate: 1, log: logs/v450-d175-r1.txt, frames: [frames/v450-d175-r1.jpg]}
  - {id: v450-d175-r2, speed_mm_s: 450, depth_mm: 175, replicate: 2, log: logs/v450-d175-r2.txt, frames: [frames/v450-d175-r2.jpg]}
  - {id: v450-d175-r3, speed_mm_s: 450, depth_mm: 175, replicate: 3, log: logs/v450-d175-r3.txt, frames: [frames/v450-d175-r3.jpg]}
  - {id: v450-d200-r1, speed_mm_s: 450, depth_mm: 200, replicate: 1, log: logs/v450-d200-r1.txt, frames: [frames/v450-d200-r1.jpg]}
  - {id: v450-d200-r2, speed_mm_s: 450, depth_mm: 200, replicate: 2, log: logs/v450-d200-r2.txt, frames: [frames/v450-d200-r2.jpg]}
  - {id: v450-d200-r3, speed_mm_s: 450, depth_mm: 200, replicate: 3, log: logs/v450-d200-r3.txt, frames: [frames/v450-d200-r3.jpg]}
  - {id: v450-d250-r1, speed_mm_s: 450, depth_mm: 250, replicate: 1, log: logs/v450-d250-r1.txt, frames: [frames/v450-d250-r1.jpg]}
  - {id: v450-d250-r2, speed_mm_s: 450, depth_mm: 250, replicate: 2, log: logs/v450-d250-r2.txt, frames: [frames/v450-d250-r2.jpg]}
  - {id: v450-d250-r3, speed_mm_s: 450, depth_mm: 250, replicate: 3, log: logs/v450-d250-r3.txt, frames: [frames/v450-d250-r3.jpg], exclude: true, exclude_reason: "carriage slipped, speed 380 mm/s"}
