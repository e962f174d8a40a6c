# FE2 (paper Table 1, Office 1): direct path 27.1 m. Starts in the lobby behind the reception desk.
name: fe2
scene: office1
query: find the fire extinguisher
target: fire extinguisher
start: {x: 4.45, y: 3.45, z: 0.0, yaw: 3.1416}
labels: [fire extinguisher, red bin, exit sign, fire alarm]
success_radius_m: 1.0
