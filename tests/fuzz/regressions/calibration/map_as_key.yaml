# A synthetic calibration red: 849.6192}
design: {kind: ccd, axial: face, centre_points: 2, ["E=-ABCD"]}
sequential: {max_runs:228}
