# BS (paper Table 1, School): direct path 13 m. Starts in the main corridor.
name: bookshelf
scene: school
query: find the bookshelf
target: bookshelf
start: {x: 15.65, y: 13.95, z: 0.0, yaw: 0.0}
labels: [bookshelf, book, table, cabinet]
success_radius_m: 1.0
