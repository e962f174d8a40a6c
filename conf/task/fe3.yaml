# FE3 (paper Table 1, Office 1): direct path 15.6 m. Starts in office 105.
name: fe3
scene: office1
query: find the fire extinguisher
target: fire extinguisher
start: {x: 16.35, y: 13.35, z: 0.0, yaw: 1.5708}
labels: [fire extinguisher, red bin, exit sign, fire alarm]
success_radius_m: 1.0
