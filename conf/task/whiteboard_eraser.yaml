# WE (paper Table 1, School): direct path 26.1 m. Starts in the entrance hall.
name: whiteboard_eraser
scene: school
query: go find the whiteboard eraser
target: whiteboard eraser
start: {x: 11.45, y: 22.95, z: 0.0, yaw: -1.5708}
labels: [whiteboard eraser, whiteboard, desk, marker]
success_radius_m: 1.0
