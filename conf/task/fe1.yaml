# FE1 (paper Table 1, Office 1): direct path 25.2 m. Starts in the conference room.
name: fe1
scene: office1
query: find the fire extinguisher
target: fire extinguisher
start: {x: 3.25, y: 12.15, z: 0.0, yaw: 1.5708}
labels: [fire extinguisher, red bin, exit sign, fire alarm]
success_radius_m: 1.0
