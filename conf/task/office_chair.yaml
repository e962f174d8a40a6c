# OC (paper Table 1, Office 2): direct path 33.7 m. Starts in the lobby; one office chair, in the
# executive office, among many plain chairs and armchairs.
name: office_chair
scene: office2
query: go to the office chair
target: office chair
start: {x: 5.45, y: 10.55, z: 0.0, yaw: 0.0}
labels: [office chair, desk, chair, computer]
success_radius_m: 1.0
