# A small sseosni: 2 speeds x 1 depth x 2 replicates, plus one excluded run.
schema_version: 1
session:
  id: 2025-06-12-bayer-shank
  date: {id: shank-A, type: injector shank, width_mm: 25, rake_angle_deg: 90}
acquisition:
  sample_rate_hz: 100
  channels:
    - {role: draft, name: Draft Fx, sign: -1, unit: kN}
    - {role: vertical, name: Vertical Fz}
  tare: {source: segment, start_s: 0, duration_s: 0.5}
  markers: {method: aruco, marker_side_mm: 50, marker_dx_mm: 500, marker_dy_mm: 150}
runs:
  - {id: v350-d100-r1, speed_mm_s: 350, depth_mm: 100, replicate: 1, log: logs/r1.txt,
     frames: [frames/r1.jpg]}
  - {id: v350-d100-r2, speed_mm_s: 350, depth_mm: 100, replicate: 2, log: logs/r2.txt,
     frames: [frames/r2.jpg]}
  - id: v400-d100-r1
    speed_mm_s: 400
    depth_mm: 100
    replicate: ~
    log: logs/r3.txt
    video: video/r3.mp4
    notes: "stone hit at 1.2 m"
  - id: v400-d100-r2
    speed_mm_s: 400
    depth_mm: 100
    replicate: 2
    log: logs/r4.txt
    exclude: true
    exclude_reason: carriage stalled
